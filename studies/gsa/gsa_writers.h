#pragma once
// Stage (c) of a gsa analysis (issue 27): text from the typed estimates (gsa_estimates.h) and
// tables (gsa_tables.h), each writer one small function: a table as CSV (indices.csv,
// indices2.csv, convergence.csv), the estimates as indices.json, and the console summary.

#include <nlohmann/json.hpp>
#include <string>

#include "studies/gsa/gsa_estimates.h"
#include "studies/gsa/gsa_study.h"
#include "studies/gsa/gsa_tables.h"

namespace famvr {

/// CSV text: the column names, then one line per row, cells separated by "," and each line
/// ended by "\n": numbers by FormatNumber (shortest round trip; "nan", "inf"), integers in
/// decimal, text as it is. Throws std::logic_error for a row whose cell count or kinds differ
/// from the columns'.
std::string GsaTableCsv(const GsaTable& table);

/// indices.json: the estimates (undefined numbers as null), the chatter probability (X17) and
/// fit draws, with the study's settings, the resolved study and `famvr_version`.
nlohmann::json GsaIndicesJson(const GsaStudy& study, const GsaEstimates& estimates, const std::string& famvr_version);

/// The console summary, one "famvr: gsa: " line each: per run and output its largest ST with
/// its S1 (Sobol'), largest S2 (second_order) or largest mu* with its sigma (Morris), and the
/// chatter probability; then the fit draws. Not the warnings (GsaConsoleReport).
std::string GsaSummaryText(const GsaEstimates& estimates);

/// What `famvr gsa` prints on stderr after an analysis written to `dir`: the warnings
/// ("famvr: warning: ..."), GsaSummaryText and the files written.
std::string GsaConsoleReport(const GsaEstimates& estimates, const std::string& dir);

}  // namespace famvr
