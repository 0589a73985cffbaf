// famvr rerun DIR: repeats a result from its own record (the "provenance" of its JSON,
// studies/io/provenance.h) and says whether the new files match the old ones.
//
// The recorded command line is run again by this famvr, in the recorded working folder
// when it still exists, with --out pointing to a fresh folder and every file the run read
// replayed from its recorded content ("files_read", base/input_files.h: a study, the files it
// names, actuator files of a bundle, a points_file; so a file edited or removed since does not
// change the rerun). The temporary folder is removed on every exit. Then every JSON and CSV file of DIR is compared
// with its namesake: JSON values exactly, except timing fields (wall_s, ...), thread and rank counts, the provenance
// block and strings holding a path; CSV cells exactly, except cells holding a path.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "studies/commands/command_common.h"
#include "studies/commands/command_list.h"
#include "studies/io/atomic_file.h"
#include "studies/io/install_paths.h"
#include "studies/io/json_fields.h"
#include "studies/io/provenance.h"

namespace famvr::commands {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct RerunOptions {
  std::string dir;
  std::string out_dir;  ///< keep the rerun's files here (default: a temporary folder, removed)
};

/// The JSON file of `target` (a file, or a folder's first JSON with a provenance record). A
/// command whose output is one file that is not JSON (synthesize-characterization's CSV, export's
/// MAT-file) records it in FILE.json beside it (OutputRecordPath), found from FILE too.
std::string FindRecord(const fs::path& target) {
  if (fs::is_regular_file(target)) {
    if (target.extension() != ".json" && fs::is_regular_file(OutputRecordPath(target.string()))) {
      return OutputRecordPath(target.string());
    }
    return target.string();
  }
  std::vector<fs::path> candidates;
  for (const auto& e : fs::directory_iterator(target)) {
    if (e.is_regular_file() && e.path().extension() == ".json") candidates.push_back(e.path());
  }
  std::sort(candidates.begin(), candidates.end());
  // A reproduce folder's manifest describes the whole run; prefer it.
  std::stable_partition(candidates.begin(), candidates.end(),
                        [](const fs::path& p) { return p.filename() == "manifest.json"; });
  for (const fs::path& p : candidates) {
    try {
      const json j = ReadJsonFile(p.string());
      if (j.is_object() && j.contains("provenance") && j["provenance"].contains("command_line")) return p.string();
    } catch (const InputError&) {
    }
  }
  throw InputError(target.string() + ": no JSON file with a \"provenance\" record (an output of famvr " +
                   FamvrVersion() + " or later)");
}

/// Index of the value of `flag` in args ("--flag value"), or of "--flag=value" itself; -1 if absent.
int FlagIndex(const std::vector<std::string>& args, const std::string& flag, bool* joined) {
  for (size_t i = 1; i < args.size(); ++i) {
    if (args[i] == flag && i + 1 < args.size()) {
      *joined = false;
      return static_cast<int>(i + 1);
    }
    if (args[i].rfind(flag + "=", 0) == 0) {
      *joined = true;
      return static_cast<int>(i);
    }
  }
  return -1;
}

std::string FlagValue(const std::vector<std::string>& args, const std::string& flag) {
  bool joined = false;
  const int i = FlagIndex(args, flag, &joined);
  if (i < 0) return "";
  return joined ? args[i].substr(flag.size() + 1) : args[i];
}

void SetFlag(std::vector<std::string>& args, const std::string& flag, const std::string& value) {
  bool joined = false;
  const int i = FlagIndex(args, flag, &joined);
  if (i >= 0) args[i] = joined ? flag + "=" + value : value;
}

/// A recorded study's actuator / arm objects are complete: drop their "file" so the rerun does not
/// read the original files again.
void DropFileReferences(json& j) {
  if (!j.is_object()) return;
  for (const char* key : {"actuator", "arm"}) {
    if (j.contains(key) && j[key].is_object() && j[key].size() > 1) j[key].erase("file");
  }
  if (j.contains("runs") && j["runs"].is_array()) {
    for (json& run : j["runs"]) DropFileReferences(run);
  }
}

bool IgnoredKey(const std::string& key) {
  return key == "provenance" || key == "threads" || key == "ranks" || key.find("wall") != std::string::npos ||
         key.ends_with("_per_s") || key.ends_with("_rate");
}

/// A file path (an output of one run names its own folder and the inputs it was given).
bool LooksLikePath(const std::string& s) {
  return s.find('/') != std::string::npos || s.ends_with(".json") || s.ends_with(".csv") || s.ends_with(".mat");
}

/// The recorded --out and the rerun's (a record names its own output folder, "o_rep" as much as "a/b").
std::pair<std::string, std::string> g_out_paths;

/// The first difference between a and b as a JSON pointer, "" if none.
std::string FirstDifference(const json& a, const json& b, const std::string& where) {
  if (a.is_string() && b.is_string() && LooksLikePath(a.get<std::string>()) && LooksLikePath(b.get<std::string>()))
    return "";
  if (a.is_string() && b.is_string() && a.get<std::string>() == g_out_paths.first &&
      b.get<std::string>() == g_out_paths.second)
    return "";
  if (a.type() != b.type() && !(a.is_number() && b.is_number())) return where.empty() ? "/" : where;
  if (a.is_object()) {
    for (const auto& item : a.items()) {
      if (IgnoredKey(item.key())) continue;
      if (!b.contains(item.key())) return where + "/" + item.key();
      const std::string d = FirstDifference(item.value(), b[item.key()], where + "/" + item.key());
      if (!d.empty()) return d;
    }
    for (const auto& item : b.items()) {
      if (!IgnoredKey(item.key()) && !a.contains(item.key())) return where + "/" + item.key();
    }
    return "";
  }
  if (a.is_array()) {
    if (a.size() != b.size())
      return where + " (length " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + ")";
    for (size_t i = 0; i < a.size(); ++i) {
      const std::string d = FirstDifference(a[i], b[i], where + "/" + std::to_string(i));
      if (!d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : (where.empty() ? "/" : where);
}

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

std::string CsvDifference(const std::string& a, const std::string& b) {
  std::istringstream in_a(a), in_b(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(in_a, la)), more_b = static_cast<bool>(std::getline(in_b, lb));
    if (!more_a && !more_b) return "";
    if (more_a != more_b) return "line " + std::to_string(line) + " (one file is longer)";
    if (la == lb) continue;
    const std::vector<std::string> ca = SplitCells(la), cb = SplitCells(lb);
    if (ca.size() != cb.size()) return "line " + std::to_string(line) + " (cell count)";
    for (size_t i = 0; i < ca.size(); ++i) {
      if (ca[i] != cb[i] && !(LooksLikePath(ca[i]) && LooksLikePath(cb[i]))) {
        return "line " + std::to_string(line) + ", cell " + std::to_string(i + 1) + ": " + ca[i] + " vs " + cb[i];
      }
    }
  }
}

/// MAT-files (level 5) byte for byte after their 128-byte header, whose text holds the time of writing.
std::string MatDifference(const std::string& a, const std::string& b) {
  constexpr size_t kHeader = 128;
  if (a.size() < kHeader || b.size() < kHeader) return "not a MAT-file (shorter than its header)";
  if (a.size() != b.size()) return "size " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " bytes";
  const auto [ia, ib] = std::mismatch(a.begin() + kHeader, a.end(), b.begin() + kHeader);
  return ia == a.end() ? "" : "byte " + std::to_string(ia - a.begin());
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The famvr program that repeats the run: this process when it is famvr, else (the Python
/// module) $FAMVR_BINARY, set by the package to the build's or installation's famvr.
std::string FamvrProgram() {
  const std::string self = ExecutablePath();
  if (fs::path(self).filename() == "famvr") return self;
  const char* env = std::getenv("FAMVR_BINARY");
  if (env != nullptr && *env != '\0') {
    if (!fs::is_regular_file(env)) throw InputError("FAMVR_BINARY " + PrintableText(env) + ": no such program");
    return env;
  }
  throw InputError("rerun: the famvr program is needed to repeat a run and was not found (set FAMVR_BINARY)");
}

/// SIGINT, SIGTERM or SIGHUP during a rerun (issue 29): the handler only notes the signal and
/// passes it on to the repeated command (both async-signal-safe); RunRerun then removes its
/// temporary folder and ends by the same signal (docs/decisions.md).
volatile sig_atomic_t g_rerun_signal = 0;
volatile pid_t g_rerun_child = 0;

void NoteRerunSignal(int signal_number) {
  g_rerun_signal = signal_number;
  if (g_rerun_child > 0) ::kill(g_rerun_child, signal_number);
}

/// The handlers while a rerun runs; the previous ones come back when it ends.
class RerunSignals {
 public:
  RerunSignals() {
    g_rerun_signal = 0;
    g_rerun_child = 0;
    for (size_t i = 0; i < kSignals.size(); ++i) {
      struct sigaction action {};
      action.sa_handler = NoteRerunSignal;
      sigemptyset(&action.sa_mask);
      ::sigaction(kSignals[i], &action, &previous_[i]);
      if (previous_[i].sa_handler == SIG_IGN) ::sigaction(kSignals[i], &previous_[i], nullptr);  // still ignored
    }
  }
  ~RerunSignals() { Restore(); }
  RerunSignals(const RerunSignals&) = delete;
  RerunSignals& operator=(const RerunSignals&) = delete;
  /// After `cleanup`: the process ends by the noted signal under the previous handler (the default:
  /// terminated by it; a caller's handler, e.g. Python's, runs and the rerun reports an error).
  template <class Cleanup>
  void EndIfSignalled(Cleanup cleanup) {
    const int signal_number = g_rerun_signal;
    if (signal_number == 0) return;
    cleanup();
    Restore();
    ::raise(signal_number);
    throw InputError("rerun: interrupted by signal " + std::to_string(signal_number));
  }

 private:
  void Restore() {
    if (restored_) return;
    restored_ = true;
    for (size_t i = 0; i < kSignals.size(); ++i) ::sigaction(kSignals[i], &previous_[i], nullptr);
  }
  static constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};
  std::array<struct sigaction, 3> previous_{};
  bool restored_ = false;
};

/// Runs famvr with args in `cwd`, stdout to `stdout_file`, with the environment variables `env`
/// added; returns the exit code.
int RunFamvr(const std::vector<std::string>& args, const std::string& cwd, const std::string& stdout_file,
             const std::vector<std::pair<std::string, std::string>>& env) {
  const std::string exe = FamvrProgram();
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::cout.flush();
  std::cerr.flush();
  if (g_rerun_signal != 0) return 128 + g_rerun_signal;  // interrupted before the command started
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("rerun: fork failed");
  if (pid == 0) {
    for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) ::signal(signal_number, SIG_DFL);
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(127);
    for (const auto& [name, value] : env) setenv(name.c_str(), value.c_str(), 1);
    const int fd = open(stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, STDOUT_FILENO);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  g_rerun_child = pid;
  if (g_rerun_signal != 0) ::kill(pid, g_rerun_signal);  // arrived between fork and here
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  g_rerun_child = 0;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int RunRerun(const RerunOptions& o) {
  const fs::path target = fs::absolute(o.dir).lexically_normal();
  if (!fs::exists(target)) throw InputError(o.dir + ": no such file or folder");
  const std::string record_file = FindRecord(target);
  const json record = ReadJsonFile(record_file)["provenance"];
  std::vector<std::string> args = record["command_line"].get<std::vector<std::string>>();
  if (args.size() < 2) throw InputError(record_file + ": the recorded command line is empty");
  const std::string cwd_recorded = record.value("working_directory", "");
  const std::string cwd = fs::is_directory(cwd_recorded) ? cwd_recorded : "";
  // The output flag: --out, or export's --mat.
  const std::string out_flag =
      FlagValue(args, "--out").empty() && !FlagValue(args, "--mat").empty() ? "--mat" : "--out";
  std::string out_recorded = FlagValue(args, out_flag);
  // `gsa --analyze DIR` without --out wrote into DIR: the rerun writes its analysis elsewhere.
  if (out_recorded.empty() && args.size() > 1 && args[1] == "gsa" && !FlagValue(args, "--analyze").empty()) {
    out_recorded = FlagValue(args, "--analyze");
    args.insert(args.end(), {"--out", out_recorded});
  }
  if (out_recorded.empty()) throw InputError(record_file + ": the recorded command has no --out to repeat");

  // The recorded output and where DIR lies in it (a reproduce part is a subfolder of its --out).
  const std::string out_extension = fs::path(out_recorded).extension().string();
  const bool out_is_file = out_extension == ".json" || out_extension == ".csv" || out_extension == ".mat";
  const fs::path recorded_out =
      (fs::path(cwd_recorded.empty() ? fs::current_path().string() : cwd_recorded) / out_recorded).lexically_normal();
  const fs::path original = fs::is_regular_file(target) ? target.parent_path() : target;
  fs::path inside;  // DIR relative to the recorded out folder
  if (!out_is_file) {
    const fs::path rel = original.lexically_relative(recorded_out);
    if (!rel.empty() && rel != "." && *rel.begin() != "..") inside = rel;
  }

  const bool keep = !o.out_dir.empty();
  const fs::path work =
      keep ? fs::absolute(o.out_dir) : fs::temp_directory_path() / ("famvr_rerun_" + std::to_string(getpid()));
  if (keep && fs::exists(work) && !fs::is_empty(work)) throw InputError("--out " + o.out_dir + " is not empty");
  // The temporary folder goes on every way out of here (a failed rerun, a thrown error, a match).
  struct RemoveOnExit {
    fs::path dir;
    ~RemoveOnExit() {
      std::error_code ec;
      if (!dir.empty()) fs::remove_all(dir, ec);
    }
  } remove_on_exit{keep ? fs::path() : work};
  RerunSignals signals;
  const auto remove_work = [&] {
    std::error_code ec;
    if (!keep) fs::remove_all(work, ec);
  };
  fs::create_directories(work / "inputs");
  const fs::path new_out = out_is_file ? work / "out" / fs::path(out_recorded).filename() : work / "out";
  fs::create_directories(out_is_file ? new_out.parent_path() : new_out);
  SetFlag(args, out_flag, new_out.string());
  g_out_paths = {out_recorded, new_out.string()};
  std::erase(args, std::string("--resume"));

  // Every file the run read is replayed from its recorded content (base/input_files.h): the
  // rerun reads the recorded copy wherever the original run read the file (the study, files it
  // names: actuators of a bundle, a points_file, ...). Records of older versions without
  // "files_read": the recorded input-file flags are replaced by their recorded content.
  std::vector<std::pair<std::string, std::string>> env;
  const bool replay = record.contains("files_read") && record["files_read"].is_array();
  if (replay) {
    std::string list;
    int n = 0;
    for (const json& read : record["files_read"]) {
      const bool text = read.contains("content"), binary = read.contains("content_base64");
      if (!text && !binary) continue;  // too large to record: the rerun reads the file itself
      const std::string original = read.at("path").get<std::string>();
      const fs::path copy = work / "inputs" / "read" / std::to_string(n++) / fs::path(original).filename();
      WriteFileAtomically(copy.string(), text ? read["content"].get<std::string>()
                                              : Unbase64(read["content_base64"].get<std::string>()));
      list += original + '\0' + copy.string() + '\0';
    }
    WriteFileAtomically((work / "inputs" / "replay.list").string(), list);
    env.emplace_back("FAMVR_REPLAY_INPUTS", (work / "inputs" / "replay.list").string());
    env.emplace_back("FAMVR_REPLAY_CWD", cwd_recorded.empty() ? fs::current_path().string() : cwd_recorded);
  }
  if (!replay && record.contains("files")) {
    for (const auto& item : record["files"].items()) {
      if (!item.value().contains("content")) continue;
      const json& content = item.value()["content"];
      std::string name = item.key();
      name.erase(0, name.find_first_not_of('-'));
      // The original file name (a study's stem names its run), in a folder per flag.
      const std::string original_name = fs::path(item.value().value("path", name)).filename().string();
      fs::create_directories(work / "inputs" / name);
      const fs::path file = work / "inputs" / name / (original_name.empty() ? name : original_name);
      if (content.is_string()) {
        WriteFileAtomically(file.string(), content.get<std::string>());
      } else {
        json resolved = content;
        DropFileReferences(resolved);
        WriteFileAtomically(file.string(), resolved.dump(2) + "\n");
      }
      SetFlag(args, item.key(), file.string());
    }
  }
  args[0] = ExecutablePath();
  std::string shown;
  for (const std::string& a : args) shown += (shown.empty() ? "" : " ") + a;
  std::cerr << "famvr: rerun: " << record_file << " (famvr " << record.value("famvr_version", "?") << ", commit "
            << record.value("git_commit", "?") << "; this is " << FamvrVersion() << ", commit " << FamvrGitCommit()
            << ")\nfamvr: rerun: " << shown << "\n";
  signals.EndIfSignalled(remove_work);  // while the inputs were written
  const int code = RunFamvr(args, cwd, (work / "stdout.txt").string(), env);
  signals.EndIfSignalled(remove_work);
  if (code != 0) throw InputError("rerun: the repeated command exited with code " + std::to_string(code));

  const fs::path fresh = out_is_file ? new_out.parent_path() : new_out / inside;
  json compared = json::array(), differing = json::array(), missing = json::array();
  // A one-file output: that file and its record (not the rest of the folder it was written into).
  std::vector<fs::path> files;
  if (out_is_file) {
    const fs::path out_file = fs::path(record_file).parent_path() / fs::path(out_recorded).filename();
    files.push_back(out_file);
    if (fs::path(record_file) != out_file) files.push_back(fs::path(record_file));
  } else {
    for (const auto& e : fs::recursive_directory_iterator(original)) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
  }
  for (const fs::path& path : files) {
    const fs::path rel = out_is_file ? path.filename() : path.lexically_relative(original);
    const std::string ext = path.extension().string();
    if ((ext != ".json" && ext != ".csv" && ext != ".mat") || rel.filename() == "results.partial.csv") continue;
    const fs::path other = fresh / rel;
    if (!fs::exists(other)) {
      missing.push_back(rel.string());
      continue;
    }
    std::string difference;
    if (ext == ".json") {
      try {
        difference = FirstDifference(ReadJsonFile(path.string()), ReadJsonFile(other.string()), "");
      } catch (const InputError& err) {
        difference = err.what();
      }
    } else if (ext == ".mat") {
      difference = MatDifference(ReadText(path), ReadText(other));
    } else {
      difference = CsvDifference(ReadText(path), ReadText(other));
    }
    compared.push_back(rel.string());
    if (!difference.empty()) differing.push_back({{"file", rel.string()}, {"first_difference", difference}});
    std::cerr << "famvr: rerun: " << rel.string() << ": " << (difference.empty() ? "same" : "DIFFERS at " + difference)
              << "\n";
  }
  const bool matches = differing.empty() && !compared.empty();
  std::cerr << "famvr: rerun: " << (matches ? "matches" : "does NOT match") << ": " << compared.size()
            << " files compared, " << differing.size() << " differ"
            << (missing.empty() ? "" : ", " + std::to_string(missing.size()) + " not written by the rerun") << "\n";
  std::cout << json{{"record", record_file},
                    {"command_line", args},
                    {"matches", matches},
                    {"compared", compared},
                    {"differing", differing},
                    {"not_rewritten", missing},
                    {"rerun_out", keep ? new_out.string() : std::string()}}
                   .dump(2)
            << "\n";
  return matches ? 0 : 3;
}

}  // namespace

const Command<RerunOptions>& RerunCommand() {
  using O = RerunOptions;
  static const Command<O> command{
      {.name = "rerun",
       .python = "rerun",
       .description =
           "Repeat a result from its own record and say whether it matches: reads the \"provenance\" of DIR's JSON\n"
           "(command line, resolved inputs), runs the command again into a fresh folder with the recorded inputs,\n"
           "and compares every JSON and CSV file (timings, thread counts and paths aside). Exit 0: matches;\n"
           "3: differs (the differing files and their first difference on stdout)."},
      {
          {{.flag = "DIR",
            .python = "dir",
            .help = "an output folder of famvr (or one of its JSON files)",
            .required = true,
            .path = true},
           &O::dir},
          OutRow(&O::out_dir, "keep the rerun's files in this (new or empty) folder", false),
      }};
  return command;
}

CommandEntry RerunEntry() {
  return MakeEntry<RerunOptions>(RerunCommand(), [](const RerunOptions& o, const RunContext&) {
    const int code = RunRerun(o);
    return CommandRun{
        .summary = {{"dir", o.dir}, {"matches", code == 0}, {"exit_code", code}}, .print = false, .exit_code = code};
  });
}

}  // namespace famvr::commands
