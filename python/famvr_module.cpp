// famvr._famvr: the pybind11 extension under the `famvr` Python package (issue 16).
//
// A thin front end: the actuator model of core/ evaluated over flat float64 arrays, and every
// command of the command layer (studies/commands/command_registry.h) through one call: the
// keyword arguments become the JSON object the command's option table validates (the CLI's
// flags go through the same table), the result comes back as dicts and arrays, never through
// files. The package famvr/__init__.py makes one function per command from _famvr.commands().
//
// The GIL is released around every computation (the simulations run on OpenMP threads);
// famvr::InputError becomes famvr.InputError (a ValueError) with the CLI's message.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "core/pressure_inversion.h"
#include "studies/commands/command_common.h"
#include "studies/commands/command_registry.h"
#include "studies/io/actuator_file.h"
#include "studies/io/provenance.h"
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

/// A Python argument as JSON (None, bool, int, float, str, list/tuple, dict). Numbers stay
/// what they are (a NaN reaches the option table, which refuses it by name); anything else
/// (complex, bytes, objects) raises TypeError naming the keyword.
nlohmann::json ToJson(py::handle v, const std::string& where) {
  if (v.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) {
    try {
      return v.cast<long long>();
    } catch (const py::cast_error&) {
    }
    try {
      return v.cast<unsigned long long>();
    } catch (const py::cast_error&) {
    }
    return v.cast<double>();  // beyond 64 bits: the table names the range it misses
  }
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    nlohmann::json a = nlohmann::json::array();
    for (py::handle e : v) a.push_back(ToJson(e, where));
    return a;
  }
  if (py::isinstance<py::dict>(v)) {
    nlohmann::json o = nlohmann::json::object();
    for (const auto& item : v.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first)) throw py::type_error(where + ": a dict key must be a str");
      o[item.first.cast<std::string>()] = ToJson(item.second, where);
    }
    return o;
  }
  throw py::type_error(where + " must be a number, a str, a bool, a list or a dict, got " +
                       std::string(py::str(py::type::of(v).attr("__name__"))));
}

/// A JSON value as a Python object (dict, list, str, int, float, bool, None).
py::object ToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = ToPython(it.value());
      return d;
    }
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const nlohmann::json& e : j) l.append(ToPython(e));
      return l;
    }
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    default:
      return py::none();
  }
}

/// A command's in-memory table as [(column, kind, values)]: float64 arrays for numbers, lists for
/// values.
py::list TableColumns(commands::Table& t) {
  py::list columns;
  for (commands::Column& c : t.columns) {
    if (c.kind == "value") {
      py::list values;
      for (const nlohmann::json& v : c.values) values.append(ToPython(v));
      columns.append(py::make_tuple(c.name, c.kind, values));
    } else {
      columns.append(py::make_tuple(c.name, c.kind, ToArray(std::move(c.numbers))));
    }
  }
  return columns;
}

/// Sends std::cerr into `to` while alive (nothing when `to` is null), and back when it ends, also
/// by an exception. One call at a time per process (the Python front end's calls).
class StderrCapture {
 public:
  explicit StderrCapture(std::ostringstream* to) : old_(to != nullptr ? std::cerr.rdbuf(to->rdbuf()) : nullptr) {}
  ~StderrCapture() {
    if (old_ != nullptr) std::cerr.rdbuf(old_);
  }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

 private:
  std::streambuf* old_;
};

/// _famvr.call(name, kwargs, progress): runs the command with the GIL released; returns
/// (summary dict, {file name: contents} of the files kept in memory, [(table name, columns)]).
py::tuple Call(const std::string& name, const py::dict& kwargs, bool progress) {
  const commands::CommandEntry* entry = commands::FindCommand(name);
  if (entry == nullptr) throw py::value_error("famvr has no command '" + name + "'");
  nlohmann::json arguments = nlohmann::json::object();
  for (const auto& item : kwargs) {
    const std::string key = py::str(item.first);
    arguments[key] = ToJson(item.second, entry->python + ": " + key);
  }
  // The outputs' provenance records the famvr command line that repeats this call (famvr rerun).
  const std::vector<std::string> command_line = commands::CommandLineOf(*entry, arguments);
  std::vector<const char*> argv;
  for (const std::string& a : command_line) argv.push_back(a.c_str());
  SetCommandLine(static_cast<int>(argv.size()), argv.data());
  commands::CommandRun run;
  std::ostringstream captured;
  {
    // Silent unless asked: without progress, what the command writes on stderr (its report and
    // progress lines) is kept here; its warnings become Python warnings below.
    const StderrCapture capture(progress ? nullptr : &captured);
    py::gil_scoped_release release;
    run = entry->run(arguments, {.python_names = true, .progress = progress, .in_memory = true});
  }
  std::istringstream lines(captured.str());
  for (std::string line; std::getline(lines, line);) {
    if (line.find("warning: ") != std::string::npos && PyErr_WarnEx(PyExc_UserWarning, line.c_str(), 1) != 0) {
      throw py::error_already_set();
    }
  }
  py::dict files;
  for (const auto& [file, contents] : run.files) files[py::str(file)] = py::bytes(contents).attr("decode")("utf-8");
  py::list tables;
  for (commands::Table& t : run.tables) tables.append(py::make_tuple(t.name, TableColumns(t)));
  return py::make_tuple(ToPython(run.summary), files, tables, run.exit_code);
}

}  // namespace

PYBIND11_MODULE(_famvr, m) {
  m.doc() = "famvr's C++ engine (use the famvr package, not this module directly).";
  m.attr("__version__") = FAMVR_VERSION;
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  // After InputError, so that it is tried first: a value of the wrong type is a TypeError.
  py::register_exception<commands::ArgumentTypeError>(m, "ArgumentTypeError", PyExc_TypeError);

  m.def("data_path", &commands::DataPath, py::arg("file_name"));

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
      .def_property_readonly("resistive", [](const PyActuator& a) { return a.data.actuator.resistive(); })
      .def("bulge_mm",
           [](const PyActuator& a, const Array& p, const Array& eps, py::ssize_t n) {
             const Actuator& act = a.data.actuator;
             const Input P = View(p), E = View(eps);
             return Map(n, [&](py::ssize_t i) {  // X29
               return 1e3 * BulgeM(act.geometry().l0_m, act.Compression(P[i], E[i]));
             });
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

  // Every command of the registry (studies/commands/): its options (flag, python keyword, kind,
  // unit, range, default, help) for the package's signatures, docs and defaults, and one call.
  m.def("commands", [] {
    nlohmann::json all = nlohmann::json::array();
    for (const commands::CommandEntry& e : commands::AllCommands()) {
      all.push_back({{"name", e.name},
                     {"python", e.python},
                     {"description", e.description},
                     {"options", e.options},
                     {"defaults", e.defaults}});
    }
    return ToPython(all);
  });
  m.def("call", &Call, py::arg("name"), py::arg("kwargs"), py::arg("progress") = false);
}

}  // namespace famvr::python
