#include "studies/gsa/flat_tables.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>

#include "base/csv.h"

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

/// Formats rows [0, n) chunk by chunk with `row(parts, r)`, which appends row r's text for each of
/// the K outputs to parts[0 ... K-1] (a null output is not written), and writes the chunks in row
/// order. Chunks are formatted in parallel a batch at a time into buffers that are kept (two sets:
/// one thread writes batch i - 1 while the others format batch i).
template <size_t K, typename RowFunction>
void StreamRows(const std::array<std::ostream*, K>& outs, size_t n, int threads, const RowFunction& row) {
  threads = std::max(1, threads);
  const size_t chunks = (n + kChunkRows - 1) / kChunkRows;
  const size_t batch = 4 * static_cast<size_t>(threads);
  const size_t batches = (chunks + batch - 1) / batch;
  std::vector<std::array<std::string, K>> parts[2];
  parts[0].resize(std::min(batch, chunks));
  parts[1].resize(std::min(batch, chunks));
  const auto size_of = [&](size_t i) { return std::min(batch, chunks - i * batch); };
  for (size_t i = 0; i <= batches; ++i) {
    const bool format = i<batches, write = i> 0;
    const long count = format ? static_cast<long>(size_of(i)) : 0;
#pragma omp parallel num_threads(threads)
    {
#pragma omp single nowait
      if (write) {
        const std::vector<std::array<std::string, K>>& done = parts[(i - 1) % 2];
        for (size_t c = 0; c < size_of(i - 1); ++c) {
          for (size_t k = 0; k < K; ++k) {
            if (outs[k]) outs[k]->write(done[c][k].data(), static_cast<std::streamsize>(done[c][k].size()));
          }
        }
      }
#pragma omp for schedule(dynamic, 1) nowait
      for (long c = 0; c < count; ++c) {
        std::array<std::string, K>& part = parts[i % 2][static_cast<size_t>(c)];
        const size_t begin = (i * batch + static_cast<size_t>(c)) * kChunkRows, end = std::min(n, begin + kChunkRows);
        for (std::string& p : part) p.clear();
        for (size_t r = begin; r < end; ++r) row(part, r);
      }
    }
  }
}

}  // namespace

void WriteFlatCsvs(std::ostream& design, const FlatColumns& factors, std::ostream* results, const FlatColumns* metrics,
                   int threads) {
  if (metrics && factors.rows() != metrics->rows()) throw std::invalid_argument("WriteFlatCsvs: row counts differ");
  design << CsvRow(factors.fields);
  if (metrics) {
    std::vector<std::string> header = factors.fields;
    header.insert(header.end(), metrics->fields.begin(), metrics->fields.end());
    *results << CsvRow(header);
  }
  const size_t k = factors.fields.size(), m = metrics ? metrics->fields.size() : 0;
  StreamRows<2>({&design, metrics ? results : nullptr}, factors.rows(), threads,
                [&](std::array<std::string, 2>& out, size_t r) {
                  std::string& d = out[0];
                  const size_t begin = d.size();
                  for (size_t j = 0; j < k; ++j) {
                    if (j) d += ',';
                    AppendNumber(d, factors.values[r * k + j]);
                  }
                  if (metrics) {
                    out[1].append(d, begin, std::string::npos);
                    for (size_t j = 0; j < m; ++j) {
                      out[1] += ',';
                      AppendNumber(out[1], metrics->values[r * m + j]);
                    }
                    out[1] += '\n';
                  }
                  d += '\n';
                });
}

void WriteFlatResultsJson(std::ostream& out, const SweepTable& table_without_rows, const FlatColumns& factors,
                          const FlatColumns& metrics, int threads) {
  if (factors.rows() != metrics.rows()) throw std::invalid_argument("WriteFlatResultsJson: row counts differ");
  SweepTable head = table_without_rows;
  head.rows.clear();
  for (const SweepMetric& metric : head.metrics) {
    if (metric.kind != SweepMetricKind::kReal) throw std::invalid_argument("WriteFlatResultsJson: real metrics only");
  }
  const std::string frame = SweepTableJson(head).dump(1) + "\n";
  const std::string empty_rows = "\n \"rows\": [],";
  const size_t at = frame.find(empty_rows);
  if (at == std::string::npos) throw std::logic_error("WriteFlatResultsJson: no rows in the frame");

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
    if (key.name.find_first_of("\"\\") != std::string::npos) throw std::invalid_argument("WriteFlatResultsJson: key");
    prefixes.push_back("   " + nlohmann::json(key.name).dump() + ": ");
  }
  const size_t n = factors.rows(), k = factors.fields.size(), m = metrics.fields.size();
  out.write(frame.data(), static_cast<std::streamsize>(at));
  out << "\n \"rows\": [";
  if (n == 0) {
    out << "],";
  } else {
    out << '\n';
    StreamRows<1>({&out}, n, threads, [&](std::array<std::string, 1>& parts, size_t r) {
      std::string& o = parts[0];
      o += "  {\n";
      for (size_t i = 0; i < keys.size(); ++i) {
        o += prefixes[i];
        const Key& key = keys[i];
        if (key.source < 0) {
          char digits[24];
          o.append(digits, std::to_chars(digits, digits + sizeof digits, r).ptr);
        } else if (key.source == 0) {
          AppendJsonNumber(o, factors.values[r * k + key.column]);
        } else {
          AppendJsonNumber(o, metrics.values[r * m + key.column]);
        }
        o += i + 1 < keys.size() ? ",\n" : "\n";
      }
      o += r + 1 < n ? "  },\n" : "  }\n";
    });
    out << " ],";
  }
  out.write(frame.data() + at + empty_rows.size(), static_cast<std::streamsize>(frame.size() - at - empty_rows.size()));
}

}  // namespace famvr
