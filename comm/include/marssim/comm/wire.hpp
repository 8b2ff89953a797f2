#pragma once
#include <cstdint>
#include <vector>

#include "marssim/comm/messages.hpp"
#include "marssim/core/error.hpp"

namespace marssim::comm {

/// The bytes TCP links and recordings carry, version 1 (little-endian):
///
///   offset  size  field
///   0       4     magic "MSIM"
///   4       1     version (1)
///   5       1     type: 1 IMU, 2 baro, 3 laser scan, 4 turret sync, 5 truth pose,
///                 6 wheel encoders
///   6       2     source id (which sensor of which vehicle; the link assigns it)
///   8       4     payload length L
///   12      L     payload (fields in declaration order; doubles as IEEE-754 binary64)
///   12+L    4     CRC-32 (IEEE 802.3) of bytes 0 … 12+L−1
///
/// Laser payload: stamp i64, scan_period i64, steps_per_revolution i32,
/// front_step i32, first_step i32, beam count u32 (≤ 1440), ranges f32[n],
/// statuses u8[n]. Wheel encoders: stamp i64, counts i64[4] (FL, FR, RL, RR).
/// A frame is at most kMaxFrameBytes.
constexpr std::uint8_t kWireVersion = 1;
constexpr std::size_t kMaxFrameBytes = 1 << 16;

/// A frame that cannot be decoded: truncated, oversized, corrupted or unknown.
class DecodeError : public core::InputError {
 public:
  using core::InputError::InputError;
};

struct Frame {
  std::uint16_t source = 0;
  Message message;
};

std::vector<std::uint8_t> Encode(const Message& message, std::uint16_t source = 0);
/// Decodes exactly one frame occupying all of `size` bytes; throws DecodeError otherwise.
Frame Decode(const std::uint8_t* data, std::size_t size);
inline Frame Decode(const std::vector<std::uint8_t>& bytes) { return Decode(bytes.data(), bytes.size()); }

/// CRC-32 (ISO-HDLC, as zlib and MCAP use it). `previous`: the CRC of the bytes
/// before `data`, so that a long stream can be checked piece by piece.
std::uint32_t Crc32(const std::uint8_t* data, std::size_t size, std::uint32_t previous = 0);

}  // namespace marssim::comm
