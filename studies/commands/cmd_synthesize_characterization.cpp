// famvr synthesize-characterization: synthetic lab data of an actuator with the
// noise model of fitting/synthetic_characterization.h (regenerates data/latex_characterization.csv).

#include <iostream>
#include <memory>

#include "fitting/compression_fit.h"
#include "fitting/synthetic_characterization.h"
#include "studies/commands/command_common.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/io/actuator_file.h"
#include "studies/io/atomic_file.h"
#include "studies/io/number_format.h"
#include "studies/io/provenance.h"

namespace famvr::commands {

namespace {

/// The CSV's record FILE.json (OutputRecordPath): the summary, the settings and the provenance,
/// so `famvr rerun FILE` repeats it (issue 29: every output famvr writes can be repeated).
nlohmann::json WithRecord(nlohmann::json summary, const SynthesizeCommandOptions& o, const ActuatorData& truth,
                          OutputFolder& folder) {
  nlohmann::json record = summary;
  record["inputs"] = {
      {"actuator", o.actuator_file}, {"compression", o.compression},     {"seed", o.seed},
      {"repeats", o.repeats},        {"force_sigma_N", o.force_sigma_n}, {"strain_sigma", o.strain_sigma}};
  record["provenance"] =
      Provenance(record["inputs"], {{"--actuator", ProvenanceJsonFile(o.actuator_file, ActuatorToJson(truth))}});
  summary["record"] = folder.WriteFile(OutputRecordPath(o.out_file), record.dump(2) + "\n");
  return summary;
}

}  // namespace

nlohmann::json RunSynthesize(const SynthesizeCommandOptions& o, OutputFolder& folder) {
  const ActuatorData truth = LoadActuatorFile(o.actuator_file);
  if (o.compression) {  // docs/model.md section 17
    if (!truth.actuator.resistive()) {
      throw InputError(o.actuator_file + ": --compression needs an actuator with a \"resistive\" block");
    }
    CompressionSynthesisOptions c;
    c.seed = o.seed;
    c.repeats = o.repeats;
    c.force_sigma_n = o.force_sigma_n;
    const std::vector<CompressionPoint> points = SynthesizeCompression(truth.actuator, c);
    const ResistiveParameters& r = truth.actuator.resistive_parameters();
    const auto design = [](const std::vector<double>& values, double scale) {
      std::string text;
      for (double v : values) text += (text.empty() ? "" : ", ") + FormatNumber(v * scale);
      return text;
    };
    const std::vector<std::string> comment = {
        "SYNTHETIC compression tests (not measured): " + truth.name,
        "F = -R(P, delta) + " + FormatNumber(o.force_sigma_n) +
            " N * z, z ~ N(0, 1) (mt19937_64 + Box-Muller), R of X26 with k0_N " + FormatNumber(r.k0_N) +
            ", k1_N_per_Pa " + FormatNumber(r.k1_N_per_Pa) + ", delta_c " + FormatNumber(r.delta_c) + ", kc_N " +
            FormatNumber(r.kc_N),
        "at " + design(c.pressures_pa, 1e-3) + " kPa and delta = eps - eps_fit(P) = " + design(c.compressions, 1.0) +
            ", " + std::to_string(o.repeats) + " repeats each",
        "regenerate: famvr synthesize-characterization --compression --actuator " + o.actuator_file + " --seed " +
            std::to_string(o.seed) + " --repeats " + std::to_string(o.repeats) + " --force-sigma-N " +
            FormatNumber(o.force_sigma_n) + " --out FILE",
    };
    folder.WriteFile(o.out_file, CompressionCsvText(points, comment));
    return WithRecord({{"csv", o.out_file}, {"rows", points.size()}, {"seed", o.seed}}, o, truth, folder);
  }
  SyntheticOptions options;
  options.seed = o.seed;
  options.repeats = o.repeats;
  options.force_sigma_n = o.force_sigma_n;
  options.strain_sigma = o.strain_sigma;
  for (const double p : options.pressures_pa) {
    if (p > truth.pressure_max_pa) {
      throw InputError(o.actuator_file + ": the synthetic pressures reach 700 kPa, beyond the actuator's range (" +
                       FormatNumber(truth.pressure_max_pa / 1e3) + " kPa)");
    }
  }
  const CharacterizationData data = SynthesizeCharacterization(truth.actuator, options);
  const std::string sigma_f = FormatNumber(o.force_sigma_n), sigma_eps = FormatNumber(o.strain_sigma);
  const std::vector<std::string> comment = {
      "SYNTHETIC characterization data (not measured): " + truth.name,
      "generated from its fits F_fit(P), eps_fit(P) (docs/model.md section 3) at 50, 100, ..., 700 kPa, " +
          std::to_string(o.repeats) + " repeats each",
      "noise: F = F_fit(P) + " + sigma_f + " N * z, eps = eps_fit(P) + " + sigma_eps +
          " * w, z, w ~ N(0, 1) independent (mt19937_64 + Box-Muller), rounded to 0.01 N and 1e-5",
      "regenerate: famvr synthesize-characterization --seed " + std::to_string(o.seed) + " --repeats " +
          std::to_string(o.repeats) + " --force-sigma-N " + sigma_f + " --strain-sigma " + sigma_eps + " --out FILE",
  };
  folder.WriteFile(o.out_file, CharacterizationCsvText(data, comment));
  std::cerr << "famvr synthesize-characterization: wrote " << data.blocked_force.size() << " rows (seed " << o.seed
            << ") to " << o.out_file << "\n";
  return WithRecord({{"csv", o.out_file}, {"rows", data.blocked_force.size()}, {"seed", o.seed}}, o, truth, folder);
}

const Command<SynthesizeCommandOptions>& SynthesizeCharacterizationCommand() {
  using O = SynthesizeCommandOptions;
  static const Command<O> command{
      {.name = "synthesize-characterization",
       .python = "synthesize_characterization",
       .description = "Write synthetic characterization data (blocked force and free strain at 50 ... 700 kPa with\n"
                      "Gaussian noise of known sigma, deterministic for a seed) for `famvr fit`."},
      {
          ActuatorRow(&O::actuator_file, "generating actuator file (JSON)"),
          OutRow(&O::out_file, "output CSV"),
          {{.flag = "--seed", .python = "seed", .help = "random seed"}, &O::seed},
          {{.flag = "--compression",
            .python = "compression",
            .help = "write compression tests of the actuator's resistive block (pressure_kPa, strain, force_N; "
                    "docs/model.md section 17) instead"},
           &O::compression},
          {{.flag = "--repeats",
            .python = "repeats",
            .help = "measurements per pressure",
            .range = NumericRange{1, 1000}},
           &O::repeats},
          {{.flag = "--force-sigma-N",
            .python = "force_sigma_N",
            .help = "standard deviation of the blocked-force noise",
            .unit = "N",
            .range = NumericRange{0.0, kMaxForceSigmaN}},
           &O::force_sigma_n},
          {{.flag = "--strain-sigma",
            .python = "strain_sigma",
            .help = "standard deviation of the free-strain noise",
            .unit = "-",
            .range = NumericRange{0.0, kMaxStrainSigma}},
           &O::strain_sigma},
      }};
  return command;
}

CommandEntry SynthesizeCharacterizationEntry() {
  return MakeEntry<SynthesizeCommandOptions>(
      SynthesizeCharacterizationCommand(), [](const SynthesizeCommandOptions& o, const RunContext& c) {
        SynthesizeCommandOptions named = o;
        if (named.out_file.empty() && c.in_memory) {
          named.out_file = "characterization.csv";  // in memory
        }
        return RunInFolder(o.out_file, c, false, [&](OutputFolder& f) { return RunSynthesize(named, f); });
      });
}

}  // namespace famvr::commands
