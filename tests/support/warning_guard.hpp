#pragma once
#include <string>

namespace marssim::testing {

/// Declares that the running test is expected to print a stderr line containing
/// `needle` (case-sensitive). Any other line with "warning" in it fails the test
/// (see warning_guard.cpp): a library's flood of warnings, such as OctoMap's
/// "out of bounds", must never pass unnoticed.
void ExpectWarning(const std::string& needle);

}  // namespace marssim::testing
