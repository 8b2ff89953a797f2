#include "marssim/comm/frame_stream.hpp"

#include <algorithm>
#include <cstring>

namespace marssim::comm {
namespace {

constexpr std::uint8_t kMagic[4] = {'M', 'S', 'I', 'M'};
constexpr std::size_t kHeaderBytes = 12, kCrcBytes = 4;

std::uint32_t ReadU32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
}

}  // namespace

void FrameStream::Feed(const std::uint8_t* data, std::size_t size) {
  buffer_.insert(buffer_.end(), data, data + size);
  while (CutOne()) {
  }
  // Keep only what is not cut yet, so a long link holds one frame at most.
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
  offset_ += start_;
  start_ = 0;
}

void FrameStream::Fault(std::uint64_t& counter, const std::string& what) {
  ++counter;
  quiet_ = true;  // the bytes up to the next frame are this fault's, not garbage of their own
  Report(what);
}

void FrameStream::Report(const std::string& what) {
  // A hostile or broken sender must not flood the log: the counts go on.
  if (++reported_ > kMaxReports) return;
  on_fault_("byte " + std::to_string(offset_ + start_) + ": " + what +
            (reported_ == kMaxReports ? " (further faults of this link are counted, not logged)" : ""));
}

bool FrameStream::CutOne() {
  const std::uint8_t* p = buffer_.data() + start_;
  const std::size_t n = buffer_.size() - start_;
  // The magic, or the longest tail of the buffer that could begin it.
  const std::uint8_t* magic = std::search(p, p + n, kMagic, kMagic + 4);
  std::size_t skip = static_cast<std::size_t>(magic - p);
  if (magic == p + n) {
    skip = n;
    for (std::size_t keep = std::min<std::size_t>(3, n); keep > 0; --keep) {
      if (std::memcmp(p + n - keep, kMagic, keep) == 0) {
        skip = n - keep;
        break;
      }
    }
  }
  if (skip > 0) {
    garbage_ += skip;
    counts_.bytes_skipped += skip;
    Skip(skip);
    return magic != p + n;
  }
  if (garbage_ > 0 && !quiet_) Report(std::to_string(garbage_) + " bytes before it began no frame (skipped)");
  garbage_ = 0;
  quiet_ = false;
  if (n < kHeaderBytes) return false;
  if (p[4] != kWireVersion) {
    Fault(counts_.bad_version, "a frame of wire version " + std::to_string(p[4]) + " (expected " +
                                   std::to_string(kWireVersion) + "); skipped");
    Skip(1);
    return true;
  }
  const std::uint32_t length = ReadU32(p + 8);
  if (length > kMaxFrameBytes - kHeaderBytes - kCrcBytes) {
    Fault(counts_.oversized, "a frame header with payload length " + std::to_string(length) + " (at most " +
                                 std::to_string(kMaxFrameBytes - kHeaderBytes - kCrcBytes) + "); skipped");
    Skip(1);
    return true;
  }
  const std::size_t size = kHeaderBytes + length + kCrcBytes;
  if (n < size) return false;
  if (ReadU32(p + kHeaderBytes + length) != Crc32(p, kHeaderBytes + length)) {
    Fault(counts_.bad_crc, "a frame of " + std::to_string(size) + " bytes failed its CRC; skipped");
    Skip(1);
    return true;
  }
  try {
    Frame frame = Decode(p, size);
    Skip(size);
    ++counts_.frames;
    on_frame_(std::move(frame));
  } catch (const DecodeError& e) {
    Fault(counts_.undecodable, std::string(e.what()) + "; frame skipped");
    Skip(size);
  }
  return true;
}

}  // namespace marssim::comm
