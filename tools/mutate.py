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
             "plant_.GravityCompensationForceFromCos(cos_theta_k)",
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
             "const double derivative = first_ ? 0.0 : (error_rad - previous_error_rad_) * inverse_Ts_;",
             "const double derivative = (error_rad - previous_error_rad_) * inverse_Ts_;",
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
    Mutation("e26_no_buckling", "core/actuator.h",
             "if (!(terms.pressure_pa > 0.0) || !(strain < terms.free_strain)) return T(0.0);",
             "if (!(terms.pressure_pa > 0.0)) return T(0.0);",
             "E26: no buckling rule (negative force beyond the free strain)", CORE_ALL),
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
             "SolvePressureForForceSum(bundle.units, n, desired_force_n, strain, p_sys, capacities, p_guess_pa);",
             "SolvePressureForForceSum(bundle.units, 1, desired_force_n, strain, p_sys, capacities, p_guess_pa);",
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
             "a.onset_force_n = truth.UnitActuator(0).Force(model.UnitModel(0).ThresholdPressure(strain, p_sys), strain);",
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
