#pragma once
// Each `famvr` subcommand lives in its own cmd_<name>.cpp and registers itself here.

#include <CLI/CLI.hpp>

namespace famvr::cli {

void RegisterActuatorCommand(CLI::App& app);
void RegisterSensitivityCommand(CLI::App& app);
void RegisterControlMapCommand(CLI::App& app);
void RegisterTransitionMapCommand(CLI::App& app);
void RegisterForceStrainCommand(CLI::App& app);
void RegisterSimulateCommand(CLI::App& app);
void RegisterFitCommand(CLI::App& app);
void RegisterSynthesizeCharacterizationCommand(CLI::App& app);
void RegisterMergeCommand(CLI::App& app);
void RegisterReproduceCommand(CLI::App& app);
void RegisterSweepCommand(CLI::App& app);
void RegisterTuneCommand(CLI::App& app);
void RegisterTuneCsfCommand(CLI::App& app);
void RegisterGsaCommand(CLI::App& app);
void RegisterExportCommand(CLI::App& app);
void RegisterAntiChatterCommand(CLI::App& app);
void RegisterRerunCommand(CLI::App& app);
void RegisterPlotCommand(CLI::App& app);
void RegisterRobustCsfCommand(CLI::App& app);
void RegisterTransitionRiskCommand(CLI::App& app);
void RegisterPlanCharacterizationCommand(CLI::App& app);

}  // namespace famvr::cli
