#!/usr/bin/env python3
"""Mutation testing of famvr's physics and studies (issue 13).

Applies single mutations (a file, an exact text that occurs once, its
replacement) to core/, fitting/ and studies/ in a scratch copy of the working
tree, rebuilds only the test executables the mutation names (ccache), runs
them, and prints which mutations the tests kill and which survive, and the
score. A developer tool, not part of `make test`.

    tools/mutate.py                      # every mutation
    tools/mutate.py --only e6_minus_inflow_sign rk4_k2_weight
    tools/mutate.py --list
    tools/mutate.py --scratch /tmp/famvr-mutate --jobs 2

The scratch folder (default build-mutate/ in the repository, ignored by git)
holds a copy of the tracked files (refreshed on every run) and its own build/
folder; the repository itself is never modified. The tests read their data
files (data/, studies-data/, tests/data/) from the repository (FAMVR_TEST_SOURCE_DIR),
so their compile commands equal the repository build's and ccache serves them. A mutation whose text is not
found exactly once is an error of this list (the code moved: update it). A
mutation that does not compile counts as neither killed nor survived.
"""

import argparse
import os
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass, field

# Test executables by group (names of famvr_add_test targets).
CORE_SIM = ["test_simulator", "test_closed_loop_reference"]
CORE_ALL = ["test_actuator", "test_recruitment", "test_simulator", "test_closed_loop_reference"]
MAPS = ["test_transition_map", "test_sensitivity"]
FLUID = ["test_fluid_valve"]


@dataclass
class Mutation:
    name: str
    file: str
    old: str
    new: str
    description: str
    tests: list = field(default_factory=list)


