#pragma once
// Deterministic, round-trip text for numbers in CSV outputs (the same bits
// always print the same characters, whatever the thread count).

#include <charconv>
#include <string>

namespace famvr {

/// Shortest text that reads back to the same double ("nan"/"inf" spelled out).
inline std::string FormatNumber(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
}

}  // namespace famvr
