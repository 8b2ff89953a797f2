#include "marssim/core/text_fields.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "marssim/core/error.hpp"

namespace marssim::core {

std::vector<std::string> SplitFields(const std::string& text, char separator) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(separator, begin), text.size());
    fields.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return fields;
}

std::vector<double> ParseNumberList(const std::string& text, const std::string& option, const std::string& expected) {
  std::vector<double> values;
  for (const std::string& field : SplitFields(text)) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(field, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != field.size() || !std::isfinite(v)) {
      throw InputError(option + ": '" + field + "' is not a number (expected " + expected + ")");
    }
    values.push_back(v);
  }
  return values;
}

std::uint64_t ParseSeed(const std::string& text, const std::string& option) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  // strtoll alone would take "-1", "+1" and " 1".
  if (text.empty() || !std::isdigit(static_cast<unsigned char>(text[0])) || *end != '\0' || errno == ERANGE || v < 0) {
    throw InputError(option + " '" + text + "': expected an integer in [0, 9223372036854775807]");
  }
  return static_cast<std::uint64_t>(v);
}

}  // namespace marssim::core
