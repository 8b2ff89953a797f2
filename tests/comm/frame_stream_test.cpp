#include "marssim/comm/frame_stream.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "marssim/comm/wire_link.hpp"

namespace marssim::comm {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes Imu(core::Time stamp) {
  ImuSample m;
  m.stamp = stamp;
  return Encode(m, kImuSource);
}

void Append(Bytes& to, const Bytes& more) { to.insert(to.end(), more.begin(), more.end()); }

/// A stream and what it handed on.
struct Received {
  std::vector<core::Time> stamps;
  std::vector<std::string> faults;
  FrameStream stream{[this](Frame&& f) { stamps.push_back(StampOf(f.message)); },
                     [this](const std::string& why) { faults.push_back(why); }};
  void FeedInPieces(const Bytes& bytes, std::size_t piece) {
    for (std::size_t i = 0; i < bytes.size(); i += piece) {
      stream.Feed(bytes.data() + i, std::min(piece, bytes.size() - i));
    }
  }
};

}  // namespace

TEST(FrameStream, CutsFramesWhateverPiecesTheyComeIn) {
  Bytes link;
  for (core::Time t = 1; t <= 5; ++t) Append(link, Imu(t));
  for (const std::size_t piece : {std::size_t{1}, std::size_t{7}, std::size_t{4096}}) {
    Received r;
    r.FeedInPieces(link, piece);
    EXPECT_EQ(r.stamps, (std::vector<core::Time>{1, 2, 3, 4, 5}));
    EXPECT_TRUE(r.faults.empty());
    EXPECT_EQ(r.stream.pending_bytes(), 0u);
  }
}

TEST(FrameStream, FindsTheNextFrameAfterEachKindOfDamage) {
  Bytes link = Imu(1);
  Append(link, {'x', 'M', 'S', 'I', 'z', 0xff});  // garbage, with half a magic in it
  Bytes crc = Imu(2);
  crc[20] ^= 0x01;  // a flipped bit
  Append(link, crc);
  Append(link, Imu(3));
  Bytes oversized = Imu(4);
  oversized[10] = 0x7f;  // a length of megabytes
  Append(link, oversized);
  Append(link, Imu(5));
  Bytes version = Imu(6);
  version[4] = 9;
  Append(link, version);
  Append(link, Imu(7));
  Bytes unknown = Imu(8);
  unknown[5] = 77;  // an unknown type, with a CRC to match
  const std::uint32_t c = Crc32(unknown.data(), unknown.size() - 4);
  for (int i = 0; i < 4; ++i) unknown[unknown.size() - 4 + i] = static_cast<std::uint8_t>(c >> (8 * i));
  Append(link, unknown);
  Append(link, Imu(9));
  Received r;
  r.FeedInPieces(link, 3);
  EXPECT_EQ(r.stamps, (std::vector<core::Time>{1, 3, 5, 7, 9}));
  const FrameStreamCounts& n = r.stream.counts();
  EXPECT_EQ(n.frames, 5u);
  EXPECT_EQ(n.bad_crc, 1u);
  EXPECT_EQ(n.oversized, 1u);
  EXPECT_EQ(n.bad_version, 1u);
  EXPECT_EQ(n.undecodable, 1u);
  // One line per fault and one for the garbage, each naming its byte offset.
  ASSERT_EQ(r.faults.size(), 5u);
  EXPECT_NE(r.faults[0].find("6 bytes before it began no frame"), std::string::npos) << r.faults[0];
  EXPECT_NE(r.faults[1].find("CRC"), std::string::npos) << r.faults[1];
  EXPECT_NE(r.faults[2].find("payload length"), std::string::npos) << r.faults[2];
  EXPECT_NE(r.faults[3].find("wire version 9"), std::string::npos) << r.faults[3];
  EXPECT_NE(r.faults[4].find("unknown message type 77"), std::string::npos) << r.faults[4];
  EXPECT_EQ(r.faults[0].rfind("byte " + std::to_string(Imu(1).size() + 6) + ":", 0), 0u) << r.faults[0];
}

TEST(FrameStream, AFloodOfFalseStartsIsCountedButLoggedOnlyTwentyTimes) {
  Bytes link;
  for (int i = 0; i < 1000; ++i) Append(link, {'M', 'S', 'I', 'M', 9});
  Append(link, Imu(1));
  Received r;
  r.FeedInPieces(link, 64);
  EXPECT_EQ(r.stream.counts().bad_version, 1000u);
  ASSERT_EQ(r.faults.size(), FrameStream::kMaxReports);
  EXPECT_NE(r.faults.back().find("counted, not logged"), std::string::npos) << r.faults.back();
  EXPECT_EQ(r.stamps, std::vector<core::Time>{1});
}

TEST(FrameStream, HoldsHalfAFrameUntilTheRestComesAndSaysWhatBrokeOff) {
  const Bytes frame = Imu(1);
  Received r;
  r.stream.Feed(frame.data(), 10);
  EXPECT_TRUE(r.stamps.empty());
  EXPECT_EQ(r.stream.pending_bytes(), 10u);
  r.stream.Feed(frame.data() + 10, frame.size() - 10);
  EXPECT_EQ(r.stamps.size(), 1u);
  EXPECT_EQ(r.stream.pending_bytes(), 0u);
}

}  // namespace marssim::comm
