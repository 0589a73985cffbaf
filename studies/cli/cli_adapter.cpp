#include "studies/cli/cli_adapter.h"

#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "studies/commands/command_registry.h"
#include "studies/io/input_file.h"
#include "studies/io/number_format.h"
#include "studies/io/numeric_field.h"

namespace famvr::cli {

namespace {

using commands::CommandEntry;

/// The text values given for each option (by Python keyword) and the flags set.
struct GivenValues {
  std::map<std::string, std::vector<std::string>> texts;
  std::map<std::string, bool> flags;
};

bool IsList(const std::string& kind) { return kind.find("...") != std::string::npos; }

/// One text value of an option as JSON, by its kind (numbers as plain decimal text).
nlohmann::json Value(const nlohmann::json& option, const std::string& text) {
  const std::string kind = option["kind"].get<std::string>();
  const std::string& flag = option["flag"].get_ref<const std::string&>();
  if (kind.rfind("INT", 0) == 0 || kind == "UINT") {
    long long x = 0;
    const std::string problem = DecimalIntegerProblem(text, &x);
    if (!problem.empty()) throw InputError(flag + ": " + problem);
    return x;
  }
  if (kind.rfind("FLOAT", 0) == 0) {
    double x = 0.0;
    const std::string problem = DecimalNumberProblem(text, &x);
    if (!problem.empty()) throw InputError(flag + ": " + problem);
    return x;
  }
  return text;
}

/// The help line of an option: its meaning, unit and range (the default is shown by CLI11).
std::string HelpText(const nlohmann::json& o) {
  std::string help = o["help"].get<std::string>();
  const std::string unit = o["unit"].get<std::string>();
  if (!unit.empty() && unit != "-") help += " [" + unit + "]";
  if (o.contains("range")) help += " (" + o["range"]["text"].get<std::string>() + ")";
  if (o.contains("choices")) {
    std::string list;
    for (const auto& c : o["choices"]) list += (list.empty() ? "" : ", ") + c.get<std::string>();
    help += " (one of " + list + ")";
  }
  return help;
}

void AddCommand(CLI::App& app, const CommandEntry& entry) {
  CLI::App* cmd = app.add_subcommand(entry.name, entry.description);
  auto given = std::make_shared<GivenValues>();
  for (const nlohmann::json& o : entry.options) {
    const std::string flag = o["flag"].get<std::string>();
    const std::string python = o["python"].get<std::string>();
    const std::string kind = o["kind"].get<std::string>();
    if (kind == "FLAG") {
      cmd->add_flag(flag, given->flags[python], HelpText(o));
      continue;
    }
    CLI::Option* option = cmd->add_option(flag, given->texts[python], HelpText(o));
    option->type_name(kind);
    if (IsList(kind)) {
      if (flag.rfind("--", 0) == 0) option->delimiter(',');
    } else {
      option->expected(1);
    }
    if (o["required"].get<bool>()) option->required();
    const std::string default_text = commands::ArgumentText(o["default"]);
    if (!default_text.empty()) option->default_str(default_text);
  }
  cmd->callback([&entry, given] {
    nlohmann::json arguments = nlohmann::json::object(), typed = nlohmann::json::object();
    for (const nlohmann::json& o : entry.options) {
      const std::string python = o["python"].get<std::string>();
      if (o["kind"] == "FLAG") {
        if (given->flags[python]) arguments[python] = true;
        continue;
      }
      const std::vector<std::string>& texts = given->texts[python];
      if (texts.empty()) continue;
      if (IsList(o["kind"].get<std::string>())) {
        nlohmann::json list = nlohmann::json::array();
        for (const std::string& t : texts) list.push_back(Value(o, t));
        arguments[python] = list;
      } else {
        arguments[python] = Value(o, texts.back());
        typed[python] = texts.back();
      }
    }
    const commands::CommandRun run = entry.run(arguments, {.python_names = false, .progress = true, .texts = &typed});
    if (run.print) std::cout << run.summary.dump(2) << "\n";
    if (run.exit_code != 0) throw CLI::RuntimeError(run.exit_code);
  });
}

}  // namespace

void AddCommands(CLI::App& app) {
  for (const CommandEntry& entry : commands::AllCommands()) AddCommand(app, entry);
}

}  // namespace famvr::cli
