// famvr: parametric studies and sensitivity analysis of variable-recruitment
// fluidic artificial muscle bundles (physics: docs/model.md).

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "base/input_error.h"
#include "core/simulator.h"
#include "studies/cli/cli_adapter.h"
#include "studies/distributed/mpi_session.h"
#include "studies/io/provenance.h"

int main(int argc, char** argv) {
  // MPI only when started by mpirun / srun; a plain run is one process (issue 9).
  famvr::SetCommandLine(argc, argv);  // before MPI may rewrite argv: every output records it
  const famvr::MpiSessionGuard mpi(&argc, &argv);
  CLI::App app{
      "famvr: parametric studies and sensitivity analysis of variable-recruitment\n"
      "fluidic artificial muscle (FAM) bundles. Run 'famvr COMMAND --help' for a command's flags."};
  app.name("famvr");
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("famvr ") + FAMVR_VERSION);

  famvr::cli::AddCommands(app);  // every command of studies/commands, flags from its option table

  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command's own exit code (famvr rerun: 3 = does not match)
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    famvr::RootLog() << "famvr: error: " << e.what() << "\n(run 'famvr --help' for usage)\n";
    return 2;
  } catch (const famvr::InputError& e) {
    famvr::RootLog() << "famvr: error: " << e.what() << "\n";
    return 2;
  } catch (const famvr::SimulationDomainError& e) {  // a run left the physical domain (issue 13)
    famvr::RootLog() << "famvr: error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    famvr::RootLog() << "famvr: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    famvr::RootLog() << "famvr: error: internal: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