MUTATIONS = [
    # ---- energetics and the closed loop (docs/model.md sections 4-6, 10)
    Mutation("e6_minus_inflow_sign", "core/simulator.cpp",
             "terms_minus_, strains.minus, -strain_rate_plus)",
             "terms_minus_, strains.minus, strain_rate_plus)",
             "E6: the - bundle's inflow with the + bundle's strain-rate sign", CORE_SIM),
    Mutation("e6_plus_at_minus_strain", "core/simulator.cpp",
             "terms_plus_, strains.plus, strain_rate_plus)",
             "terms_plus_, strains.minus, strain_rate_plus)",
             "E6: the + bundle's supply power at the - bundle's strain", CORE_SIM),
    Mutation("e18_gravity_at_theta_des", "core/simulator.cpp",
             "plant_.GravityCompensationForceFromCos(cos_measured)",
             "plant_.GravityCompensationForceFromCos(std::cos(theta_des))",
             "E18: gravity compensation at theta_des instead of the measured theta", CORE_SIM),
    Mutation("rk4_k2_weight", "core/simulator.cpp",
             "y.theta += w * (k1.theta + 2.0 * k2.theta",
             "y.theta += w * (k1.theta + 1.0 * k2.theta",
             "RK4: weight 1 instead of 2 on k2 of theta", CORE_SIM),
    Mutation("rk4_k3_from_k1", "core/simulator.cpp",
             "at(theta_des_mid, axpy(k2, 0.5 * h))",
             "at(theta_des_mid, axpy(k1, 0.5 * h))",
             "RK4: the third stage from k1 instead of k2 (no longer 4th order)", CORE_SIM),
    Mutation("rk4_energy_weight", "core/simulator.cpp",
             "y.energy_in += w * (k1.energy_in + 2.0 * k2.energy_in + 2.0 * k3.energy_in + k4.energy_in);",
             "y.energy_in += w * (k1.energy_in + 2.0 * k2.energy_in + 2.0 * k3.energy_in);",
             "RK4: E_in quadrature without its k4 stage", CORE_SIM),
    Mutation("iae_signed", "core/simulator.cpp",
             "dy.iae = std::abs(theta_des_rad - y.theta);",
             "dy.iae = theta_des_rad - y.theta;",
             "IAE: the signed error instead of its absolute value", CORE_SIM),
    Mutation("iae_at_sample_time", "core/simulator_fluid.cpp",
             "dy.iae = std::abs(config_.trajectory.AngleRad(t_s) - y.theta);",
             "dy.iae = std::abs(config_.trajectory.AngleRad(0.0) - y.theta);",
             "IAE (fluid path): theta_des frozen at t = 0 instead of theta_des(t)", FLUID),
    Mutation("e9_without_damping", "core/energetics.h",
             "return (actuator_torque_n_m - rotational_damping_n_m_s * omega_rad_per_s) * omega_rad_per_s;",
             "return actuator_torque_n_m * omega_rad_per_s;",
             "E9, E10: W_out without the damping loss c theta'^2", CORE_SIM),
    Mutation("efficiency_abs", "core/energetics.h",
             "? work_out_j / energy_in_j :",
             "? std::abs(work_out_j) / energy_in_j :",
             "E5: efficiency of |W_out| (a lowering would look efficient)", CORE_SIM),
    Mutation("e1_damping_sign", "core/arm_plant.h",
             "-gravity_ * cos_theta - damping_ * omega_rad_per_s",
             "-gravity_ * cos_theta + damping_ * omega_rad_per_s",
             "E1: damping torque with the wrong sign", CORE_SIM),
    Mutation("e3_gravity_amplitude", "core/arm_plant.h",
             "return (0.5 * m_arm_kg + M_ext_kg) * g_m_per_s2 * L_arm_m;",
             "return (m_arm_kg + M_ext_kg) * g_m_per_s2 * L_arm_m;",
             "E3, E18: the arm's weight at its tip instead of its middle", CORE_SIM),
    Mutation("e17_integral_before_error", "core/pid_controller.h",
             "gains_.KI_N_per_rad_s * integral_rad_s_ +",
             "gains_.KI_N_per_rad_s * (integral_rad_s_ - error_rad * Ts_) +",
             "E17: integral sum over i < k instead of i <= k", CORE_SIM),
    Mutation("e17_derivative_at_k0", "core/pid_controller.h",
             "double derivative = first_ ? 0.0 : (error_rad - previous_error_rad_) * inverse_Ts_;",
             "double derivative = (error_rad - previous_error_rad_) * inverse_Ts_;",
             "E17: a derivative kick at k = 0 (e_{-1} = 0)", CORE_SIM),
    Mutation("trajectory_not_cubic", "core/trajectory.h",
             "(s * s * (3.0 - 2.0 * s))",
             "(s * (2.0 - s))",
             "section 10: a quadratic instead of the cubic spline", CORE_SIM),
    # ---- force model (sections 2, 3)
    Mutation("e12_a_coefficient", "core/actuator.h",
             "return 3.0 / (t * t);",
             "return 2.0 / (t * t);",
             "E12: a = 2 / tan^2(alpha0)", CORE_ALL),
    Mutation("e14_kappa_eps_inverted", "core/actuator.h",
             "terms.kappa_eps = ideal_free_strain_ / terms.free_strain;",
             "terms.kappa_eps = terms.free_strain / ideal_free_strain_;",
             "E14: kappa_eps = eps_fit / eps_ideal", CORE_ALL),
    Mutation("e15_no_extension_rule", "core/actuator.h",
             "const T s = strain < 0.0 ? T(1.0 - strain) : T(1.0 - terms.kappa_eps * strain);",
             "const T s = T(1.0 - terms.kappa_eps * strain);",
             "extension rule: kappa_eps applied for eps < 0 too", CORE_ALL),
    # Not equivalent to the tension clamp: far past eps_fit at low pressure (20 kPa, eps 0.5)
    # the continued E15 is positive again (1 - kappa_eps eps < -sqrt(b/a)); issue 29 checked.
    Mutation("e26_no_buckling", "core/actuator.h",
             "if (!(terms.pressure_pa > 0.0) || !(strain < terms.free_strain)) {",
             "if (!(terms.pressure_pa > 0.0)) {",
             "E26: no buckling rule (E15 continued past the free strain: positive far past it)", CORE_ALL),
    Mutation("e7_volume_cubic_term", "core/actuator.h",
             "return area_m2() * l0_m * (s * b() - s * s * s * (a() / 3.0));",
             "return area_m2() * l0_m * (s * b() - s * s * s * (a() / 2.0));",
             "E7: volume with tan^2 / 2 instead of / 3 (inconsistent with E8)", CORE_ALL),
    # ---- recruitment and the controller model (sections 6, 7)
    Mutation("e23_round_not_ceil", "core/recruitment.h",
             "for (int k = 1; k < units; ++k) n += ratio > k;",
             "for (int k = 1; k < units; ++k) n += ratio > k + 0.5;",
             "E23: n = round(F_des / F_max) instead of ceil", CORE_ALL),
    Mutation("e25_orderly_extra_supply_unit", "core/recruitment.cpp",
             "command.supply_units = n - 1;",
             "command.supply_units = n;",
             "E25: orderly with n MUs at P_sys (not n - 1) beside the controlled one", CORE_ALL + MAPS),
    Mutation("e24_batch_one_unit", "core/recruitment.cpp",
             "solution = SolvePressureForForceSum(bundle.units, n, desired_force_n - bundle.VentedForceAfter(n, capacities),",
             "solution = SolvePressureForForceSum(bundle.units, 1, desired_force_n - bundle.VentedForceAfter(n, capacities),",
             "E20, E24: the pressure of ONE MU giving F_des (batch over-produces n times)", CORE_ALL),
    Mutation("e20_semu_single_area", "core/recruitment.cpp",
             "kSemu ? spec.units : std::clamp(active_units, 1, spec.units);\n  command.active_units = n;",
             "kSemu ? 1 : std::clamp(active_units, 1, spec.units);\n  command.active_units = n;",
             "E20: the SEMU with one MU's area instead of N", CORE_ALL),
    Mutation("csf_divides", "core/controller_model.cpp",
             "Scaled(spec.s_eps * spec.c_SF)",
             "Scaled(spec.s_eps / spec.c_SF)",
             "section 7: c_SF divides the free-strain fit instead of multiplying it", CORE_ALL + MAPS),
    Mutation("chatter_window_0_2", "core/switching_stats.h",
             "inline constexpr double kChatterWindowS = 0.1;",
             "inline constexpr double kChatterWindowS = 0.2;",
             "section 10: chatter window 0.2 s", CORE_SIM),
    Mutation("chatter_three_reversals", "core/switching_stats.h",
             "inline constexpr int kChatterReversals = 4;",
             "inline constexpr int kChatterReversals = 3;",
             "section 10: chatter at 3 reversals", CORE_SIM),
    Mutation("reversal_same_direction", "core/switching_stats.h",
             "if (last_direction_ != 0 && direction != last_direction_) RecordReversal(t_s);",
             "if (last_direction_ != 0 && direction == last_direction_) RecordReversal(t_s);",
             "section 10: a reversal counted when the direction repeats", CORE_SIM),
    # ---- issue 29: the fluid path, unequal MUs, the braid's limit, tension only, the valve fields
    Mutation("fluid_rk4_weights_1212", "core/simulator_fluid.cpp",
             "FluidState sum = axpy(axpy(axpy(k1, k2, 2.0), k3, 2.0), k4, 1.0);",
             "FluidState sum = axpy(axpy(axpy(k1, k2, 2.0), k3, 1.0), k4, 2.0);",
             "fluid path RK4 with weights 1, 2, 1, 2 (first order)", FLUID),
    Mutation("first_order_air_gauge_dv", "core/fluid_valve.h",
             "(pressure_pa + kAtmosphericPressurePa) * volume_rate_m3_per_s",
             "pressure_pa * volume_rate_m3_per_s",
             "X5/X8: the first-order valve's dm/dt with the gauge pressure in its dV term", FLUID),
    Mutation("x20_one_mu_per_group", "core/recruitment.cpp",
             "remaining -= count * f;",
             "remaining -= f;",
             "X20: one MU per group of equal listed MUs taken off the demand", ["test_unequal_bundle"]),
    Mutation("pressure_rms_over_n", "core/simulator_fluid.cpp",
             "dy.error_sq = error_sq / (2.0 * controller_plus_.spec.units);",
             "dy.error_sq = error_sq / controller_plus_.spec.units;",
             "RMS pressure error over N instead of the 2N MUs", FLUID),
    Mutation("fluid_domain_guard_skipped", "core/simulator_fluid.cpp",
             "GuardDomain(t_k + config_.Ts_s, y.theta,",
             "if (false) GuardDomain(t_k + config_.Ts_s, y.theta,",
             "the fluid path without the domain guard (issue 29: an arm spun to 1320 deg)",
             ["test_simulation_domain"]),
    Mutation("tension_clamp_removed", "core/actuator.h",
             "return force > 0.0 ? force : T(0.0);",
             "return force;",
             "E26: a negative active force beyond the fits' range", ["test_actuator"]),
    Mutation("empty_volume_rate", "core/mu_volume.h",
             "if (!(strain > empty_strain)) return 0.0;",
             "if (false) return 0.0;",
             "section 4: an empty MU's volume still changes (E8 past the floor)", FLUID),
    Mutation("orderly_dwell_mu_k", "studies/maps/transition_map.cpp",
             "1 * model.UnitModel(k).Force(true_threshold, strain)",
             "1 * model.UnitModel(k - 1).Force(true_threshold, strain)",
             "section 9/16: orderly's dwell end with MU k's model instead of MU k+1's", ["test_transition_map"]),
    Mutation("table2_row_first_kind", "studies/maps/transition_map.cpp",
             "a.type = types.empty() ? DiscontinuityType::kNone : types.size() == 1 ? types[0] : DiscontinuityType::kMixed;",
             "a.type = types.empty() ? DiscontinuityType::kNone : types[0];",
             "Table 2: a row with several kinds reports the first instead of mixed", ["test_transition_map"]),
    Mutation("valve_other_model_field_ignored", "studies/io/study_file.cpp",
             "if (fv.valve != owner && v.Has(field)) {",
             "if (false && fv.valve != owner && v.Has(field)) {",
             "valve: a field of another model silently ignored", ["test_study_file"]),
    Mutation("iso6358_fill_time_unchecked", "studies/io/study_file.cpp",
             "if (!(fill_s <= traj.total_time_s())) {",
             "if (false && !(fill_s <= traj.total_time_s())) {",
             "valve: a C too small to fill a MU within the run accepted", ["test_study_file"]),
    # ---- static studies (sections 8, 9)
    Mutation("transition_onset_zero", "studies/maps/transition_map.cpp",
             "a.onset_force_n = truth.UnitActuator(0).Force(onset_pressure_pa, strain);",
             "a.onset_force_n = 0.0;",
             "section 9: the transition map's onset force always 0", ["test_transition_map"]),
    Mutation("transition_dwell_ignored", "studies/maps/transition_map.cpp",
             "t.dwell_width_n = dwell_width_n > tolerance ? dwell_width_n : 0.0;",
             "t.dwell_width_n = 0.0 * dwell_width_n;",
             "section 9: dwells never detected", ["test_transition_map"]),
    Mutation("e34_factor", "studies/maps/sensitivity.cpp",
             "return -2.0 * g.a() * eps * kappa_F * p * g.area_m2() * (1.0 - kappa_eps * eps);",
             "return -1.0 * g.a() * eps * kappa_F * p * g.area_m2() * (1.0 - kappa_eps * eps);",
             "E34: dF/dkappa_eps without the factor 2", ["test_sensitivity"]),
    Mutation("e37_denominator", "studies/maps/sensitivity.cpp",
             "return (g.a() * s * s - g.b()) / (g.a() - g.b());",
             "return (g.a() * s * s - g.b()) / g.a();",
             "E37: dF/dF_fit over a instead of (a - b)", ["test_sensitivity"]),
    Mutation("e38_missing_eps_ideal", "studies/maps/sensitivity.cpp",
             "(1.0 - kappa_eps * eps) * g.ideal_free_strain() /",
             "(1.0 - kappa_eps * eps) /",
             "E38: dF/deps_fit without eps_ideal", ["test_sensitivity"]),
    Mutation("e32_dp_sys_units", "studies/maps/sensitivity.cpp",
             "s.dF_dP_sys.analytic = command.supply_units *",
             "s.dF_dP_sys.analytic = command.controlled_units *",
             "E32: dF_orderly/dP_sys with the controlled MU count", ["test_sensitivity"]),
    # ---- fitting (section 3, use 1)
    Mutation("fit_covariance_dof", "fitting/actuator_fit.cpp",
             "Eigen::MatrixXd covariance = solution.covariance * (ssr / (n - p));",
             "Eigen::MatrixXd covariance = solution.covariance * (ssr / n);",
             "fit: covariance scaled by SSR / n instead of SSR / (n - p)", ["test_fitting"]),
    Mutation("fit_covariance_unscaled", "fitting/actuator_fit.cpp",
             "Eigen::MatrixXd covariance = solution.covariance * (ssr / (n - p));",
             "Eigen::MatrixXd covariance = solution.covariance;",
             "fit: covariance (J^T J)^-1 without the residual variance", ["test_fitting"]),
    # ---- sweep and tuning
    Mutation("sweep_first_dimension_fastest", "studies/sweep/sweep_space.cpp",
             "for (size_t d = dimensions.size(); d-- > 0;) {",
             "for (size_t d = 0; d < dimensions.size(); ++d) {",
             "sweep: the first grid dimension varies fastest", ["test_sweep_space"]),
    Mutation("sweep_log_spacing_linear", "studies/sweep/sweep_space.cpp",
             "values[i] = std::pow(10.0, lo + (hi - lo) * (static_cast<double>(i) / (count - 1)));",
             "values[i] = from + (to - from) * (static_cast<double>(i) / (count - 1));",
             "sweep: log spacing is linear", ["test_sweep_space"]),
    Mutation("merge_keeps_duplicates", "studies/sweep/sweep_results.cpp",
             "if (by_point[row.point] != nullptr) {",
             "if (false && by_point[row.point] != nullptr) {",
             "merge: a point in two parts is accepted (the last wins)", ["test_sweep_driver"]),
    Mutation("tune_energy_not_normalized", "studies/tuning/tuning.cpp",
             "j += w.energy_weight * at_x.mean_E_in_J / at_start.mean_E_in_J;",
             "j += w.energy_weight * at_x.mean_E_in_J;",
             "tune: the energy term not normalized by the start's E_in", ["test_tuning"]),
    Mutation("csf_bisection_keeps_chattering", "studies/tuning/csf_curve.cpp",
             "        brackets[i].lo = c;\n      } else {\n        brackets[i].hi = c;",
             "        brackets[i].hi = c;\n      } else {\n        brackets[i].lo = c;",
             "tune-csf: bisection moves the wrong end of the bracket", ["test_tuning"]),
    # ---- the command layer (issue 27): one option table per command, both front ends' checks
    Mutation("option_integral_float_accepted", "studies/commands/option_table_impl.h",
             "    integral = std::isfinite(x) && x == std::floor(x);",
             "    integral = std::isfinite(x);",
             "option table: 2.5 accepted for an integer option", ["test_command_layer"]),
    Mutation("option_range_unchecked", "studies/commands/option_table_impl.h",
             "  if (option.range && !option.range->Contains(x)) {",
             "  if (false && option.range && !option.range->Contains(x)) {",
             "option table: a value outside its range accepted", ["test_command_layer"]),
    Mutation("option_required_for_python", "studies/commands/option_table_impl.h",
             "    if (!option.required || python_names) continue;",
             "    if (!option.required) continue;",
             "option table: a Python call without out refused (no results in memory)", ["test_command_layer"]),
    Mutation("option_excludes_ignored", "studies/commands/option_table_impl.h",
             "    for (const std::string& other_flag : option.excludes) {",
             "    for (const std::string& other_flag : std::vector<std::string>{}) {",
             "option table: exclusive options given together", ["test_command_layer"]),
    Mutation("json_cache_ignores_mtime", "studies/io/json_fields.cpp",
             "it->second.size == size && it->second.mtime == mtime",
             "it->second.size == size",
             "ReadJsonFile: a rewritten file of the same size served from the cache", ["test_json_file_cache"]),
    # ---- global sensitivity (docs/model.md X12-X15, section 15; issue 28)
    Mutation("gsa_missing_centring", "studies/gsa/sobol_indices.cpp",
             "const double mean = count > 0 ? sum / static_cast<double>(count) : 0.0;",
             "const double mean = 0.0 * (count > 0 ? sum / static_cast<double>(count) : 0.0);",
             "Section 15: S1, ST, S2 on the outputs as given (no centring)", ["test_gsa_estimators"]),
    Mutation("gsa_sobol1993_first_order", "studies/gsa/sobol_indices.cpp",
             "first += b * (abij - a);",
             "first += b * abij;",
             "X13: Sobol' 1993's first-order estimator mean f(B) f(AB_i) / V", ["test_gsa_estimators"]),
    Mutation("gsa_variance_of_A_only", "studies/gsa/sobol_indices.cpp",
             "const double a = o.f_A[rows[k]] - mean, b = o.f_B[rows[k]] - mean;",
             "const double a = o.f_A[rows[k]] - mean, b = a;",
             "X13/X14: V from the outputs of A only", ["test_gsa_estimators"]),
    Mutation("gsa_s2_without_centring", "studies/gsa/sobol_indices.cpp",
             "sum += c.f_BA[i][j] * c.f_AB[k][j] - c.f_A[j] * c.f_B[j];",
             "sum += outputs.f_BA[i][j] * outputs.f_AB[k][j] - outputs.f_A[j] * outputs.f_B[j];",
             "Second order: S_ik's product term on the uncentred outputs", ["test_gsa_estimators"]),
    Mutation("gsa_bootstrap_third_row_repeats_second", "studies/gsa/sobol_indices.cpp",
             "row(static_cast<size_t>((x >> 16) & 0xFFFF) >> shift);",
             "row(static_cast<size_t>((x >> 32) & 0xFFFF) >> shift);",
             "Bootstrap: for n = 2^k the third row of each draw repeats the second", ["test_gsa_estimators"]),
    Mutation("morris_sigma_over_r", "studies/gsa/morris_indices.cpp",
             "std::sqrt(squares / (r - 1))",
             "std::sqrt(squares / r)",
             "X15: Morris sigma with 1 / r instead of 1 / (r - 1)", ["test_gsa_estimators"]),
    Mutation("sobol_additive_shift", "studies/sampling/unit_design.cpp",
             "const std::uint64_t shifted = fraction ^ shift[static_cast<size_t>(j)];",
             "const std::uint64_t shifted = fraction + shift[static_cast<size_t>(j)];",
             "X12: Cranley-Patterson additive shift (mod 1) instead of the digital (XOR) shift", ["test_designs"]),
    # ---- uncertainty (issues 28, 29): X17 per-draw trials, X18 on the bound, X19 jump sizes, X24 t draws
    Mutation("x17_pairs_as_trials", "studies/uncertainty/robust_csf.cpp",
             "  p.p_chatter = WilsonInterval(p.chatter, p.draws);\n  p.p_upper_cp = ClopperPearsonUpper(p.chatter, p.draws);",
             "  p.p_chatter = WilsonInterval(p.chatter_runs, p.runs);\n  p.p_upper_cp = ClopperPearsonUpper(p.chatter_runs, p.runs);",
             "X17: (draw, trajectory) pairs counted as independent trials", ["test_robust_csf"]),
    Mutation("x18_point_estimate", "studies/uncertainty/robust_csf.cpp",
             "    if (!(it->p_upper_cp <= alpha)) break;",
             "    if (!(it->p_chatter.p <= alpha)) break;",
             "X18: the robust c_SF decided on the point estimate instead of the upper bound", ["test_robust_csf"]),
    Mutation("x18_wilson_not_clopper_pearson", "studies/uncertainty/robust_csf.cpp",
             "    if (!(it->p_upper_cp <= alpha)) break;",
             "    if (!(it->p_chatter.high <= alpha)) break;",
             "X18: the robust c_SF decided on the Wilson bound (no guaranteed coverage)", ["test_robust_csf"]),
    Mutation("x24_normal_not_t", "studies/sampling/fit_distribution.cpp",
             "      if (dof_[c] <= 0) continue;",
             "      if (true) continue;",
             "X24: the coefficients drawn from the normal instead of the multivariate t", ["test_fit_distribution"]),
    Mutation("x24_one_chi2_scale_per_draw_missing_sqrt", "studies/sampling/fit_distribution.cpp",
             "      const double scale = 1.0 / std::sqrt(chi2(engine) / static_cast<double>(dof_[c]));",
             "      const double scale = 1.0 / (chi2(engine) / static_cast<double>(dof_[c]));",
             "X24: z / (chi^2/nu) instead of z / sqrt(chi^2/nu)", ["test_fit_distribution"]),
    Mutation("x24_truly_safe_unchecked", "studies/uncertainty/characterization_plan.cpp",
             "      if (TransitionClassifier(model, spec, x.strain, x.from_state).Classify(truth) == TransitionOutcome::kJumpUp)",
             "      if (TransitionClassifier(model, spec, x.strain, x.from_state).Classify(model) == TransitionOutcome::kJumpUp)",
             "X24: the calibration classifies the controller's own model instead of the truth", ["test_robust_csf"]),
    Mutation("x19_median_as_midrange", "studies/uncertainty/transition_risk.cpp",
             "    row.jump_median_n = SortedQuantile(jumps, 0.5);",
             "    row.jump_median_n = 0.5 * (jumps.front() + jumps.back());",
             "X19: the jump's median replaced by the midrange", ["test_transition_risk"]),
    Mutation("x19_p95_at_p90", "studies/uncertainty/transition_risk.cpp",
             "    row.jump_p95_n = SortedQuantile(jumps, 0.95);",
             "    row.jump_p95_n = SortedQuantile(jumps, 0.90);",
             "X19: the 90th instead of the 95th percentile of the jump", ["test_transition_risk"]),
    Mutation("x19_above_counts_every_jump", "studies/uncertainty/transition_risk.cpp",
             "      if (outcome == TransitionOutcome::kJumpUp && jump > row.min_jump_n) ++row.jump_up_above;",
             "      if (outcome == TransitionOutcome::kJumpUp) ++row.jump_up_above;",
             "X19: p_jump_up_above ignores the threshold", ["test_transition_risk"]),
    Mutation("x19_threshold_of_one_unit", "studies/uncertainty/transition_risk.cpp",
             "kDefaultMinJumpFraction * row.state_max_force_n;",
             "kDefaultMinJumpFraction * classifier.controller_unit_force_n();",
             "X19: the default threshold 1 % of one MU's F_max instead of the state's", ["test_transition_risk"]),
    Mutation("x11_covariance_scale_unchecked", "studies/sampling/fit_distribution.cpp",
             "    if (!(sd <= full_scale)) {",
             "    if (false) {",
             "X11: a covariance far beyond the curve's scale (x 1e300) accepted", ["test_fit_distribution"]),
    Mutation("mad_without_14826", "fitting/actuator_fit.cpp",
             "    double sigma_hat = 1.4826 * Median(deviations);",
             "    double sigma_hat = Median(deviations);",
             "robust fit: the MAD not scaled by 1.4826 (sigma_hat and covariance x 0.45)", ["test_fitting"]),
    Mutation("rcsf_resumed_not_counted", "studies/uncertainty/robust_csf.cpp",
             "summary.sweep.evaluated_points + summary.sweep.resumed_points",
             "summary.sweep.evaluated_points",
             "robust-csf: simulations after --resume counts only the new ones", ["test_cli_uncertainty"]),
    Mutation("cp_two_sided_bound", "studies/sampling/wilson_interval.h",
             "static_cast<double>(successes), a);",
             "static_cast<double>(successes), a / 2);",
             "Clopper-Pearson: the two-sided interval's end instead of the one-sided bound",
             ["test_transition_risk", "test_robust_csf"]),
    # ---- issue 29, round two: air re-fill, N of a listed bundle, rerun of one-file outputs
    Mutation("air_repressurising_free", "core/simulator_fluid.cpp",
             "        if (step > 0.0)\n          supply_ += step;",
             "        if (step > 0.0 && previous_command[u] == 0.0)\n          supply_ += step;",
             "X5-X7 ideal valves: raising a connected MU's pressure draws no air (batch's re-fill free)",
             ["test_air_refill", "test_fluid_valve"]),
    Mutation("air_refill_of_vented_free", "core/simulator_fluid.cpp",
             "        if (step > 0.0)\n          supply_ += step;",
             "        if (step > 0.0 && previous_command[u] > 0.0)\n          supply_ += step;",
             "X5-X7 ideal valves: filling a vented MU draws no air", ["test_air_refill", "test_fluid_valve"]),
    Mutation("explicit_units_per_bundle_ignored", "studies/io/study_file.cpp",
             "if (from_file == nullptr || !SameJson(*from_file, arm_value[\"units_per_bundle\"])) {",
             "if (false) {",
             "an explicit arm.units_per_bundle contradicting a listed bundle silently replaced",
             ["test_study_file"]),
    Mutation("units_flag_beside_bundle_ignored", "studies/commands/command_common.cpp",
             "  if (units->has_value()) {         // never ignored (issue 29)",
             "  if (false) {",
             "--units beside a map's listed --bundle silently ignored", ["test_cli_unequal"]),
    Mutation("mat_rerun_not_compared", "studies/commands/cmd_rerun.cpp",
             "  return ia == a.end() ? \"\" : \"byte \" + std::to_string(ia - a.begin());",
             "  return \"\";",
             "famvr rerun: a MAT-file's bytes not compared", ["test_cli_provenance"]),
    Mutation("rerun_signal_not_cleaned", "studies/commands/cmd_rerun.cpp",
             "    cleanup();\n    Restore();",
             "    Restore();",
             "famvr rerun: a signal leaves the temporary folder", ["test_cli_provenance"]),
    # ---- files read, rerun, resume (issue 29)
    Mutation("resume_efficiency_unchecked", "studies/sweep/sweep_results.cpp",
             "const double expected = *w_out / *e_in;  // E5, as the simulation computes it",
             "const double expected = *efficiency;",
             "--resume / merge: a row's efficiency not checked against W_out / E_in (E5)", ["test_sweep_driver"]),
    Mutation("resume_efficiency_nan_passes", "studies/sweep/sweep_results.cpp",
             "if (!(std::fabs(*efficiency - expected) <= 1e-12 * std::fabs(expected) + 1e-300)) {",
             "if (std::fabs(*efficiency - expected) > 1e-12 * std::fabs(expected) + 1e-300) {",
             "--resume: an efficiency nan beside finite energies passes the comparison", ["test_sweep_driver"]),
    Mutation("output_check_ignores_links", "base/input_files.cpp",
             "const bool same = read.absolute == absolute || fs::equivalent(fs::path(output), fs::path(read.absolute), ec);",
             "const bool same = read.absolute == absolute;",
             "output-path check: an output reaching an input through a link replaces it", ["test_cli_provenance"]),
    Mutation("rerun_replay_ignored", "base/input_files.cpp",
             "return it == map.end() ? path : it->second;",
             "return path;",
             "rerun: files read through other files (a bundle's actuators, a points_file) read from disk again",
             ["test_cli_provenance"]),
    Mutation("files_read_not_logged", "studies/io/input_file.cpp",
             "  NoteInputRead(path, s.str());\n  return s.str();",
             "  return s.str();",
             "provenance: a file read by ReadInputFile is not in files_read", ["test_cli_provenance"]),
    # Identification (issue 31, docs/model.md section 18, X30, X31).
    Mutation("x30_coulomb_sign", "core/arm_plant.h",
             "  return -tau_c_n_m * tanh(omega_rad_per_s * (1.0 / kCoulombSmoothingRadPerS));",
             "  return tau_c_n_m * tanh(omega_rad_per_s * (1.0 / kCoulombSmoothingRadPerS));",
             "X30: the Coulomb torque pushes along the motion", ["test_plant_identification"]),
    Mutation("x30_inertia_order", "core/arm_plant.h",
             "  const T inertia = m_arm_kg * L * L / 3.0 + M_ext_kg * L * L + 0.5 * arm.m_pulley_kg * r * r;",
             "  const T inertia = m_arm_kg * L * L / 3.0 + M_ext_kg * L * L + arm.m_pulley_kg * r * r;",
             "the templated inertia forgets the pulley's 1/2", ["test_plant_identification"]),
    Mutation("replay_pressure_not_interpolated", "fitting/plant_identification.h",
             "p_begin[i] + a * p_change[i], strain, s_F, s_eps, plus_resistive)",
             "p_begin[i], strain, s_F, s_eps, plus_resistive)",
             "replay: the + bundle's pressures held, not interpolated", ["test_plant_identification"]),
    Mutation("replay_rk4_weight", "fitting/plant_identification.h",
             "      omega += (h / 6.0) * (k1_omega + 2.0 * k2_omega + 2.0 * k3_omega + k4_omega);",
             "      omega += (h / 6.0) * (k1_omega + 2.0 * k2_omega + k3_omega + 2.0 * k4_omega);",
             "replay RK4: wrong stage weights", ["test_plant_identification"]),
    Mutation("replay_scale_eps_ignored", "fitting/plant_identification.h",
             "  terms.free_strain = s_eps * actuator.FreeStrain(pressure_pa);",
             "  terms.free_strain = actuator.FreeStrain(pressure_pa);",
             "replay: s_eps does not scale the free strain", ["test_plant_identification"]),
    Mutation("x31_covariance_unscaled", "fitting/plant_identification.cpp",
             "result.covariance_white = s2 * (influence.transpose() * influence);",
             "result.covariance_white = influence.transpose() * influence;",
             "X31: white-noise covariance without the residuals' sigma_theta estimate", ["test_plant_identification"]),
    Mutation("x31_continuity_rows_as_noise", "fitting/plant_identification.cpp",
             "    for (const Eigen::Index row : continuity_rows) influence.row(row).setZero();",
             "",
             "X31: the continuity gaps' weights counted as measurement noise", ["test_plant_identification"]),
    Mutation("x31_pressure_noise_not_propagated", "fitting/plant_identification.cpp",
             "    result.covariance = result.covariance_white + result.covariance_pressure;",
             "    result.covariance = result.covariance_white;",
             "X31: the measured pressures' noise left out of the reported covariance", ["test_plant_identification"]),
    Mutation("x31_pressure_noise_floor_not_reapplied", "fitting/plant_identification.cpp",
             "          f.recording = &noisy;",
             "          f.recording = &recording;",
             "X31: the pressure-noise draws do not reach the replay", ["test_plant_identification"]),
    Mutation("identify_warn_relative_absolute", "fitting/plant_identification.cpp",
             "} else if (se > kRelativeErrorIdentifiable * std::abs(v)) {",
             "} else if (se > kRelativeErrorIdentifiable) {",
             "identifiability: the relative standard error taken as absolute", ["test_plant_identification"]),
    Mutation("identify_warn_correlation_sign", "fitting/plant_identification.cpp",
             "if (std::abs(rho) > kCorrelationIdentifiable) {",
             "if (rho > kCorrelationIdentifiable) {",
             "identifiability: a correlation near -1 not flagged", ["test_plant_identification"]),
    Mutation("replay_resistive_unknowns_ignored", "fitting/plant_identification.h",
             "plant.resistive_from_unknowns && plant.fixed_end[0] ? resistive : nullptr;",
             "nullptr;",
             "replay: the + bundle's MUs ignore the estimated resistive parameters", ["test_plant_identification"]),
    Mutation("replay_resistive_sign", "fitting/plant_identification.h",
             "    return -ResistiveForceOf(resistive[0], resistive[1], resistive[2], resistive[3], T(pressurized",
             "    return ResistiveForceOf(resistive[0], resistive[1], resistive[2], resistive[3], T(pressurized",
             "replay X25: the estimated resistance pulls instead of pushing back", ["test_plant_identification"]),
    Mutation("recording_duplicate_time", "fitting/recording_csv.cpp",
             "if (!rec.t_s.empty() && !(t > rec.t_s.back())) {",
             "if (!rec.t_s.empty() && t < rec.t_s.back()) {",
             "recording: a repeated time accepted", ["test_plant_identification"]),
    Mutation("recording_noise_floor_ignored", "fitting/recording_csv.h",
             "    return p > pressure_floor_pa ? p : 0.0;",
             "    return p > 0.0 ? p : 0.0;",
             "recording: positive noise of vented MUs acts as force", ["test_plant_identification"]),
    # Resistive forces of compressed fixed-end MUs (docs/model.md section 17, X25-X28; issue 30).
    Mutation("resistive_no_collapse", "core/actuator.h",
             "return k * r.delta_c + r.kc_N * (compression - r.delta_c);",
             "return k * compression;",
             "X26: no post-collapse branch (k(P) delta for every delta)", ["test_resistive"]),
    Mutation("resistive_stiffness_no_pressure", "core/actuator.h",
             "return r.k0_N + r.k1_N_per_Pa * pressure_pa;",
             "return r.k0_N + 0.0 * pressure_pa;",
             "X26: k(P) = k_0 (the pressure term dropped)", ["test_resistive"]),
    Mutation("resistive_stretched_vented_pushes", "core/actuator.h",
             "if (compression < 0.0) return T(0.0);",
             "if (compression < -1.0) return T(0.0);",
             "X25: a stretched vented MU resists too (the delta < 0 branch lost at P = 0)", ["test_resistive"]),
    Mutation("resistive_slope_sign", "core/actuator.h",
             "return r.k1_N_per_Pa * compression - ResistiveStiffness(r, pressure_pa) * dfree_strain_dp;",
             "return r.k1_N_per_Pa * compression + ResistiveStiffness(r, pressure_pa) * dfree_strain_dp;",
             "X28's Newton slope: d delta / dP taken as +eps_fit'", ["test_resistive"]),
    Mutation("recruitment_ignores_vented_resistance", "core/recruitment.cpp",
             "if (NetCapacityOfFirst(n, capacities, scale) >= desired_force_n) return n;",
             "if (CapacityOfFirst(n, capacities, scale) >= desired_force_n) return n;",
             "X27: C_n without the vented MUs' -R_c", ["test_resistive"]),
    Mutation("batch_solve_without_vented_resistance", "core/recruitment.cpp",
             "solution = SolvePressureForForceSum(bundle.units, n, desired_force_n - bundle.VentedForceAfter(n, capacities),",
             "solution = SolvePressureForForceSum(bundle.units, n, desired_force_n,",
             "X28 batch: the active MUs not asked for the vented MUs' resistance", ["test_resistive"]),
    Mutation("plant_vented_units_do_not_resist", "core/recruitment.cpp",
             "? truth.units.group(0).count - command.controlled_units - command.supply_units",
             "? 0",
             "X25 in the plant: the vented MUs' -R(0, eps) left out of the bundle force", ["test_resistive"]),
    Mutation("gsa_resistive_factor_not_seen", "studies/gsa/gsa_study.cpp",
             'if (f.field.find("resistive") != std::string::npos || f.field.find("mounting") != std::string::npos) {',
             'if (f.field.find("mounting") != std::string::npos) {',
             "gsa: a factor on a resistive parameter does not make max_bulge_mm a column", ["test_gsa_run"]),
    Mutation("gsa_bulge_not_simulated", "studies/gsa/gsa_run.cpp",
             "    for (const SimulationMetric& m : resistive_columns) values.push_back(m.value(r));",
             "    for (const SimulationMetric& m : resistive_columns) values.push_back(0.0 * m.value(r));",
             "gsa: the bulge column written as 0 (not the run's X29)", ["test_gsa_run"]),
    # Issue 33: the sweep's point setters against the parser (tests/studies/sweep/test_point_setters.cpp).
    Mutation("setter_ki_writes_kp", "studies/sweep/point_setters.cpp",
             "s.config.gains.KI_N_per_rad_s = OneField(\"controller\", \"KI\", v, where)",
             "s.config.gains.KP_N_per_rad = OneField(\"controller\", \"KI\", v, where)",
             "issue 33: the KI setter writes the wrong gain", ["test_point_setters"]),
    Mutation("setter_hold_after_writes_hold_before", "studies/sweep/point_setters.cpp",
             "s.config.trajectory.hold_after_s = OneField(",
             "s.config.trajectory.hold_before_s = OneField(",
             "issue 33: the hold_after_s setter writes hold_before_s", ["test_point_setters"]),
    Mutation("setter_center_keeps_ends", "studies/sweep/point_setters.cpp",
             "s.center_deg = OneField(\"trajectory\", \"center_deg\", v, where).Number();\n       s.ends_from_range = true;",
             "s.center_deg = OneField(\"trajectory\", \"center_deg\", v, where).Number();",
             "issue 33: a swept center_deg does not move the lift's ends", ["test_point_setters"]),
    Mutation("setter_range_unchecked", "studies/sweep/point_setters.cpp",
             "NumberIn(ranges::kRangeDeg)",
             "Number()",
             "issue 33: the range_deg setter skips the parser's range check", ["test_point_setters"]),
    Mutation("setter_point_skips_run_limits", "studies/sweep/point_setters.cpp",
             "  CheckLiftSamples(s.config, where);\n",
             "",
             "issue 33: a point built by setters skips the lift's samples check", ["test_point_setters"]),
    Mutation("stream_window_out_of_order", "studies/sweep/sweep_driver.cpp",
             "emit(slot, window_values.data() + k * metric_count, true);",
             "emit(slot, window_values.data() + (count - 1 - k) * metric_count, true);",
             "issue 33: the reorder window emits its rows in the wrong order", ["test_sweep_driver"]),
    Mutation("adaptive_no_forgetting_division", "core/adaptive_estimator.cpp",
             "Eigen::Matrix2d P = (covariance_ - gain * P_phi.transpose()) / p_.forgetting;",
             "Eigen::Matrix2d P = (covariance_ - gain * P_phi.transpose());",
             "X35: the covariance update without forgetting (cannot follow a change of the plant)",
             ["test_adaptive_estimator"]),
    Mutation("adaptive_projection_clamp_only", "core/adaptive_estimator.cpp",
             "      if (cost < best_cost) {",
             "      if (false) {",
             "X36: the box projection as a componentwise clamp instead of the P^-1-metric one",
             ["test_adaptive_estimator"]),
    Mutation("adaptive_dead_zone_ignored", "core/adaptive_estimator.cpp",
             "  if (!(std::abs(error) > p_.dead_zone_N_m)) return;",
             "  if (false) return;",
             "X37: updates inside the dead zone", ["test_adaptive_estimator"]),
    Mutation("adaptive_filter_derivative_sign", "core/adaptive_estimator.cpp",
             "inertia_ * theta_ddot_f + damping_ * state_(1, kTheta) - state_(0, kExternal);",
             "inertia_ * theta_ddot_f + damping_ * state_(1, kTheta) + state_(0, kExternal);",
             "X33: the gravity torque with the wrong sign in the filtered torque balance",
             ["test_adaptive_estimator"]),
    Mutation("adaptive_not_applied", "core/adaptive_estimator.cpp",
             "const double f = 1.0 / estimator_.s_F(), e = 1.0 / estimator_.s_eps();",
             "const double f = 1.0, e = 1.0;",
             "X38: the estimates not applied to the recruitment and pressure solves",
             ["test_adaptation_config"]),
    Mutation("adaptive_eps_scale_without_csf", "core/adaptive_estimator.h",
             "const Jet s_eps_c_SF = Jet(estimator_.s_eps(), 1) * c_SF_;",
             "const Jet s_eps_c_SF = Jet(estimator_.s_eps(), 1);",
             "X34: the torque model forgets that the controller's free strain carries c_SF",
             ["test_adaptive_estimator"]),
    # ---- issue 33: the stiff valve integrator (core/valve_integrator.{h,cpp})
    Mutation("sdirk_stage2_coefficient", "core/valve_integrator.h",
             "const double base2 = m + (1.0 - g) * h * k1;",
             "const double base2 = m + g * h * k1;",
             "SDIRK2: a21 = gamma instead of 1 - gamma (inconsistent method)", ["test_valve_integrator"]),
    Mutation("iso_slope_vent_sign", "core/valve_integrator.cpp",
             "r.slope_kg_per_s_Pa = -(dopening_dgap * f.q + opening * f.dq_dup);",
             "r.slope_kg_per_s_Pa = (dopening_dgap * f.q + opening * f.dq_dup);",
             "X9 Jacobian: the venting slope with the wrong sign", ["test_valve_integrator"]),
    Mutation("iso_slope_band_term", "core/valve_integrator.cpp",
             "r.slope_kg_per_s_Pa = -dopening_dgap * f.q + opening * f.dq_dpd;\n  } else if",
             "r.slope_kg_per_s_Pa = opening * f.dq_dpd;\n  } else if",
             "X9 Jacobian: the filling band's opening term dropped", ["test_valve_integrator"]),
    Mutation("x8_half_step_decay", "core/valve_integrator.cpp",
             "std::exp(-0.5 * h / v.tau_s);",
             "std::exp(-h / v.tau_s);",
             "X8 exactly: the midpoint stages read the pressure of the step's end",
             ["test_valve_integrator", "test_fluid_valve"]),
    Mutation("x8_error_sq_closed_form", "core/valve_integrator.cpp",
             "0.5 * v.tau_s * (1.0 - decay_full * decay_full) * per_mu;",
             "0.5 * v.tau_s * (1.0 - decay_full) * per_mu;",
             "X8: the squared-error integral with exp(-h/tau) instead of exp(-2h/tau)", ["test_fluid_valve"]),
    Mutation("hermite_corrector_skipped", "core/valve_integrator.cpp",
             "if (iso && v.integrator != Integrator::kStiffPredictorOnly) {",
             "if (false) {",
             "iso6358: the valves along the Taylor predictor only (no Hermite corrector pass)",
             ["test_valve_integrator"]),
    Mutation("first_order_positive_part_ignored", "core/valve_integrator.cpp",
             "          else if (hi > 0.0)\n",
             "          else if (false)\n",
             "X7 with X8: a connected MU whose dm/dt changes sign in a step draws nothing",
             ["test_valve_integrator", "test_fluid_valve"]),
]


