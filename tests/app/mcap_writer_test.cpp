#include "mcap_writer.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "mcap_reader.hpp"
#include "test_support.hpp"

namespace marssim::app {
namespace {

using marssim::testing::McapFile;
using marssim::testing::ReadFile;
using marssim::testing::ReadMcap;
using marssim::testing::TempDir;

/// Messages of varied sizes on two channels, enough for several chunks.
std::vector<std::pair<std::uint16_t, std::string>> Messages() {
  std::vector<std::pair<std::uint16_t, std::string>> m;
  for (int i = 0; i < 3000; ++i) m.emplace_back(i % 3 == 0 ? 1 : 0, std::string(1 + (i * 7919) % 6000, static_cast<char>('a' + i % 26)));
  return m;
}

TEST(McapWriter, EveryMessageReadsBackByteForByteThroughAValidStructure) {
  TempDir dir;
  const auto messages = Messages();
  {
    McapWriter w(dir / "a.mcap", "test");
    const auto schema = w.AddSchema("s", "jsonschema", "{}");
    EXPECT_EQ(schema, 1);
    EXPECT_EQ(w.AddChannel(schema, "/a", "json"), 0);
    EXPECT_EQ(w.AddChannel(schema, "/b", "json"), 1);
    for (std::size_t i = 0; i < messages.size(); ++i) w.Write(messages[i].first, 1000 * i, messages[i].second);
    w.Close();
  }
  const McapFile f = ReadMcap(dir / "a.mcap");
  EXPECT_GT(f.chunks, 2u);
  EXPECT_EQ(f.topics.at(0), "/a");
  EXPECT_EQ(f.topics.at(1), "/b");
  ASSERT_EQ(f.messages.size(), messages.size());
  EXPECT_EQ(f.statistics_messages, messages.size());
  std::map<std::uint16_t, std::uint32_t> sequence;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    EXPECT_EQ(f.messages[i].channel, messages[i].first);
    EXPECT_EQ(f.messages[i].log_time, 1000 * i);
    EXPECT_EQ(f.messages[i].publish_time, 1000 * i);
    EXPECT_EQ(f.messages[i].sequence, sequence[messages[i].first]++);
    ASSERT_TRUE(f.messages[i].data == messages[i].second) << i;
  }
}

TEST(McapWriter, AnEmptyFileIsValid) {
  TempDir dir;
  {
    McapWriter w(dir / "e.mcap", "test");
  }  // closed by the destructor
  const McapFile f = ReadMcap(dir / "e.mcap");
  EXPECT_EQ(f.messages.size(), 0u);
  EXPECT_EQ(f.chunks, 0u);
}

TEST(McapWriter, TheReaderCatchesACorruptedByte) {
  TempDir dir;
  {
    McapWriter w(dir / "c.mcap", "test");
    w.AddChannel(w.AddSchema("s", "jsonschema", "{}"), "/a", "json");
    for (int i = 0; i < 10; ++i) w.Write(0, i, "message " + std::to_string(i));
  }
  std::string bytes = ReadFile(dir / "c.mcap");
  const std::size_t at = bytes.find("message 5");
  ASSERT_NE(at, std::string::npos);
  bytes[at] = 'M';
  std::ofstream(dir / "d.mcap", std::ios::binary) << bytes;
  try {
    ReadMcap(dir / "d.mcap");
    FAIL() << "a corrupted chunk passed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("CRC"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace marssim::app
