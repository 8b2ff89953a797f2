#include "marssim/core/text_fields.hpp"

#include <algorithm>
#include <cmath>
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

}  // namespace marssim::core
