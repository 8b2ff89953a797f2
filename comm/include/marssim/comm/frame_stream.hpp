#pragma once
// Cuts the bytes of a link (a TCP stream of wire frames) into frames, and
// finds its way back to the next frame after damage: what a receiver beside
// real hardware must survive (a flipped bit, a foreign sender, a cut cable).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "marssim/comm/wire.hpp"

namespace marssim::comm {

/// What a FrameStream has found so far.
struct FrameStreamCounts {
  std::uint64_t frames = 0;          // whole, intact frames handed on
  std::uint64_t bytes_skipped = 0;   // bytes that began no frame (garbage between frames)
  std::uint64_t bad_crc = 0;         // a header whose frame failed its CRC
  std::uint64_t oversized = 0;       // a header whose length passes kMaxFrameBytes
  std::uint64_t bad_version = 0;     // a header of another wire version
  std::uint64_t undecodable = 0;     // an intact frame of an unknown type, or a payload that is not its type's
  std::uint64_t faults() const { return bad_crc + oversized + bad_version + undecodable; }
};

class FrameStream {
 public:
  static constexpr std::uint64_t kMaxReports = 20;
  using FrameSink = std::function<void(Frame&&)>;
  /// One line per damaged frame or run of garbage, naming what was wrong; the
  /// first kMaxReports of them (the counts go on).
  using FaultSink = std::function<void(const std::string&)>;
  FrameStream(FrameSink on_frame, FaultSink on_fault) : on_frame_(std::move(on_frame)), on_fault_(std::move(on_fault)) {}

  /// Takes the next bytes of the link and hands on every frame they complete.
  /// A header that fails (bad version, oversized length, CRC) is taken for a
  /// false start: the search for the magic goes on one byte past it, so one
  /// damaged length never swallows the good frames behind it. An intact frame
  /// that does not decode is skipped whole (its CRC vouches for its length).
  void Feed(const std::uint8_t* data, std::size_t size);
  /// Bytes held of a frame not yet complete: at the link's end, what broke off.
  std::size_t pending_bytes() const { return buffer_.size() - start_; }
  const FrameStreamCounts& counts() const { return counts_; }

 private:
  /// Cuts what the buffer holds; false when it needs more bytes.
  bool CutOne();
  void Skip(std::size_t n) { start_ += n; }
  void Fault(std::uint64_t& counter, const std::string& what);
  void Report(const std::string& what);

  FrameSink on_frame_;
  FaultSink on_fault_;
  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;      // the first byte not yet cut
  std::uint64_t offset_ = 0;   // the link's byte offset of buffer_[0]
  std::uint64_t garbage_ = 0;  // bytes skipped since the last frame or fault, reported together
  bool quiet_ = false;         // after a fault: its frame's bytes are skipped unreported
  std::uint64_t reported_ = 0;
  FrameStreamCounts counts_;
};

}  // namespace marssim::comm