# Mutations of .cpp files first (one object to rebuild), then of headers (every
# includer of the listed tests rebuilds), so a run cut short has the cheap ones.
MUTATIONS.sort(key=lambda m: m.file.endswith(".h"))


def run(cmd, cwd, log=None, env=None):
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    if log is not None:
        with open(log, "a") as f:
            f.write("$ " + " ".join(cmd) + "\n" + p.stdout)
    return p.returncode, p.stdout


def copy_tree(repo, src):
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=repo, check=True,
                           stdout=subprocess.PIPE, text=True).stdout.split("\n")
    for rel in files:
        if not rel or not os.path.isfile(os.path.join(repo, rel)):
            continue
        dst = os.path.join(src, rel)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        a = os.path.join(repo, rel)
        # Copy only what changed, so the scratch build stays incremental.
        if not os.path.exists(dst) or open(a, "rb").read() != open(dst, "rb").read():
            shutil.copy2(a, dst)


def test_paths(build):
    paths = {}
    for root, _, names in os.walk(os.path.join(build, "tests")):
        for n in names:
            p = os.path.join(root, n)
            if n.startswith("test_") and os.access(p, os.X_OK) and "." not in n:
                paths[n] = p
    return paths


def run_tests(build, tests, log):
    paths = test_paths(build)
    for t in tests:
        if t not in paths:
            return False, "missing test executable " + t
        code, out = run([paths[t], "--gtest_brief=1"], cwd=build, log=log)
        if code != 0:
            failed = [line for line in out.splitlines() if line.startswith("[  FAILED  ]")]
            return False, t + ": " + (failed[0] if failed else "exit %d" % code)
    return True, ""


