#pragma once
// The templates of option_table.h (included at its end).

#include <cmath>
#include <limits>
#include <type_traits>

#include "base/input_error.h"
#include "studies/io/input_file.h"
#include "studies/io/number_format.h"
#include "studies/io/study_file.h"

namespace famvr::commands {

namespace detail {

template <typename T>
struct Unwrap {
  using type = T;
};
template <typename T>
struct Unwrap<std::optional<T>> {
  using type = T;
};

template <typename O, typename T>
constexpr OptionKind KindOfMember(T O::*) {
  using V = typename Unwrap<T>::type;
  if constexpr (std::is_same_v<V, bool>) return OptionKind::kFlag;
  if constexpr (std::is_same_v<V, int> || std::is_same_v<V, long>) return OptionKind::kInt;
  if constexpr (std::is_same_v<V, std::uint64_t>) return OptionKind::kUInt64;
  if constexpr (std::is_same_v<V, double>) return OptionKind::kReal;
  if constexpr (std::is_same_v<V, std::string>) return OptionKind::kText;
  if constexpr (std::is_same_v<V, std::vector<int>>) return OptionKind::kIntList;
  if constexpr (std::is_same_v<V, std::vector<double>>) return OptionKind::kRealList;
  if constexpr (std::is_same_v<V, std::vector<std::string>>) return OptionKind::kTextList;
  return OptionKind::kText;
}

/// A value's text in messages (numbers as FormatNumber, text escaped and quoted).
inline std::string ValueText(const nlohmann::json& v) {
  if (v.is_number_float()) return FormatNumber(v.get<double>());
  if (v.is_string()) return "'" + PrintableText(v.get<std::string>()) + "'";
  return PrintableText(v.dump());
}

inline std::string TypeText(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::boolean:
      return "a bool";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
      return "an integer";
    case nlohmann::json::value_t::number_float:
      return "a number";
    case nlohmann::json::value_t::string:
      return "a text";
    case nlohmann::json::value_t::array:
      return "a list";
    case nlohmann::json::value_t::object:
      return "an object";
    default:
      return "null";
  }
}

/// The name an argument has in messages: "--c-sf:" (CLI) or "simulate: c_SF" (Python).
struct Where {
  std::string name;
  bool python;
  std::string text;  ///< the value as the user typed it (the CLI), shown in messages; empty: from the JSON
};
template <typename O>
Where WhereOf(const Command<O>& command, const Option<O>& option, bool python_names) {
  return python_names ? Where{command.python + ": " + option.python, true, ""} : Where{option.flag + ":", false, ""};
}

[[noreturn]] inline void Refuse(const Where& w, const std::string& what, bool type_error = false) {
  if (type_error) throw ArgumentTypeError(w.name + " " + what);
  throw InputError(w.name + " " + what);
}

/// The value in a message: as typed on the command line where known (a scalar), else from JSON.
inline std::string Shown(const Where& w, const nlohmann::json& v) {
  return !w.text.empty() && !v.is_array() ? PrintableText(w.text) : ValueText(v);
}

template <typename O>
void CheckRange(const Option<O>& option, const Where& w, double x, const nlohmann::json& v) {
  if (!std::isfinite(x)) Refuse(w, "must be finite, got " + Shown(w, v));
  if (option.range && !option.range->Contains(x)) {
    Refuse(w, "must be " + option.range->Text() + ", got " + Shown(w, v));
  }
}

template <typename O>
double Number(const Option<O>& option, const Where& w, const nlohmann::json& v) {
  if (!v.is_number()) Refuse(w, "must be a number, got " + TypeText(v) + " " + ValueText(v), true);
  const double x = v.get<double>();
  CheckRange(option, w, x, v);
  return x;
}

template <typename O, typename I>
I Integer(const Option<O>& option, const Where& w, const nlohmann::json& v) {
  bool integral = v.is_number_integer();
  if (!integral && v.is_number_float()) {
    // 3.0 from a computation is an integer; 3.5 is not (a huge one fails the limits below).
    const double x = v.get<double>();
    integral = std::isfinite(x) && x == std::floor(x);
  }
  if (!integral) Refuse(w, "must be an integer, got " + TypeText(v) + " " + ValueText(v), true);
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<I>::max())) {
    Refuse(w, "must be at most " + std::to_string(std::numeric_limits<I>::max()) + ", got " + ValueText(v));
  }
  const double x = v.get<double>();
  if (x < static_cast<double>(std::numeric_limits<I>::lowest()) ||
      x > static_cast<double>(std::numeric_limits<I>::max())) {
    Refuse(w, "must be between " + std::to_string(std::numeric_limits<I>::lowest()) + " and " +
                  std::to_string(std::numeric_limits<I>::max()) + ", got " + ValueText(v));
  }
  CheckRange(option, w, x, v);
  if (v.is_number_unsigned()) return static_cast<I>(v.get<std::uint64_t>());
  if (v.is_number_integer()) return static_cast<I>(v.get<std::int64_t>());
  return static_cast<I>(x);
}

