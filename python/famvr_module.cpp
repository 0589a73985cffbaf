// famvr._famvr: the pybind11 extension under the `famvr` Python package (issue 16).
//
// A thin layer: the actuator model of core/ evaluated over flat float64 arrays, and the
// command run functions of the famvr program (studies/cli/command_runs.h, uncertainty_runs.h)
// called with their options structs filled from a dict of keyword arguments (one OptionTable
// per command: Python name -> struct member; the struct's defaults are the CLI's and are
// exported as _famvr.defaults). One implementation, two front ends: the package
// famvr/__init__.py does the argument checking, broadcasting and conversions.
//
// The GIL is released around every computation (the simulations run on OpenMP threads);
// famvr::InputError becomes famvr.InputError (a ValueError) with the CLI's message.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "core/pressure_inversion.h"
#include "studies/cli/cli_common.h"
#include "studies/cli/command_runs.h"
#include "studies/cli/uncertainty_runs.h"
#include "studies/io/actuator_file.h"
#include "studies/io/study_file.h"
#include "studies/sweep/simulation_sweep.h"

namespace py = pybind11;

namespace famvr::python {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A numpy array owning `values` (no copy).
py::array_t<double> ToArray(std::vector<double>&& values) {
  auto* owned = new std::vector<double>(std::move(values));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>({static_cast<py::ssize_t>(owned->size())}, {sizeof(double)}, owned->data(),
                             free_when_done);
}

/// Element i of an input of size n or 1 (a broadcast scalar).
struct Input {
  const double* data;
  bool scalar;
  double operator[](py::ssize_t i) const { return data[scalar ? 0 : i]; }
};
Input View(const Array& a) { return {a.data(), a.size() == 1}; }

/// Applies f(i) -> double to i in [0, n) with the GIL released, on OpenMP threads for
/// large inputs (each element on its own: the result does not depend on the thread count).
template <typename F>
py::array_t<double> Map(py::ssize_t n, F f) {
  py::array_t<double> out(n);
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
#pragma omp parallel for schedule(static) if (n >= 65536)
    for (py::ssize_t i = 0; i < n; ++i) o[i] = f(i);
  }
  return out;
}

/// An actuator file's contents (name, fits' valid range) and its model.
struct PyActuator {
  ActuatorData data;
};

