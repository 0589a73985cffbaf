#pragma once
// The error type for bad input (files, fields, flags). The command line turns
// it into "famvr: error: <message>" and exit code 2.

#include <stdexcept>
#include <string>

namespace famvr {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace famvr