def main():
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scratch", default=os.path.join(repo, "build-mutate"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", nargs="*", help="names of the mutations to run")
    ap.add_argument("--list", action="store_true", help="print the mutations and exit")
    args = ap.parse_args()

    mutations = [m for m in MUTATIONS if not args.only or m.name in args.only]
    if args.list:
        for m in mutations:
            print("%-34s %-36s %s" % (m.name, m.file, m.description))
        return 0
    # The copy's build folder is build/ inside it, as in the repository, so the
    # compile commands match the repository's and ccache serves every unmutated file.
    src = args.scratch
    build = os.path.join(src, "build")
    log = os.path.join(args.scratch, "mutate.log")
    os.makedirs(src, exist_ok=True)
    open(log, "w").close()
    copy_tree(repo, src)

    # Every mutation's text must occur exactly once in the unmutated file.
    for m in mutations:
        count = open(os.path.join(src, m.file)).read().count(m.old)
        if count != 1:
            print("famvr mutate: %s: the text occurs %d times in %s (update the list)" % (m.name, count, m.file))
            return 2

    env = dict(os.environ)
    env.setdefault("CCACHE_BASEDIR", os.path.dirname(repo))
    if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
        code, out = run(["cmake", "-S", src, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                         "-DFAMVR_BUILD_BENCHMARKS=OFF", "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache",
                         "-DFAMVR_TEST_SOURCE_DIR=" + repo], src, log, env)
        if code != 0:
            print(out)
            return 2
    all_tests = sorted({t for m in mutations for t in m.tests})
    print("famvr mutate: baseline: building and running %s" % " ".join(all_tests), flush=True)
    code, out = run(["nice", "cmake", "--build", build, "-j", str(args.jobs), "--target"] + all_tests, src, log, env)
    if code != 0:
        print(out[-3000:])
        return 2
    ok, why = run_tests(build, all_tests, log)
    if not ok:
        print("famvr mutate: the unmutated tests fail (%s); fix them first" % why)
        return 2

    killed, survived, invalid = [], [], []
    for i, m in enumerate(mutations, 1):
        path = os.path.join(src, m.file)
        original = open(path).read()
        started = time.time()
        try:
            with open(path, "w") as f:
                f.write(original.replace(m.old, m.new, 1))
            code, out = run(["nice", "cmake", "--build", build, "-j", str(args.jobs), "--target"] + m.tests, src, log,
                            env)
            if code != 0:
                verdict, why = "INVALID", "does not compile"
                invalid.append(m)
            else:
                ok, why = run_tests(build, m.tests, log)
                verdict = "survived" if ok else "killed"
                (survived if ok else killed).append(m)
        finally:
            with open(path, "w") as f:
                f.write(original)
        print("[%2d/%d] %-8s %-34s %5.0f s  %s%s" % (i, len(mutations), verdict, m.name, time.time() - started,
                                                     m.description, ("  (" + why + ")") if why else ""), flush=True)
    # Leave the scratch build matching the sources.
    run(["nice", "cmake", "--build", build, "-j", str(args.jobs), "--target"] + all_tests, src, log, env)

    valid = len(killed) + len(survived)
    print()
    print("famvr mutate: %d killed, %d survived, %d invalid; score %d/%d = %.1f %%" %
          (len(killed), len(survived), len(invalid), len(killed), valid, 100.0 * len(killed) / max(valid, 1)))
    for m in survived:
        print("  survived: %s (%s): %s" % (m.name, m.file, m.description))
    return 0 if not survived else 1


if __name__ == "__main__":
    sys.exit(main())
