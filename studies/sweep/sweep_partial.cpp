#include "studies/sweep/sweep_partial.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "base/input_error.h"
#include "base/input_files.h"
#include "studies/io/input_file.h"
#include "studies/io/number_format.h"

namespace famvr {

namespace {

bool ParseDouble(std::string_view text, double& out) {
  if (text.empty()) return false;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), out);
  return r.ec == std::errc() && r.ptr == text.data() + text.size();
}

bool ParseIndex(std::string_view text, size_t& out) {
  if (text.empty()) return false;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), out);
  return r.ec == std::errc() && r.ptr == text.data() + text.size();
}

}  // namespace

std::string PartialResultsHeader(const std::string& study_id, const SweepShard& shard, size_t total_points,
                                 const std::vector<SweepMetric>& metrics) {
  std::string header = "# famvr sweep partial results; study " + study_id + "; shard " + shard.Text() + "; " +
                       std::to_string(total_points) + " points\npoint";
  for (const SweepMetric& m : metrics) {
    header += ',';
    header += m.name;
  }
  return header + "\n";
}

std::string PartialResultsRow(size_t point, const std::vector<double>& metrics) {
  std::string row = std::to_string(point);
  for (double x : metrics) {
    row += ',';
    row += FormatNumber(x);
  }
  return row + "\n";
}

std::map<size_t, std::vector<double>> ReadPartialResults(const std::string& path, const std::string& header,
                                                         const SweepShard& shard, size_t total_points,
                                                         size_t metric_count, const std::vector<SweepMetric>* checked) {
  std::string text = ReadInputFile(path);
  // Drop a torn last line and cut it off the file.
  const size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  if (complete < text.size()) {
    text.resize(complete);
    std::error_code ec;
    std::filesystem::resize_file(path, complete, ec);
    if (ec) throw InputError(path + ": cannot cut off its torn last line: " + ec.message());
  }
  std::map<size_t, std::vector<double>> done;
  if (text.size() < header.size() && header.compare(0, text.size(), text) == 0) {
    // Killed while writing the header: nothing finished yet; start the file over.
    std::error_code ec;
    std::filesystem::resize_file(path, 0, ec);
    if (ec) throw InputError(path + ": cannot reset it: " + ec.message());
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << header;
    if (!out) throw InputError(path + ": cannot write file");
    return done;
  }
  if (text.compare(0, header.size(), header) != 0) {
    const std::string first_line = PrintableText(text.substr(0, text.find('\n')), 120);
    throw InputError(path + ": belongs to another run (its header is \"" + first_line + "\", this run's is \"" +
                     header.substr(0, header.find('\n')) +
                     "\"); use another --out folder or delete the file to start over");
  }
  size_t line_number = 2;  // header lines
  size_t begin = header.size();
  while (begin < text.size()) {
    const size_t end = text.find('\n', begin);
    const std::string_view line(text.data() + begin, end - begin);
    ++line_number;
    const auto fail = [&](const std::string& why) {
      throw InputError(path + ": line " + std::to_string(line_number) + ": " + why + ": \"" + PrintableText(line, 80) +
                       "\"");
    };
    std::vector<std::string_view> cells;
    size_t cell_begin = 0;
    while (true) {
      const size_t comma = line.find(',', cell_begin);
      cells.push_back(line.substr(cell_begin, comma == line.npos ? line.npos : comma - cell_begin));
      if (comma == line.npos) break;
      cell_begin = comma + 1;
    }
    if (cells.size() != metric_count + 1) {
      fail("expected " + std::to_string(metric_count + 1) + " columns, got " + std::to_string(cells.size()));
    }
    size_t point = 0;
    if (!ParseIndex(cells[0], point) || point >= total_points) {
      fail("expected a point index from 0 to " + std::to_string(total_points - 1));
    }
    if (!shard.Contains(point)) fail("point " + std::to_string(point) + " is not in shard " + shard.Text());
    std::vector<double> metrics(metric_count);
    for (size_t m = 0; m < metric_count; ++m) {
      if (!ParseDouble(cells[m + 1], metrics[m])) fail("column " + std::to_string(m + 2) + " is not a number");
    }
    if (checked != nullptr) {
      const std::string problem = MetricRowProblem(*checked, metrics);
      if (!problem.empty()) fail("point " + std::to_string(point) + ": " + problem);
    }
    if (!done.emplace(point, std::move(metrics)).second) fail("point " + std::to_string(point) + " is listed twice");
    begin = end + 1;
  }
  return done;
}

PartialResultsWriter::PartialResultsWriter(const std::string& path, const std::string& header, bool fresh)
    : path_(path) {
  if (fresh) RequireNotAnInput(path);
  const int flags = O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (fresh ? O_TRUNC : 0);
  fd_ = ::open(path.c_str(), flags, 0644);
  if (fd_ < 0) throw InputError(path + ": cannot open for writing: " + std::strerror(errno));
  if (fresh) Append(header);
}

PartialResultsWriter::~PartialResultsWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void PartialResultsWriter::Append(const std::string& row) {
  size_t written = 0;
  while (written < row.size()) {
    const ssize_t n = ::write(fd_, row.data() + written, row.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path_ + ": write failed: " + std::strerror(errno));
    }
    written += static_cast<size_t>(n);
  }
}

}  // namespace famvr
