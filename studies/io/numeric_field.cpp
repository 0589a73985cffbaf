#include "studies/io/numeric_field.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "base/input_error.h"
#include "studies/io/input_file.h"

namespace famvr {

namespace {
std::string Text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}
}  // namespace

std::string NumericRange::Text() const {
  return std::string(lo_open ? "> " : ">= ") + famvr::Text(lo) + " and " + (hi_open ? "< " : "<= ") + famvr::Text(hi);
}

std::string DecimalNumberProblem(std::string_view text, double* value) {
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  const bool starts_ok = !digits.empty() && (std::isdigit(static_cast<unsigned char>(digits.front())) ||
                                             digits.front() == '.' || digits.front() == '-');
  if (!starts_ok) return "expected a number, got \"" + PrintableText(text) + "\"";
  if (digits.size() > 1 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
    return "expected a decimal number, got \"" + PrintableText(text) + "\" (hexadecimal is not accepted)";
  }
  double x = 0.0;
  const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), x, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) {
    return "the number \"" + PrintableText(text) + "\" is outside the range of a double";
  }
  if (r.ec != std::errc() || r.ptr != digits.data() + digits.size()) {
    return "expected a number, got \"" + PrintableText(text) + "\"";
  }
  if (!std::isfinite(x)) return "expected a finite number, got \"" + PrintableText(text) + "\"";
  if (value != nullptr) *value = x;
  return {};
}

std::string DecimalIntegerProblem(std::string_view text, long long* value) {
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  const bool negative = !digits.empty() && digits.front() == '-';
  const std::string_view magnitude = negative ? digits.substr(1) : digits;
  bool plain = !magnitude.empty();
  for (char c : magnitude) plain = plain && std::isdigit(static_cast<unsigned char>(c));
  if (!plain) return "expected a decimal integer, got \"" + PrintableText(text) + "\"";
  if (magnitude.size() > 1 && magnitude[0] == '0') {
    return "expected a decimal integer without leading zeros, got \"" + PrintableText(text) + "\"";
  }
  long long x = 0;
  const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), x);
  if (r.ec != std::errc() || r.ptr != digits.data() + digits.size()) {
    return "the integer \"" + PrintableText(text) + "\" is too large";
  }
  if (value != nullptr) *value = x;
  return {};
}

double ParseDecimalNumber(std::string_view text, std::string_view name) {
  double x = 0.0;
  const std::string problem = DecimalNumberProblem(text, &x);
  if (!problem.empty()) throw InputError(std::string(name) + ": " + problem);
  return x;
}

long long ParseDecimalInteger(std::string_view text, std::string_view name, long long lo, long long hi) {
  long long x = 0;
  const std::string problem = DecimalIntegerProblem(text, &x);
  if (!problem.empty()) throw InputError(std::string(name) + ": " + problem);
  if (x < lo || x > hi) {
    throw InputError(std::string(name) + ": must be an integer from " + std::to_string(lo) + " to " +
                     std::to_string(hi) + ", got " + std::to_string(x));
  }
  return x;
}

void RequireInRange(double x, const NumericRange& range, std::string_view name) {
  if (!std::isfinite(x) || !range.Contains(x)) {
    throw InputError(std::string(name) + ": must be " + range.Text() + ", got " + Text(x));
  }
}

}  // namespace famvr