template <typename O>
std::string Text(const Option<O>& option, const Where& w, const nlohmann::json& v) {
  if (!v.is_string()) Refuse(w, "must be a text, got " + TypeText(v) + " " + ValueText(v), true);
  std::string s = v.get<std::string>();
  if (!option.choices.empty()) {
    bool found = false;
    std::string list;
    for (const std::string& c : option.choices) {
      found = found || c == s;
      list += (list.empty() ? "" : ", ") + c;
    }
    if (!found) Refuse(w, "must be one of " + list + ", got " + ValueText(v));
  }
  if (s.find('\0') != std::string::npos) Refuse(w, "holds a NUL character");
  return s;
}

/// A list from a list, or from one value (a scalar is a list of one).
inline std::vector<nlohmann::json> Elements(const nlohmann::json& v) {
  if (v.is_array()) return std::vector<nlohmann::json>(v.begin(), v.end());
  return {v};
}

template <typename O, typename T>
T Convert(const Option<O>& option, const Where& w, const nlohmann::json& v) {
  if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) Refuse(w, "must be a bool, got " + TypeText(v) + " " + ValueText(v), true);
    return v.get<bool>();
  } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, long> || std::is_same_v<T, std::uint64_t>) {
    return Integer<O, T>(option, w, v);
  } else if constexpr (std::is_same_v<T, double>) {
    return Number(option, w, v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return Text(option, w, v);
  } else {
    using E = typename T::value_type;
    // A number is a list of one number; a text is not a list of texts (a path given where a list
    // of paths belongs is a mistake, not a list of one).
    if constexpr (std::is_same_v<E, std::string>) {
      if (!v.is_array()) Refuse(w, "must be a list of texts, got " + TypeText(v) + " " + ValueText(v), true);
    }
    T out;
    for (const nlohmann::json& e : Elements(v)) out.push_back(Convert<O, E>(option, w, e));
    return out;
  }
}

template <typename T>
nlohmann::json DefaultJson(const T& value) {
  if constexpr (std::is_same_v<T, std::optional<int>> || std::is_same_v<T, std::optional<long>> ||
                std::is_same_v<T, std::optional<double>> || std::is_same_v<T, std::optional<std::string>>) {
    return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return value.empty() ? nlohmann::json(nullptr) : nlohmann::json(value);  // "": not given
  } else {
    return nlohmann::json(value);
  }
}

}  // namespace detail

template <typename O>
OptionKind KindOf(const Option<O>& option) {
  const OptionKind kind = std::visit(
      [](auto member) {
        if constexpr (std::is_same_v<decltype(member), StudyMembers<O>>) {
          return OptionKind::kStudy;
        } else {
          return detail::KindOfMember(member);
        }
      },
      option.member);
  if (!option.path) return kind;
  return kind == OptionKind::kTextList ? OptionKind::kPathList : kind == OptionKind::kText ? OptionKind::kPath : kind;
}

template <typename O>
nlohmann::json Defaults(const Command<O>& command) {
  const O o{};
  nlohmann::json d = nlohmann::json::object();
  for (const Option<O>& option : command.options) {
    d[option.python] = std::visit(
        [&o](auto member) -> nlohmann::json {
          if constexpr (std::is_same_v<decltype(member), StudyMembers<O>>) {
            return nullptr;
          } else {
            return detail::DefaultJson(o.*member);
          }
        },
        option.member);
  }
  return d;
}

