#include "studies/gsa/flat_tables.h"

#include "studies/sweep/csv_cell.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace famvr {

namespace {

constexpr size_t kChunkRows = 4096;

/// FormatNumber's text (std::to_chars, shortest round trip).
void AppendNumber(std::string& out, double x) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  out.append(buffer, r.ptr);
}

/// nlohmann's dump of a double: "null" when not finite, else its Grisu2 shortest form.
void AppendJsonNumber(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += "null";
    return;
  }
  char buffer[64];
  char* end = nlohmann::detail::to_chars(buffer, buffer + sizeof buffer, x);
  out.append(buffer, end);
}

/// Formats rows [0, n) chunk by chunk (in parallel) with `row(part, r)` and appends the chunks
/// to `out` in order.
template <typename RowFunction>
void AppendRows(std::string& out, size_t n, int threads, const RowFunction& row) {
  const size_t chunks = (n + kChunkRows - 1) / kChunkRows;
  std::vector<std::string> parts(chunks);
  const long count = static_cast<long>(chunks);
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, threads))
  for (long c = 0; c < count; ++c) {
    std::string& part = parts[static_cast<size_t>(c)];
    const size_t begin = static_cast<size_t>(c) * kChunkRows, end = std::min(n, begin + kChunkRows);
    part.reserve((end - begin) * 160);
    for (size_t r = begin; r < end; ++r) row(part, r);
  }
  size_t total = out.size();
  for (const std::string& p : parts) total += p.size();
  out.reserve(total + 64);
  for (std::string& p : parts) {
    out += p;
    std::string().swap(p);
  }
}

}  // namespace

std::string FlatDesignCsv(const FlatColumns& design, int threads) {
  std::string text;
  for (size_t j = 0; j < design.fields.size(); ++j) {
    if (j) text += ',';
    text += design.fields[j];
  }
  text += "\n";
  const size_t k = design.fields.size();
  AppendRows(text, design.rows(), threads, [&](std::string& out, size_t r) {
    for (size_t j = 0; j < k; ++j) {
      if (j) out += ',';
      AppendNumber(out, design.values[r * k + j]);
    }
    out += '\n';
  });
  return text;
}

std::string FlatResultsCsv(const FlatColumns& factors, const FlatColumns& metrics, int threads) {
  if (factors.rows() != metrics.rows()) throw std::invalid_argument("FlatResultsCsv: row counts differ");
  std::string text;
  std::vector<std::string> header = factors.fields;
  header.insert(header.end(), metrics.fields.begin(), metrics.fields.end());
  for (size_t i = 0; i < header.size(); ++i) {
    if (i) text += ',';
    text += CsvCell(header[i]);
  }
  text += '\n';
  const size_t k = factors.fields.size(), m = metrics.fields.size();
  AppendRows(text, factors.rows(), threads, [&](std::string& out, size_t r) {
    for (size_t j = 0; j < k; ++j) {
      if (j) out += ',';
      AppendNumber(out, factors.values[r * k + j]);
    }
    for (size_t j = 0; j < m; ++j) {
      out += ',';
      AppendNumber(out, metrics.values[r * m + j]);
    }
    out += '\n';
  });
  return text;
}

std::string FlatResultsJson(const SweepTable& table_without_rows, const FlatColumns& factors,
                            const FlatColumns& metrics, int threads) {
  if (factors.rows() != metrics.rows()) throw std::invalid_argument("FlatResultsJson: row counts differ");
  SweepTable head = table_without_rows;
  head.rows.clear();
  for (const SweepMetric& metric : head.metrics) {
    if (metric.kind != SweepMetricKind::kReal) throw std::invalid_argument("FlatResultsJson: real metrics only");
  }
  const std::string frame = SweepTableJson(head).dump(1) + "\n";
  const std::string empty_rows = "\n \"rows\": [],";
  const size_t at = frame.find(empty_rows);
  if (at == std::string::npos) throw std::logic_error("FlatResultsJson: no rows in the frame");

  // A row object's keys in nlohmann's (sorted) order: "point", the fields and the metrics.
  struct Key {
    std::string name;
    int source;  // -1: point, 0: factor, 1: metric
    size_t column;
  };
  std::vector<Key> keys = {{"point", -1, 0}};
  for (size_t j = 0; j < factors.fields.size(); ++j) keys.push_back({factors.fields[j], 0, j});
  for (size_t j = 0; j < metrics.fields.size(); ++j) keys.push_back({metrics.fields[j], 1, j});
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) { return a.name < b.name; });
  std::vector<std::string> prefixes;  // "   \"key\": " (nlohmann escapes nothing in these names)
  for (const Key& key : keys) {
    if (key.name.find_first_of("\"\\") != std::string::npos) throw std::invalid_argument("FlatResultsJson: key");
    prefixes.push_back("   " + nlohmann::json(key.name).dump() + ": ");
  }
  const size_t n = factors.rows(), k = factors.fields.size(), m = metrics.fields.size();
  std::string text = frame.substr(0, at);
  text += "\n \"rows\": [";
  if (n == 0) {
    text += "],";
  } else {
    text += '\n';
    AppendRows(text, n, threads, [&](std::string& out, size_t r) {
      out += "  {\n";
      for (size_t i = 0; i < keys.size(); ++i) {
        out += prefixes[i];
        const Key& key = keys[i];
        if (key.source < 0) {
          out += std::to_string(r);
        } else if (key.source == 0) {
          AppendJsonNumber(out, factors.values[r * k + key.column]);
        } else {
          AppendJsonNumber(out, metrics.values[r * m + key.column]);
        }
        out += i + 1 < keys.size() ? ",\n" : "\n";
      }
      out += r + 1 < n ? "  },\n" : "  }\n";
    });
    text += " ],";
  }
  text.append(frame, at + empty_rows.size(), std::string::npos);
  return text;
}

}  // namespace famvr