std::optional<nlohmann::json> ParseStudyText(const std::optional<std::string>& text, const std::string& label) {
  if (!text) return std::nullopt;
  try {
    return nlohmann::json::parse(*text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(label + ": not valid JSON (" + e.what() + ")");
  }
}

template <typename T>
struct TypeName {
  static constexpr const char* text = "a number";
};
template <>
struct TypeName<int> {
  static constexpr const char* text = "an int";
};
template <>
struct TypeName<long> {
  static constexpr const char* text = "an int";
};
template <>
struct TypeName<std::uint64_t> {
  static constexpr const char* text = "an int >= 0";
};
template <>
struct TypeName<bool> {
  static constexpr const char* text = "a bool";
};
template <>
struct TypeName<std::string> {
  static constexpr const char* text = "a str";
};
template <typename T>
struct TypeName<std::optional<T>> : TypeName<T> {};
template <typename T>
struct TypeName<std::vector<T>> {
  static constexpr const char* text = "a list";
};

/// The keyword arguments of one command -> its C++ options struct (the struct the CLI's flags
/// fill), one table per command instead of one assignment per field and binding. Keys are the
/// Python names (the CLI's flags in snake_case); a value None keeps the struct's default (the
/// CLI's default), an unknown key or a value of the wrong type raises TypeError naming it.
template <typename O>
class OptionTable {
 public:
  explicit OptionTable(std::string command) : command_(std::move(command)) {}

  template <typename T>
  OptionTable& Add(const char* name, T O::*member) {
    fields_.push_back({name, TypeName<T>::text, [member](O& o, py::handle v) { o.*member = v.cast<T>(); },
                       [member](const O& o) { return py::cast(o.*member); }});
    return *this;
  }

  /// "study" (the file, or the label of a study given as JSON text) and "study_text" (the study,
  /// unresolved or resolved against the label as the command's struct expects).
  OptionTable& Study(std::string O::*file, std::optional<nlohmann::json> O::*json, bool resolve) {
    Add("study", file);
    fields_.push_back({"study_text", "a str", [](O&, py::handle) {}, [](const O&) { return py::object(py::none()); }});
    finish_ = [file, json, resolve](O& o, const py::dict& kw) {
      if (!kw.contains("study_text") || kw["study_text"].is_none()) return;
      const auto study = ParseStudyText(kw["study_text"].cast<std::string>(), o.*file);
      o.*json = resolve ? ResolveStudyReferences(*study, o.*file) : *study;
    };
    return *this;
  }

  O Make(const py::dict& kw) const {
    O o;
    for (const auto& item : kw) {
      const std::string key = py::str(item.first);
      const Field* f = Find(key);
      if (f == nullptr) throw py::type_error(command_ + ": unexpected keyword argument '" + key + "'");
      if (item.second.is_none()) continue;
      try {
        f->set(o, item.second);
      } catch (const py::cast_error&) {
        throw py::type_error(command_ + ": " + key + " must be " + f->type + ", got " +
                             std::string(py::str(py::type::of(item.second).attr("__name__"))));
      }
    }
    if (finish_) finish_(o, kw);
    return o;
  }

  /// {name: the struct's default}: the CLI's defaults, for the docs and the tests.
  py::dict Defaults() const {
    const O o;
    py::dict d;
    for (const Field& f : fields_) d[f.name.c_str()] = f.get(o);
    return d;
  }

 private:
  struct Field {
    std::string name;
    const char* type;
    std::function<void(O&, py::handle)> set;
    std::function<py::object(const O&)> get;
  };
  const Field* Find(const std::string& key) const {
    for (const Field& f : fields_) {
      if (f.name == key) return &f;
    }
    return nullptr;
  }
  std::string command_;
  std::vector<Field> fields_;
  std::function<void(O&, const py::dict&)> finish_;
};

/// Calls run() with the GIL released (the runs use OpenMP threads); the JSON it returns as text.
template <typename F>
std::string Released(F&& run) {
  nlohmann::json out;
  {
    py::gil_scoped_release release;
    out = run();
  }
  return out.dump();
}

/// Binds `name(options: dict)`: the table's struct filled from the dict, handed to run; the
/// table's defaults go to _famvr.defaults[name].
template <typename O, typename Run>
void DefCommand(py::module_& m, const OptionTable<O>& table, const char* name, Run run) {
  m.attr("defaults")[name] = table.Defaults();
  m.def(
      name, [table, run](const py::dict& kw) { return run(table.Make(kw)); }, py::arg("options"));
}

/// DefCommand for a run function returning the JSON the command prints (returned as text).
template <typename O>
void DefJsonCommand(py::module_& m, const OptionTable<O>& table, const char* name, nlohmann::json (*run)(const O&)) {
  DefCommand(m, table, name, [run](const O& o) { return Released([&] { return run(o); }); });
}

/// famvr reproduce's flags (the command builds its own options from them).
struct ReproduceArgs {
  std::string out_dir;
  bool quick = false;
  int threads = 0;
};

py::dict SweepTableDict(const SweepResult& r) {
  const SweepTable& t = r.table;
  py::dict out;
  py::list fields, field_values, metrics, kinds, metric_values;
  for (size_t f = 0; f < t.fields.size(); ++f) {
    fields.append(t.fields[f]);
    py::list column;
    for (const SweepRow& row : t.rows) column.append(py::module_::import("json").attr("loads")(row.values[f].dump()));
    field_values.append(column);
  }
  for (size_t m = 0; m < t.metrics.size(); ++m) {
    metrics.append(t.metrics[m].name);
    kinds.append(t.metrics[m].kind == SweepMetricKind::kReal      ? "real"
                 : t.metrics[m].kind == SweepMetricKind::kInteger ? "integer"
                                                                  : "boolean");
    std::vector<double> column;
    column.reserve(t.rows.size());
    for (const SweepRow& row : t.rows) column.push_back(row.metrics[m]);
    metric_values.append(ToArray(std::move(column)));
  }
  std::vector<double> points;
  for (const SweepRow& row : t.rows) points.push_back(static_cast<double>(row.point));
  out["fields"] = fields;
  out["field_values"] = field_values;
  out["metrics"] = metrics;
  out["metric_kinds"] = kinds;
  out["metric_values"] = metric_values;
  out["points"] = ToArray(std::move(points));
  out["study_id"] = t.study_id;
  out["total_points"] = t.total_points;
  out["wall_s"] = r.wall_s;
  out["threads"] = r.threads;
  out["evaluated_points"] = r.evaluated_points;
  out["resumed_points"] = r.resumed_points;
  out["report"] = r.BriefReport();
  return out;
}

}  // namespace

