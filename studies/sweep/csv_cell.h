#pragma once
// One CSV cell of famvr's tables (sweep results, gsa's flat tables).

#include <string>

namespace famvr {

/// The text quoted (with doubled quotes) when it holds a separator, a quote, a line break or
/// edge spaces; otherwise the text itself. Defined in sweep_results.cpp.
std::string CsvCell(const std::string& text);

}  // namespace famvr
