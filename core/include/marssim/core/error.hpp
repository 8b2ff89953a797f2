#pragma once
#include <stdexcept>
#include <string>

namespace marssim::core {

/// Bad user input (scene file, DEM, CLI argument, network peer): the message is
/// one line that names the file, key or value and what was expected. The CLI
/// prints it and exits non-zero; it is never an assert or a crash.
/// One line by construction: control characters that the input brought into the
/// message (a newline in a YAML value or a file name) are shown escaped.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(OneLine(message)) {}

  /// `text` with every control character written as \n, \r, \t or \xHH.
  static std::string OneLine(const std::string& text);
};

}  // namespace marssim::core
