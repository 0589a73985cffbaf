// famvr plot DIR: figures of any famvr output folder, drawn by reports/plot.py (matplotlib) with
// Debian's /usr/bin/python3 (or $FAMVR_PYTHON); the scripts are found beside the installed
// famvr (share/famvr/reports) or through $FAMVR_REPORTS_DIR.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "studies/commands/command_list.h"
#include "studies/io/install_paths.h"

namespace famvr::commands {

namespace {

struct PlotOptions {
  std::string dir;
  std::string formats;
};

int RunPlot(const PlotOptions& o) {
  const std::string script = ReportsDirectory() + "/plot.py";
  const char* env_python = std::getenv("FAMVR_PYTHON");
  const std::string python = env_python != nullptr && *env_python != '\0' ? env_python : "/usr/bin/python3";
  std::vector<std::string> args = {python, script, o.dir};
  if (!o.formats.empty()) args.insert(args.end(), {"--format", o.formats});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("plot: fork failed");
  if (pid == 0) {
    execv(python.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
  if (code == 127)
    throw InputError("plot: cannot run " + python + " (install python3-matplotlib, or set FAMVR_PYTHON)");
  return code;
}

}  // namespace

const Command<PlotOptions>& PlotCommand() {
  using O = PlotOptions;
  static const Command<O> command{
      {.name = "plot",
       .python = "plot",
       .description =
           "Draw what fits a famvr output folder (a simulate run, a sweep, a tune history, a c_SF curve, the maps,\n"
           "a fit, a reproduce folder) into DIR/figures/: PNG at 200 dpi, PDF/SVG on request (reports/plot.py,\n"
           "Debian's python3-matplotlib)."},
      {
          {{.flag = "DIR", .python = "dir", .help = "a famvr output folder", .required = true, .path = true}, &O::dir},
          {{.flag = "--format", .python = "format", .help = "extra formats besides PNG: pdf, svg or pdf,svg"},
           &O::formats},
      }};
  return command;
}

CommandEntry PlotEntry() {
  return MakeEntry<PlotOptions>(PlotCommand(), [](const PlotOptions& o, const RunContext&) {
    const int code = RunPlot(o);
    return CommandRun{.summary = {{"dir", o.dir}, {"figures", o.dir + "/figures"}, {"exit_code", code}},
                      .print = false,
                      .exit_code = code};
  });
}

}  // namespace famvr::commands
