// famvr._famvr: the pybind11 extension under the `famvr` Python package (issue 16).
//
// A thin layer: the actuator model of core/ evaluated over flat float64 arrays, and the
// command run functions of the famvr program (studies/cli/command_runs.h) called with
// their options filled from keyword arguments. One implementation, two front ends: the
// package famvr/__init__.py does the argument checking, broadcasting and conversions.
//
// The GIL is released around every computation (the simulations run on OpenMP threads);
// famvr::InputError becomes famvr.InputError (a ValueError) with the CLI's message.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/pressure_inversion.h"
#include "studies/cli/cli_common.h"
#include "studies/cli/command_runs.h"
#include "studies/io/actuator_file.h"
#include "studies/io/input_error.h"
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
std::optional<T> Get(const py::dict& d, const char* key) {
  if (!d.contains(key) || d[key].is_none()) return std::nullopt;
  return d[key].cast<T>();
}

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

  // simulate: returns (summary.json text, [(columns, [arrays])] per run).
  m.def(
      "simulate",
      [](const std::string& study_file, const std::optional<std::string>& study_text, const std::string& out_dir,
         int every, const std::string& run, const py::dict& ov) {
        cli::SimulateOptions o;
        o.study_file = study_file;
        o.study = ParseStudyText(study_text, study_file);
        o.out_dir = out_dir;
        o.every = every;
        o.run = run;
        o.scheme = Get<std::string>(ov, "scheme");
        o.scenario = Get<std::string>(ov, "scenario");
        o.c_SF = Get<double>(ov, "c_SF");
        o.s_F = Get<double>(ov, "s_F");
        o.s_eps = Get<double>(ov, "s_eps");
        o.KP = Get<double>(ov, "KP");
        o.KI = Get<double>(ov, "KI");
        o.KD = Get<double>(ov, "KD");
        o.Ts_s = Get<double>(ov, "Ts_s");
        o.substeps = Get<int>(ov, "substeps");
        o.units = Get<int>(ov, "units");
        o.M_ext_kg = Get<double>(ov, "M_ext_kg");
        o.psys_kPa = Get<double>(ov, "psys_kPa");
        o.duration_s = Get<double>(ov, "duration_s");
        o.theta_start_deg = Get<double>(ov, "theta_start_deg");
        o.theta_end_deg = Get<double>(ov, "theta_end_deg");
        o.range_deg = Get<double>(ov, "range_deg");
        o.center_deg = Get<double>(ov, "center_deg");
        o.hold_before_s = Get<double>(ov, "hold_before_s");
        o.hold_after_s = Get<double>(ov, "hold_after_s");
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
      },
      py::arg("study_file"), py::arg("study_text"), py::arg("out_dir"), py::arg("every"), py::arg("run"),
      py::arg("overrides"));

  m.def(
      "sweep",
      [](const std::string& study_file, const std::optional<std::string>& study_text, const std::string& out_dir,
         int threads, bool resume, const std::string& shard, bool progress) {
        cli::SweepCommandOptions o;
        o.study_file = study_file;
        o.study = ParseStudyText(study_text, study_file);
        o.out_dir = out_dir;
        o.threads = threads;
        o.resume = resume;
        o.shard = shard;
        o.progress = progress;
        SweepResult result;
        {
          py::gil_scoped_release release;
          result = cli::RunSweepCommand(o);
        }
        return SweepTableDict(result);
      },
      py::arg("study_file"), py::arg("study_text"), py::arg("out_dir"), py::arg("threads"), py::arg("resume"),
      py::arg("shard"), py::arg("progress"));

  m.def(
      "fit",
      [](const std::string& data_file, const std::string& out_file, const std::optional<std::string>& actuator_file,
         int force_order, int strain_order, const std::string& strain_model, const std::string& loss,
         std::optional<double> loss_scale, bool with_constant) {
        cli::FitCommandOptions o;
        o.data_file = data_file;
        o.out_file = out_file;
        o.actuator_file = actuator_file;
        o.force_order = force_order;
        o.strain_order = strain_order;
        o.strain_model = strain_model;
        o.loss = loss;
        o.loss_scale = loss_scale;
        o.with_constant = with_constant;
        nlohmann::json printed;
        {
          py::gil_scoped_release release;
          printed = cli::RunFit(o);
        }
        return printed.dump();
      },
      py::arg("data_file"), py::arg("out_file"), py::arg("actuator_file"), py::arg("force_order"),
      py::arg("strain_order"), py::arg("strain_model"), py::arg("loss"), py::arg("loss_scale"),
      py::arg("with_constant"));

  m.def(
      "transition_map",
      [](const std::string& actuator_file, double strain, double psys_kPa, int units, double c_SF,
         const std::string& out_dir, bool model_error_grid, int grid_points, double scale_min, double scale_max) {
        cli::TransitionMapCliOptions o;
        o.actuator_file = actuator_file.empty() ? cli::DefaultActuatorFile() : actuator_file;
        o.strain = strain;
        o.psys_kPa = psys_kPa;
        o.units = units;
        o.c_SF = c_SF;
        o.out_dir = out_dir;
        o.model_error_grid = model_error_grid;
        o.grid_points = grid_points;
        o.scale_min = scale_min;
        o.scale_max = scale_max;
        nlohmann::json printed;
        {
          py::gil_scoped_release release;
          printed = cli::RunTransitionMap(o);
        }
        return printed.dump();
      },
      py::arg("actuator_file"), py::arg("strain"), py::arg("psys_kPa"), py::arg("units"), py::arg("c_SF"),
      py::arg("out_dir"), py::arg("model_error_grid"), py::arg("grid_points"), py::arg("scale_min"),
      py::arg("scale_max"));

  m.def(
      "tune",
      [](const std::string& study_file, const std::optional<std::string>& study_text, const std::string& out_dir,
         int threads) {
        cli::TuneCommandOptions o;
        o.study_file = study_file;
        o.out_dir = out_dir;
        o.threads = threads;
        if (const auto study = ParseStudyText(study_text, study_file)) {
          o.resolved_study = ResolveStudyReferences(*study, study_file);
        }
        nlohmann::json out;
        {
          py::gil_scoped_release release;
          out = cli::RunTune(o);
        }
        return out.dump();
      },
      py::arg("study_file"), py::arg("study_text"), py::arg("out_dir"), py::arg("threads"));

  m.def(
      "tune_csf",
      [](const std::string& study_file, const std::optional<std::string>& study_text, const std::string& out_dir,
         int threads) {
        cli::TuneCsfCommandOptions o;
        o.study_file = study_file;
        o.out_dir = out_dir;
        o.threads = threads;
        if (const auto study = ParseStudyText(study_text, study_file)) {
          o.resolved_study = ResolveStudyReferences(*study, study_file);
        }
        nlohmann::json out;
        {
          py::gil_scoped_release release;
          out = cli::RunTuneCsf(o);
        }
        return out.dump();
      },
      py::arg("study_file"), py::arg("study_text"), py::arg("out_dir"), py::arg("threads"));

  m.def(
      "export_mat",
      [](const std::string& dir, const std::string& mat_file) {
        cli::ExportCommandOptions o;
        o.dir = dir;
        o.mat_file = mat_file;
        nlohmann::json out;
        {
          py::gil_scoped_release release;
          out = cli::RunExport(o);
        }
        return out.dump();
      },
      py::arg("dir"), py::arg("mat_file"));
}

}  // namespace famvr::python
