#pragma once
// An MCAP reader for the tests, written from the specification
// (https://mcap.dev/spec) apart from the writer: it checks a file's whole
// structure and returns every message.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace marssim::testing {

struct McapMessage {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  std::string data;
};

struct McapFile {
  std::map<std::uint16_t, std::string> topics;        // channel id → topic
  std::map<std::uint16_t, std::string> schema_names;  // channel id → its schema's name
  std::vector<McapMessage> messages;                  // in file order
  std::uint64_t statistics_messages = 0;
  std::size_t chunks = 0;
};

/// Reads `path` and checks: both magics; the header first and the footer last;
/// every record's opcode and length; the data-section CRC (every byte before
/// Data End); each chunk's records CRC; every message index entry pointing at a
/// message of its channel and time; each chunk index pointing at its chunk and
/// message indexes; the statistics' counts; the summary offsets' groups; the
/// summary CRC. Any failure is a std::runtime_error saying what and where.
McapFile ReadMcap(const std::string& path);

}  // namespace marssim::testing
