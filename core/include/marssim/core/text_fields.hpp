#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace marssim::core {

/// The fields of `text` between separators: "a,,b" gives "a", "", "b"; "" gives one empty field.
std::vector<std::string> SplitFields(const std::string& text, char separator = ',');

/// Finite numbers separated by commas ("604010,5792006.5,-2590"), as command-line
/// options give them. The first field that is not a number (or an empty text or
/// field) is an InputError: "<option>: '<field>' is not a number (expected <expected>)".
std::vector<double> ParseNumberList(const std::string& text, const std::string& option, const std::string& expected);

/// A seed as a command line writes it: decimal digits only, in [0, 2^63 − 1]
/// (the scene files' range). Otherwise an InputError "<option> '<text>': expected
/// an integer in [0, 9223372036854775807]".
std::uint64_t ParseSeed(const std::string& text, const std::string& option);

}  // namespace marssim::core
