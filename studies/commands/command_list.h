#pragma once
// The entries of every famvr command (one cmd_<name>.cpp each), collected by AllCommands()
// (command_registry.cpp) in the order `famvr --help` lists them.

#include "studies/commands/command_registry.h"

namespace famvr::commands {

CommandEntry ActuatorEntry();
CommandEntry SensitivityEntry();
CommandEntry ControlMapEntry();
CommandEntry TransitionMapEntry();
CommandEntry ForceStrainEntry();
CommandEntry SimulateEntry();
CommandEntry FitEntry();
CommandEntry IdentifyEntry();
CommandEntry SynthesizeCharacterizationEntry();
CommandEntry SweepEntry();
CommandEntry MergeEntry();
CommandEntry TuneEntry();
CommandEntry TuneCsfEntry();
CommandEntry GsaEntry();
CommandEntry AntiChatterEntry();
CommandEntry RobustCsfEntry();
CommandEntry TransitionRiskEntry();
CommandEntry PlanCharacterizationEntry();
CommandEntry ReproduceEntry();
CommandEntry ExportEntry();
CommandEntry RerunEntry();
CommandEntry PlotEntry();

}  // namespace famvr::commands
