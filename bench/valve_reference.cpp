// The converged reference of the valve path (issue 33): the previous integrator (RK4 of the
// whole state with substeps from the valve's stiffness, FluidValveParameters::Integrator::
// kRk4Substeps) with its step halved until efficiency, IAE, E_in and the air drawn change by
// less than --converged (relative), beside the stiff integrator, on the lifts and valves given.
// Prints one CSV row per (case, method): the numbers copied into tests/data/valve_reference.csv.
//
//   valve_reference STUDY.json [--converged 1e-6] [--start-substeps 8] [--cases extremes|fig11_grid|fig11_subset]
//                   [--shard K/M] [--check-every N] [--max-halvings H]
// STUDY: a simulation study (no "space"), e.g. studies-data/fig11_air.json; the cases override
// its trajectory and valve.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "studies/io/study_file.h"

namespace {

using famvr::FluidValveParameters;
using famvr::SimulationConfig;
using famvr::SimulationResult;

struct Case {
  std::string name;
  nlohmann::json overrides;
};

std::string G(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

double CpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double Rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

void Print(const std::string& name, const char* method, int substeps, const SimulationResult& r, double cpu_s,
           double change) {
  std::printf("%s,%s,%d,%.12g,%.12g,%.12g,%.12g,%.4g,%.3g\n", name.c_str(), method, substeps, r.efficiency, r.IAE_rad_s,
              r.E_in_J, r.air_mass_drawn_kg, cpu_s, change);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: valve_reference STUDY.json [--converged TOL] [--start-substeps S] [--cases SET]\n");
    return 2;
  }
  const std::string study_path = argv[1];
  double converged = 1e-6;
  int start = 8;
  std::string set = "extremes";
  int shard = 0, shards = 1, check_every = 1, max_halvings = 12;
  bool stiff_only = false;
  for (int i = 2; i < argc; ++i) stiff_only = stiff_only || std::string(argv[i]) == "--stiff-only";
  for (int i = 2; i + 1 < argc; i += (std::string(argv[i]) == "--stiff-only" ? 1 : 2)) {
    if (std::string(argv[i]) == "--shard") std::sscanf(argv[i + 1], "%d/%d", &shard, &shards);
    if (std::string(argv[i]) == "--check-every") check_every = std::stoi(argv[i + 1]);
    if (std::string(argv[i]) == "--max-halvings") max_halvings = std::stoi(argv[i + 1]);
    const std::string flag = argv[i];
    if (flag == "--converged") converged = std::stod(argv[i + 1]);
    if (flag == "--start-substeps") start = std::stoi(argv[i + 1]);
    if (flag == "--cases") set = argv[i + 1];
  }
  std::ifstream in(study_path);
  nlohmann::json study = nlohmann::json::parse(in);
  study.erase("space");
  const nlohmann::json resolved = famvr::ResolveStudyReferences(study, study_path);

  // Short lifts (0.3 s hold, lift, 0.3 s hold) so the fine references stay affordable.
  const nlohmann::json lift = {
      {"range_deg", 30}, {"center_deg", 0}, {"duration_s", 0.3}, {"hold_before_s", 0.2}, {"hold_after_s", 0.3}};
  std::vector<Case> cases;
  const auto add = [&](const std::string& name, const nlohmann::json& valve, const std::string& fluid,
                       const std::string& scheme, const nlohmann::json& trajectory) {
    cases.push_back({name, {{"valve", valve}, {"fluid", fluid}, {"scheme", scheme}, {"trajectory", trajectory}}});
  };
  if (set == "extremes") {
    for (const char* scheme : {"batch", "orderly"}) {
      // (C = 1e-4 would need 3.5e5 RK4 steps per sample on the previous path: 1e-5 is its largest here.)
      for (double C : {1e-9, 4e-9, 1e-6, 1e-5}) {
        if (C == 1e-5 && std::string(scheme) == "orderly") continue;
        add("iso_C" + G(C) + "_" + scheme,
            {{"model", "iso6358"}, {"C_m3_per_s_Pa", C}, {"b_c", 0.3}, {"dP_band_Pa", 2000}}, "air", scheme, lift);
      }
      for (double b_c : {0.1, 0.9}) {
        add("iso_bc" + G(b_c) + "_" + scheme,
            {{"model", "iso6358"}, {"C_m3_per_s_Pa", 4e-9}, {"b_c", b_c}, {"dP_band_Pa", 2000}}, "air", scheme, lift);
      }
      for (double tau : {1e-6, 1e-3, 10.0}) {
        for (const char* fluid : {"air", "incompressible"}) {
          add("fo_tau" + G(tau) + "_" + fluid + "_" + scheme, {{"model", "first_order"}, {"tau_s", tau}}, fluid, scheme,
              lift);
        }
      }
    }
  } else if (set == "fig11_grid") {  // fig11_air's whole grid (studies-data/fig11_air.json's space)
    for (int d = 0; d < 25; ++d) {
      for (int g = 0; g < 16; ++g) {
        for (const char* scheme : {"batch", "orderly", "semu"}) {
          nlohmann::json t = resolved["trajectory"];
          const double duration = 0.1 * std::pow(100.0, d / 24.0);
          t["duration_s"] = duration;
          t["range_deg"] = 10.0 + 2.0 * g;
          add("d" + G(duration) + "_r" + G(10.0 + 2.0 * g) + "_" + scheme, resolved["valve"], "air", scheme, t);
        }
      }
    }
  } else {  // a few of fig11_air's grid points, whole length
    for (const char* scheme : {"batch", "orderly", "semu"}) {
      for (double duration : {0.1, 1.0, 10.0}) {
        nlohmann::json t = resolved["trajectory"];
        t["duration_s"] = duration;
        t["range_deg"] = 40;
        add("fig11_air_d" + G(duration) + "_" + scheme, resolved["valve"], "air", scheme, t);
      }
    }
  }

  std::printf("case,method,substeps,efficiency,IAE_rad_s,E_in_J,air_drawn_kg,cpu_s,relative_change\n");
  for (size_t index = 0; index < cases.size(); ++index) {
    if (static_cast<int>(index % shards) != shard) continue;
    const Case& c = cases[index];
    nlohmann::json run = famvr::DeepMerge(resolved, c.overrides);
    if (c.overrides["valve"]["model"] == "first_order") {
      run["valve"] = c.overrides["valve"];
    }
    if (c.overrides["fluid"] == "incompressible") run["fluid"] = "incompressible";
    SimulationConfig config;
    try {
      // The study parser refuses what the previous path could not run; the reference is
      // built past those limits on purpose (here only).
      config = famvr::ParseSimulationConfig(run, c.name);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", c.name.c_str(), e.what());
      continue;
    }
    // A run that leaves the physical domain is a row of its own (the time in the change column).
    const auto simulate = [&](const SimulationConfig& run_config, const char* method, SimulationResult* out) {
      try {
        *out = famvr::Simulate(run_config);
        return true;
      } catch (const famvr::SimulationDomainError& e) {
        std::printf("%s,%s_domain_error,%d,nan,nan,nan,nan,0,%.6g\n", c.name.c_str(), method, run_config.substeps,
                    e.t_s());
        return false;
      }
    };
    double t0 = CpuSeconds();
    SimulationResult stiff;
    if (simulate(config, "stiff", &stiff)) Print(c.name, "stiff", config.substeps, stiff, CpuSeconds() - t0, NAN);
    if (stiff_only) continue;
    SimulationConfig fine = config;
    fine.fluid_valve.integrator = FluidValveParameters::Integrator::kRk4Substeps;
    fine.substeps = start;
    t0 = CpuSeconds();
    SimulationResult previous;
    if (!simulate(fine, "rk4", &previous)) continue;
    Print(c.name, "rk4", fine.substeps, previous, CpuSeconds() - t0, NAN);
    for (int halvings = 0; halvings < max_halvings; ++halvings) {
      if (static_cast<int>(index) % check_every != 0) break;
      fine.substeps *= 2;
      t0 = CpuSeconds();
      SimulationResult r;
      if (!simulate(fine, "rk4", &r)) break;
      const double change = std::max(
          {Rel(r.efficiency, previous.efficiency), Rel(r.IAE_rad_s, previous.IAE_rad_s), Rel(r.E_in_J, previous.E_in_J),
           std::isnan(r.air_mass_drawn_kg) ? 0.0 : Rel(r.air_mass_drawn_kg, previous.air_mass_drawn_kg)});
      Print(c.name, "rk4", fine.substeps, r, CpuSeconds() - t0, change);
      previous = r;
      if (change < converged) break;
    }
  }
  return 0;
}