template <typename O>
O FromArguments(const Command<O>& command, const nlohmann::json& arguments, bool python_names,
                const nlohmann::json* texts) {
  if (!arguments.is_object()) throw InputError(command.python + ": the arguments must be an object");
  O o{};
  for (auto it = arguments.begin(); it != arguments.end(); ++it) {
    const Option<O>* option = nullptr;
    // (w below: the argument's name in messages)
    for (const Option<O>& candidate : command.options) {
      if (candidate.python == it.key()) option = &candidate;
    }
    if (option == nullptr) {
      throw ArgumentTypeError((python_names ? command.python : command.name) + ": unexpected argument '" +
                              PrintableText(it.key()) + "'");
    }
    const nlohmann::json& v = it.value();
    if (v.is_null()) continue;
    detail::Where w = detail::WhereOf(command, *option, python_names);
    if (texts != nullptr && texts->contains(it.key()) && (*texts)[it.key()].is_string()) {
      w.text = (*texts)[it.key()].template get<std::string>();
    }
    std::visit(
        [&](auto member) {
          if constexpr (std::is_same_v<decltype(member), StudyMembers<O>>) {
            if (v.is_string()) {
              o.*member.file = detail::Text(*option, w, v);
            } else if (v.is_object()) {
              // The study itself: named by its "name" (or "study") in messages; relative paths
              // inside it are taken from the current folder.
              const auto name = v.find("name");
              o.*member.file = name != v.end() && name->is_string() ? name->template get<std::string>() : "study";
              o.*member.json = member.resolve ? ResolveStudyReferences(v, o.*member.file) : v;
            } else {
              detail::Refuse(w, "must be a study file's path or a study object, got " + detail::TypeText(v), true);
            }
          } else {
            using T = std::remove_reference_t<decltype(o.*member)>;
            using V = typename detail::Unwrap<T>::type;
            o.*member = detail::Convert<O, V>(*option, w, v);
          }
        },
        option->member);
  }
  // Required on the command line; a Python call without `out` keeps its files in memory, and
  // the other required arguments are required by the function's signature.
  for (const Option<O>& option : command.options) {
    if (!option.required || python_names) continue;
    const auto it = arguments.find(option.python);
    if (it == arguments.end() || it->is_null()) {
      throw InputError((python_names ? command.python + ": " : std::string()) + MessageName(option, python_names) +
                       " is required");
    }
  }
  for (const Option<O>& option : command.options) {
    const auto it = arguments.find(option.python);
    if (it == arguments.end() || it->is_null() || (it->is_boolean() && !it->template get<bool>())) continue;
    for (const std::string& other_flag : option.excludes) {
      for (const Option<O>& other : command.options) {
        const auto jt = arguments.find(other.python);
        if (other.flag == other_flag && jt != arguments.end() && !jt->is_null() &&
            !(jt->is_boolean() && !jt->template get<bool>())) {
          throw InputError((python_names ? command.python + ": " : std::string()) + MessageName(option, python_names) +
                           " excludes " + MessageName(other, python_names));
        }
      }
    }
  }
  return o;
}

template <typename O>
nlohmann::json Describe(const Command<O>& command) {
  const nlohmann::json defaults = Defaults(command);
  nlohmann::json options = nlohmann::json::array();
  for (const Option<O>& option : command.options) {
    nlohmann::json j = {{"flag", option.flag},
                        {"python", option.python},
                        {"kind", KindText(KindOf(option))},
                        {"unit", option.unit},
                        {"help", option.help},
                        {"required", option.required},
                        {"default", defaults[option.python]}};
    if (option.range) {
      j["range"] = {{"lo", option.range->lo},
                    {"hi", option.range->hi},
                    {"lo_open", option.range->lo_open},
                    {"hi_open", option.range->hi_open},
                    {"text", option.range->Text()}};
    }
    if (!option.choices.empty()) j["choices"] = option.choices;
    if (!option.excludes.empty()) j["excludes"] = option.excludes;
    options.push_back(j);
  }
  return {
      {"name", command.name}, {"python", command.python}, {"description", command.description}, {"options", options}};
}

}  // namespace famvr::commands