PYBIND11_MODULE(_famvr, m) {
  m.doc() = "famvr's C++ engine (use the famvr package, not this module directly).";
  m.attr("__version__") = FAMVR_VERSION;
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  m.def("data_path", &cli::DataPath, py::arg("file_name"));

  py::class_<PyActuator>(m, "Actuator")
      .def_static(
          "load", [](const std::string& path) { return PyActuator{LoadActuatorFile(path)}; }, py::arg("path"))
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& label) {
            nlohmann::json j;
            try {
              j = nlohmann::json::parse(text);
            } catch (const nlohmann::json::parse_error& e) {
              throw InputError(label + ": not valid JSON (" + e.what() + ")");
            }
            return PyActuator{ParseActuatorJson(j, label)};
          },
          py::arg("text"), py::arg("label"))
      .def("to_json", [](const PyActuator& a) { return ActuatorToJson(a.data).dump(); })
      .def_property_readonly("name", [](const PyActuator& a) { return a.data.name; })
      .def_property_readonly("pressure_min_Pa", [](const PyActuator& a) { return a.data.pressure_min_pa; })
      .def_property_readonly("pressure_max_Pa", [](const PyActuator& a) { return a.data.pressure_max_pa; })
      .def("validate_supply_pressure", [](const PyActuator& a, double p_sys,
                                          const std::string& where) { ValidateSupplyPressure(a.data, p_sys, where); })
      .def("force",
           [](const PyActuator& a, const Array& p, const Array& eps, py::ssize_t n) {
             const Actuator& act = a.data.actuator;
             const Input P = View(p), E = View(eps);
             return Map(n, [&](py::ssize_t i) { return act.Force(P[i], E[i]); });
           })
      .def("free_strain",
           [](const PyActuator& a, const Array& p, py::ssize_t n) {
             const Actuator& act = a.data.actuator;
             const Input P = View(p);
             return Map(n, [&](py::ssize_t i) { return act.FreeStrain(P[i]); });
           })
      .def("threshold_pressure",
           [](const PyActuator& a, const Array& eps, double p_max, py::ssize_t n) {
             const Actuator& act = a.data.actuator;
             const Input E = View(eps);
             return Map(n, [&](py::ssize_t i) { return act.ThresholdPressure(E[i], p_max); });
           })
      .def("volume",
           [](const PyActuator& a, const Array& eps, py::ssize_t n) {
             const ActuatorGeometry& g = a.data.actuator.geometry();
             const Input E = View(eps);
             return Map(n, [&](py::ssize_t i) { return g.Volume(E[i]); });
           })
      .def("invert",
           [](const PyActuator& a, const Array& force, const Array& eps, const Array& p_sys, int units, py::ssize_t n) {
             const Actuator& act = a.data.actuator;
             const Input F = View(force), E = View(eps), S = View(p_sys);
             py::array_t<double> pressure(n);
             py::array_t<bool> reachable(n);
             double* p = pressure.mutable_data();
             bool* r = reachable.mutable_data();
             {
               py::gil_scoped_release release;
#pragma omp parallel for schedule(static) if (n >= 65536)
               for (py::ssize_t i = 0; i < n; ++i) {
                 const PressureSolution s = SolvePressureForForce(act, F[i], E[i], units, S[i]);
                 p[i] = s.pressure_pa;
                 r[i] = s.reachable;
               }
             }
             return py::make_tuple(pressure, reachable);
           });

  m.attr("defaults") = py::dict();

  // simulate: returns (summary.json text, [(columns, [arrays])] per run).
  using cli::SimulateOptions;
  OptionTable<SimulateOptions> simulate("simulate");
  simulate.Study(&SimulateOptions::study_file, &SimulateOptions::study, false)
      .Add("out", &SimulateOptions::out_dir)
      .Add("every", &SimulateOptions::every)
      .Add("run", &SimulateOptions::run)
      .Add("scheme", &SimulateOptions::scheme)
      .Add("scenario", &SimulateOptions::scenario)
      .Add("c_SF", &SimulateOptions::c_SF)
      .Add("s_F", &SimulateOptions::s_F)
      .Add("s_eps", &SimulateOptions::s_eps)
      .Add("KP", &SimulateOptions::KP)
      .Add("KI", &SimulateOptions::KI)
      .Add("KD", &SimulateOptions::KD)
      .Add("Ts_s", &SimulateOptions::Ts_s)
      .Add("substeps", &SimulateOptions::substeps)
      .Add("hysteresis", &SimulateOptions::hysteresis)
      .Add("min_dwell_s", &SimulateOptions::min_dwell_s)
      .Add("units", &SimulateOptions::units)
      .Add("M_ext_kg", &SimulateOptions::M_ext_kg)
      .Add("psys_kPa", &SimulateOptions::psys_kPa)
      .Add("duration_s", &SimulateOptions::duration_s)
      .Add("theta_start_deg", &SimulateOptions::theta_start_deg)
      .Add("theta_end_deg", &SimulateOptions::theta_end_deg)
      .Add("range_deg", &SimulateOptions::range_deg)
      .Add("center_deg", &SimulateOptions::center_deg)
      .Add("hold_before_s", &SimulateOptions::hold_before_s)
      .Add("hold_after_s", &SimulateOptions::hold_after_s)
      .Add("fluid", &SimulateOptions::fluid)
      .Add("valve", &SimulateOptions::valve)
      .Add("valve_tau_s", &SimulateOptions::valve_tau_s)
      .Add("valve_C", &SimulateOptions::valve_C)
      .Add("valve_b_c", &SimulateOptions::valve_b_c)
      .Add("valve_dP_band_Pa", &SimulateOptions::valve_dP_band_Pa);
  DefCommand(m, simulate, "simulate", [](const SimulateOptions& o) {
    cli::SimulateRecord record;
    {
      py::gil_scoped_release release;
      cli::RunSimulate(o, &record);
    }
    py::list traces;
    for (cli::SimulateTrace& t : record.traces) {
      py::list columns;
      for (std::vector<double>& v : t.values) columns.append(ToArray(std::move(v)));
      traces.append(py::make_tuple(t.columns, columns));
    }
    return py::make_tuple(record.summary.dump(), traces);
  });

  using cli::SweepCommandOptions;
  OptionTable<SweepCommandOptions> sweep("sweep");
  sweep.Study(&SweepCommandOptions::study_file, &SweepCommandOptions::study, false)
      .Add("out", &SweepCommandOptions::out_dir)
      .Add("threads", &SweepCommandOptions::threads)
      .Add("resume", &SweepCommandOptions::resume)
      .Add("shard", &SweepCommandOptions::shard)
      .Add("progress", &SweepCommandOptions::progress);
  DefCommand(m, sweep, "sweep", [](const SweepCommandOptions& o) {
    SweepResult result;
    {
      py::gil_scoped_release release;
      result = cli::RunSweepCommand(o);
    }
    return SweepTableDict(result);
  });

  using cli::FitCommandOptions;
  OptionTable<FitCommandOptions> fit("fit");
  fit.Add("data", &FitCommandOptions::data_file)
      .Add("out", &FitCommandOptions::out_file)
      .Add("actuator", &FitCommandOptions::actuator_file)
      .Add("force_order", &FitCommandOptions::force_order)
      .Add("strain_order", &FitCommandOptions::strain_order)
      .Add("strain_model", &FitCommandOptions::strain_model)
      .Add("loss", &FitCommandOptions::loss)
      .Add("loss_scale", &FitCommandOptions::loss_scale)
      .Add("with_constant", &FitCommandOptions::with_constant);
  DefJsonCommand(m, fit, "fit", &cli::RunFit);

  using cli::ActuatorCommandOptions;
  OptionTable<ActuatorCommandOptions> actuator("actuator");
  actuator.Add("actuator", &ActuatorCommandOptions::actuator_file)
      .Add("pressure_kPa", &ActuatorCommandOptions::pressure_kPa)
      .Add("strain", &ActuatorCommandOptions::strain)
      .Add("invert_force_N", &ActuatorCommandOptions::invert_force_N)
      .Add("units", &ActuatorCommandOptions::units)
      .Add("psys_kPa", &ActuatorCommandOptions::psys_kPa);
  DefJsonCommand(m, actuator, "actuator", &cli::RunActuator);

  using cli::SensitivityCliOptions;
  OptionTable<SensitivityCliOptions> sensitivity("sensitivity");
  sensitivity.Add("actuator", &SensitivityCliOptions::actuator_file)
      .Add("pressure_kPa", &SensitivityCliOptions::pressure_kPa)
      .Add("strain", &SensitivityCliOptions::strain)
      .Add("units", &SensitivityCliOptions::units)
      .Add("psys_kPa", &SensitivityCliOptions::psys_kPa)
      .Add("fd_step", &SensitivityCliOptions::fd_step)
      .Add("grid", &SensitivityCliOptions::grid)
      .Add("out", &SensitivityCliOptions::out_dir)
      .Add("p_min_kPa", &SensitivityCliOptions::p_min_kPa)
      .Add("p_max_kPa", &SensitivityCliOptions::p_max_kPa)
      .Add("pressure_points", &SensitivityCliOptions::pressure_points)
      .Add("strain_points", &SensitivityCliOptions::strain_points);
  DefJsonCommand(m, sensitivity, "sensitivity", &cli::RunSensitivity);

  using cli::ControlMapCliOptions;
  OptionTable<ControlMapCliOptions> control_map("control_map");
  control_map.Add("actuator", &ControlMapCliOptions::actuator_file)
      .Add("strain", &ControlMapCliOptions::strain)
      .Add("psys_kPa", &ControlMapCliOptions::psys_kPa)
      .Add("units", &ControlMapCliOptions::units)
      .Add("c_SF", &ControlMapCliOptions::c_SF)
      .Add("hysteresis", &ControlMapCliOptions::hysteresis)
      .Add("points", &ControlMapCliOptions::points)
      .Add("range_factor", &ControlMapCliOptions::range_factor)
      .Add("out", &ControlMapCliOptions::out_dir);
  DefJsonCommand(m, control_map, "control_map", &cli::RunControlMap);

  using cli::TransitionMapCliOptions;
  OptionTable<TransitionMapCliOptions> transition_map("transition_map");
  transition_map.Add("actuator", &TransitionMapCliOptions::actuator_file)
      .Add("strain", &TransitionMapCliOptions::strain)
      .Add("psys_kPa", &TransitionMapCliOptions::psys_kPa)
      .Add("units", &TransitionMapCliOptions::units)
      .Add("c_SF", &TransitionMapCliOptions::c_SF)
      .Add("hysteresis", &TransitionMapCliOptions::hysteresis)
      .Add("out", &TransitionMapCliOptions::out_dir)
      .Add("model_error_grid", &TransitionMapCliOptions::model_error_grid)
      .Add("grid_points", &TransitionMapCliOptions::grid_points)
      .Add("scale_min", &TransitionMapCliOptions::scale_min)
      .Add("scale_max", &TransitionMapCliOptions::scale_max);
  DefJsonCommand(m, transition_map, "transition_map", &cli::RunTransitionMap);

  using cli::ForceStrainCliOptions;
  OptionTable<ForceStrainCliOptions> force_strain("force_strain");
  force_strain.Add("actuator", &ForceStrainCliOptions::actuator_file)
      .Add("psys_kPa", &ForceStrainCliOptions::psys_kPa)
      .Add("units", &ForceStrainCliOptions::units)
      .Add("c_SF", &ForceStrainCliOptions::c_SF)
      .Add("strain_points", &ForceStrainCliOptions::strain_points)
      .Add("out", &ForceStrainCliOptions::out_dir);
  DefJsonCommand(m, force_strain, "force_strain", &cli::RunForceStrain);

  using cli::TuneCommandOptions;
  OptionTable<TuneCommandOptions> tune("tune");
  tune.Study(&TuneCommandOptions::study_file, &TuneCommandOptions::resolved_study, true)
      .Add("out", &TuneCommandOptions::out_dir)
      .Add("threads", &TuneCommandOptions::threads);
  DefJsonCommand(m, tune, "tune", &cli::RunTune);

  using cli::TuneCsfCommandOptions;
  OptionTable<TuneCsfCommandOptions> tune_csf("tune_csf");
  tune_csf.Study(&TuneCsfCommandOptions::study_file, &TuneCsfCommandOptions::resolved_study, true)
      .Add("out", &TuneCsfCommandOptions::out_dir)
      .Add("threads", &TuneCsfCommandOptions::threads);
  DefJsonCommand(m, tune_csf, "tune_csf", &cli::RunTuneCsf);

  using cli::AntiChatterCommandOptions;
  OptionTable<AntiChatterCommandOptions> anti_chatter("anti_chatter");
  anti_chatter.Study(&AntiChatterCommandOptions::study_file, &AntiChatterCommandOptions::resolved_study, true)
      .Add("out", &AntiChatterCommandOptions::out_dir)
      .Add("threads", &AntiChatterCommandOptions::threads);
  DefJsonCommand(m, anti_chatter, "anti_chatter", &cli::RunAntiChatterCommand);

  using cli::GsaCommandOptions;
  OptionTable<GsaCommandOptions> gsa("gsa");
  gsa.Add("study", &GsaCommandOptions::study_file)
      .Add("out", &GsaCommandOptions::out_dir)
      .Add("analyze", &GsaCommandOptions::analyze_dir)
      .Add("threads", &GsaCommandOptions::threads)
      .Add("resume", &GsaCommandOptions::resume)
      .Add("design_only", &GsaCommandOptions::design_only)
      .Add("shard", &GsaCommandOptions::shard);
  DefJsonCommand(m, gsa, "gsa", &cli::RunGsaCommand);

  using cli::RobustCsfCommandOptions;
  OptionTable<RobustCsfCommandOptions> robust_csf("robust_csf");
  robust_csf.Study(&RobustCsfCommandOptions::study_file, &RobustCsfCommandOptions::resolved_study, true)
      .Add("fit", &RobustCsfCommandOptions::fit_file)
      .Add("out", &RobustCsfCommandOptions::out_dir)
      .Add("threads", &RobustCsfCommandOptions::threads)
      .Add("resume", &RobustCsfCommandOptions::resume)
      .Add("draws", &RobustCsfCommandOptions::draws)
      .Add("alpha", &RobustCsfCommandOptions::alpha);
  DefJsonCommand(m, robust_csf, "robust_csf", &cli::RunRobustCsf);

  using cli::TransitionRiskCommandOptions;
  OptionTable<TransitionRiskCommandOptions> transition_risk("transition_risk");
  transition_risk.Add("fit", &TransitionRiskCommandOptions::fit_file)
      .Add("out", &TransitionRiskCommandOptions::out_dir)
      .Add("actuator", &TransitionRiskCommandOptions::actuator_file)
      .Add("draws", &TransitionRiskCommandOptions::draws)
      .Add("seed", &TransitionRiskCommandOptions::seed)
      .Add("c_SF", &TransitionRiskCommandOptions::c_SF)
      .Add("strain", &TransitionRiskCommandOptions::strain)
      .Add("strain_points", &TransitionRiskCommandOptions::strain_points)
      .Add("units", &TransitionRiskCommandOptions::units)
      .Add("psys_kPa", &TransitionRiskCommandOptions::psys_kPa)
      .Add("threads", &TransitionRiskCommandOptions::threads);
  DefJsonCommand(m, transition_risk, "transition_risk", &cli::RunTransitionRisk);

  using cli::PlanCharacterizationCommandOptions;
  OptionTable<PlanCharacterizationCommandOptions> plan("plan_characterization");
  plan.Add("out", &PlanCharacterizationCommandOptions::out_dir)
      .Add("actuator", &PlanCharacterizationCommandOptions::actuator_file)
      .Add("points", &PlanCharacterizationCommandOptions::points)
      .Add("noise_scales", &PlanCharacterizationCommandOptions::noise_scales)
      .Add("force_sigma_N", &PlanCharacterizationCommandOptions::force_sigma_n)
      .Add("strain_sigma", &PlanCharacterizationCommandOptions::strain_sigma)
      .Add("replicates", &PlanCharacterizationCommandOptions::replicates)
      .Add("seed", &PlanCharacterizationCommandOptions::seed)
      .Add("draws", &PlanCharacterizationCommandOptions::draws)
      .Add("c_SF_from", &PlanCharacterizationCommandOptions::c_SF_from)
      .Add("c_SF_to", &PlanCharacterizationCommandOptions::c_SF_to)
      .Add("c_SF_count", &PlanCharacterizationCommandOptions::c_SF_count)
      .Add("alpha", &PlanCharacterizationCommandOptions::alpha)
      .Add("arm", &PlanCharacterizationCommandOptions::arm_file)
      .Add("lift_deg", &PlanCharacterizationCommandOptions::lift_deg)
      .Add("force_order", &PlanCharacterizationCommandOptions::force_order)
      .Add("strain_order", &PlanCharacterizationCommandOptions::strain_order)
      .Add("study", &PlanCharacterizationCommandOptions::study_file)
      .Add("closed_loop_draws", &PlanCharacterizationCommandOptions::closed_loop_draws)
      .Add("threads", &PlanCharacterizationCommandOptions::threads);
  DefJsonCommand(m, plan, "plan_characterization", &cli::RunPlanCharacterization);

  using cli::SynthesizeCommandOptions;
  OptionTable<SynthesizeCommandOptions> synthesize("synthesize_characterization");
  synthesize.Add("actuator", &SynthesizeCommandOptions::actuator_file)
      .Add("out", &SynthesizeCommandOptions::out_file)
      .Add("seed", &SynthesizeCommandOptions::seed)
      .Add("repeats", &SynthesizeCommandOptions::repeats)
      .Add("force_sigma_N", &SynthesizeCommandOptions::force_sigma_n)
      .Add("strain_sigma", &SynthesizeCommandOptions::strain_sigma);
  DefJsonCommand(m, synthesize, "synthesize_characterization", &cli::RunSynthesize);

  using cli::MergeCommandOptions;
  OptionTable<MergeCommandOptions> merge("merge");
  merge.Add("dirs", &MergeCommandOptions::inputs).Add("out", &MergeCommandOptions::out_dir);
  DefJsonCommand(m, merge, "merge", &cli::RunMerge);

  OptionTable<ReproduceArgs> reproduce("reproduce");
  reproduce.Add("out", &ReproduceArgs::out_dir)
      .Add("quick", &ReproduceArgs::quick)
      .Add("threads", &ReproduceArgs::threads);
  DefCommand(m, reproduce, "reproduce", [](const ReproduceArgs& o) {
    return Released([&] { return cli::RunReproduceCommand(o.out_dir, o.quick, o.threads); });
  });

  using cli::ExportCommandOptions;
  OptionTable<ExportCommandOptions> export_mat("export_mat");
  export_mat.Add("dir", &ExportCommandOptions::dir).Add("mat_file", &ExportCommandOptions::mat_file);
  DefJsonCommand(m, export_mat, "export_mat", &cli::RunExport);
}

}  // namespace famvr::python
