#pragma once
// records/<vehicle>.times: the true time of each IMU frame of the vehicle's
// message record, in record order. Truth, for the estimate's time axis (the
// truth's, which evo compares unchanged); the stack never reads it.
//
//   offset  size  field
//   0       8     magic "MSIMTIM" and a NUL
//   8       4     format version (1), little-endian
//   12      4     zero
//   16      …     int64 little-endian nanoseconds, one per IMU frame
#include <string>
#include <vector>

#include "marssim/app/outputs.hpp"
#include "marssim/core/time.hpp"

namespace marssim::app {

class TrueTimesWriter {
 public:
  /// Creates `path` with its header; an InputError naming it when that fails.
  explicit TrueTimesWriter(const std::string& path);
  void Add(core::Time t_true);
  /// An InputError naming the file when the disk refuses.
  void Close();

 private:
  std::string path_;
  OutputFile file_;
};

/// Every true time of `path`; an InputError naming the file and the byte
/// offset where it is not one.
std::vector<core::Time> ReadTrueTimes(const std::string& path);

}  // namespace marssim::app
