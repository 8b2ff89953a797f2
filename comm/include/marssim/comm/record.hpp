#pragma once
// Message records (records/<vehicle>.msgs): the wire frames one vehicle's
// stack is handed, in delivery order, so that a run can be replayed exactly.
//
//   offset  size  field
//   0       8     magic "MSIMREC" and a NUL
//   8       4     record format version (1), little-endian
//   12      1     wire version of the frames (wire.hpp)
//   13      3     zero
//   16      …     frames back to back, each as wire.hpp encodes it
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "marssim/comm/message_sink.hpp"
#include "marssim/comm/wire.hpp"

namespace marssim::comm {

constexpr std::uint32_t kRecordVersion = 1;
constexpr std::size_t kRecordHeaderBytes = 16;

/// A sink that appends each delivery's wire frame to a record file (its true
/// time, which never crosses the wire, is not kept).
class RecordWriter : public MessageSink {
 public:
  /// Creates `path` with its header; an InputError naming it when that fails.
  explicit RecordWriter(const std::string& path);
  void Consume(const Delivery& delivery) override;
  /// Flushes and closes the file; an InputError naming it when the disk refuses.
  void Close();

 private:
  std::string path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
};

/// Reads a record frame by frame. Every problem is a DecodeError naming the
/// file, the byte offset and what was expected there.
class RecordReader {
 public:
  explicit RecordReader(const std::string& path);
  /// The next frame, or nullopt at the end of the record.
  std::optional<Frame> Next();
  /// Byte offset of the next frame.
  std::uint64_t offset() const { return offset_; }

 private:
  [[noreturn]] void Fail(const std::string& what) const;
  std::string path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  std::uint64_t offset_ = 0;
};

}  // namespace marssim::comm
