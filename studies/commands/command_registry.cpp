#include "studies/commands/command_registry.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "base/input_error.h"
#include "studies/io/input_file.h"

#include "studies/commands/command_list.h"
#include "studies/commands/output_folder.h"
#include "studies/io/atomic_file.h"
#include "studies/io/number_format.h"

namespace famvr::commands {

const char* KindText(OptionKind kind) {
  switch (kind) {
    case OptionKind::kFlag:
      return "FLAG";
    case OptionKind::kInt:
      return "INT";
    case OptionKind::kUInt64:
      return "UINT";
    case OptionKind::kReal:
      return "FLOAT";
    case OptionKind::kText:
      return "TEXT";
    case OptionKind::kPath:
      return "PATH";
    case OptionKind::kIntList:
      return "INT,...";
    case OptionKind::kRealList:
      return "FLOAT,...";
    case OptionKind::kTextList:
      return "TEXT ...";
    case OptionKind::kPathList:
      return "PATH ...";
    case OptionKind::kStudy:
      return "STUDY";
  }
  return "TEXT";
}

const std::vector<CommandEntry>& AllCommands() {
  static const std::vector<CommandEntry> entries = {ActuatorEntry(),
                                                    SensitivityEntry(),
                                                    ControlMapEntry(),
                                                    TransitionMapEntry(),
                                                    ForceStrainEntry(),
                                                    SimulateEntry(),
                                                    FitEntry(),
                                                    IdentifyEntry(),
                                                    SynthesizeCharacterizationEntry(),
                                                    SweepEntry(),
                                                    MergeEntry(),
                                                    TuneEntry(),
                                                    TuneCsfEntry(),
                                                    GsaEntry(),
                                                    AntiChatterEntry(),
                                                    RobustCsfEntry(),
                                                    TransitionRiskEntry(),
                                                    PlanCharacterizationEntry(),
                                                    ReproduceEntry(),
                                                    ExportEntry(),
                                                    RerunEntry(),
                                                    PlotEntry()};
  return entries;
}

const CommandEntry* FindCommand(const std::string& name) {
  for (const CommandEntry& e : AllCommands()) {
    if (e.name == name || e.python == name) return &e;
  }
  return nullptr;
}

void CheckThreadsEnvironment() {
  const char* value = std::getenv("OMP_NUM_THREADS");
  if (value == nullptr) return;
  const std::string text = value;
  bool valid = !text.empty();
  size_t begin = 0;
  while (valid && begin <= text.size()) {
    const size_t comma = std::min(text.find(',', begin), text.size());
    std::string item = text.substr(begin, comma - begin);
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    valid = !item.empty() && item.size() <= 9 && item.find_first_not_of("0123456789") == std::string::npos &&
            std::stol(item) >= 1;
    begin = comma + 1;
  }
  if (!valid) {
    throw InputError("OMP_NUM_THREADS=" + PrintableText(text) +
                     ": expected a whole number of threads >= 1 (or a comma-separated list of them), or unset it; "
                     "--threads N sets the threads of one command");
  }
}

namespace {
std::string Cell(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}
}  // namespace

std::string ArgumentText(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return FormatNumber(v.get<double>());
  if (v.is_array()) {
    std::string joined;
    for (const nlohmann::json& e : v) joined += (joined.empty() ? "" : ",") + ArgumentText(e);
    return joined;
  }
  return v.dump();
}

std::vector<std::string> CommandLineOf(const CommandEntry& entry, const nlohmann::json& arguments) {
  std::vector<std::string> args = {"famvr", entry.name};
  for (const nlohmann::json& o : entry.options) {
    const std::string& key = o["python"].get_ref<const std::string&>();
    const std::string& flag = o["flag"].get_ref<const std::string&>();
    const auto it = arguments.find(key);
    if (it == arguments.end() || it->is_null()) continue;
    if (it->is_object()) return {};
    const bool positional = flag.rfind("--", 0) != 0;
    if (o["kind"] == "FLAG") {
      if (it->is_boolean() && it->get<bool>()) args.push_back(flag);
      continue;
    }
    if (it->is_array() && positional) {
      for (const nlohmann::json& e : *it) args.push_back(ArgumentText(e));
    } else {
      if (!positional) args.push_back(flag);
      args.push_back(ArgumentText(*it));
    }
  }
  return args;
}

std::string CommandOptionsMarkdown() {
  std::ostringstream md;
  md << "## Command options\n\n"
     << "Generated from the commands' option tables (studies/commands/cmd_*.cpp) by `make docs`; do not edit by\n"
     << "hand (a test fails when this section differs from the tables). Every flag is also a keyword of the\n"
     << "Python call (column Python: `famvr.control_map(points=101)`) with the same default and the same checks; "
        "a default that is a\n"
     << "path of data/ is shown as its file name. `--threads`: 0 (the default) means OMP_NUM_THREADS, or all\n"
     << "cores when it is not set, in every command.\n";
  for (const CommandEntry& e : AllCommands()) {
    md << "\n### famvr " << e.name << " (Python: famvr." << e.python << ")\n\n";
    md << "| flag | Python | type | unit | range | default | meaning |\n";
    md << "|---|---|---|---|---|---|---|\n";
    for (const nlohmann::json& o : e.options) {
      std::string range;
      if (o.contains("range")) range = o["range"]["text"].get<std::string>();
      if (o.contains("choices")) {
        for (const auto& c : o["choices"]) range += (range.empty() ? "" : ", ") + c.get<std::string>();
      }
      nlohmann::json d = o["default"];
      if (d.is_string()) {
        // Data-file defaults are absolute paths of this build: the page shows the file name.
        const std::string path = d.get<std::string>();
        const auto slash = path.rfind('/');
        if (slash != std::string::npos) d = "data/" + path.substr(slash + 1);
      }
      md << "| `" << o["flag"].get<std::string>() << "`" << (o["required"].get<bool>() ? " (required)" : "") << " | `"
         << o["python"].get<std::string>() << "` | " << o["kind"].get<std::string>() << " | "
         << o["unit"].get<std::string>() << " | " << Cell(range) << " | "
         << (d.is_null() ? "" : "`" + ArgumentText(d) + "`") << " | " << Cell(o["help"].get<std::string>()) << " |\n";
    }
  }
  return md.str();
}

std::string OutputFolder::Write(const std::string& name, const std::string& contents) {
  if (in_memory_) {
    files_[name] = contents;
    return name;
  }
  EnsureDirectory(dir_);
  const std::string path = dir_ + "/" + name;
  WriteFileAtomically(path, contents);
  if (keep_copies_) files_[name] = contents;
  return path;
}

std::string OutputFolder::WriteFile(const std::string& path, const std::string& contents) {
  if (in_memory_) {
    const auto slash = path.rfind('/');
    const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    files_[name] = contents;
    return name;
  }
  WriteFileAtomically(path, contents);
  if (keep_copies_) files_[path.substr(path.rfind('/') == std::string::npos ? 0 : path.rfind('/') + 1)] = contents;
  return path;
}

}  // namespace famvr::commands
