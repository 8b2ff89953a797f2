#pragma once
// A writer of MCAP files (https://mcap.dev/spec, format version 0): the
// container Foxglove reads. Messages go into uncompressed chunks, each followed
// by its message indexes; the summary holds the schemas, channels, statistics
// and chunk indexes, and summary offsets point at each group. No MCAP library
// is in Debian 12; this is written from the specification.
#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace marssim::app {

class McapWriter {
 public:
  /// Opens `path` and writes the magic and the header record (profile "", library).
  McapWriter(const std::string& path, const std::string& library);
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// A schema (e.g. name "foxglove.PoseInFrame", encoding "jsonschema"); its id, from 1.
  std::uint16_t AddSchema(const std::string& name, const std::string& encoding, const std::string& data);
  /// A channel of `schema` on `topic` with `message_encoding` (e.g. "json"); its id, from 0.
  std::uint16_t AddChannel(std::uint16_t schema, const std::string& topic, const std::string& message_encoding);
  /// One message; log_time and publish_time in nanoseconds. Its sequence number
  /// is its index on the channel.
  void Write(std::uint16_t channel, std::uint64_t log_time_ns, const std::string& data);
  /// Flushes the last chunk and writes data end, summary, summary offsets and footer.
  void Close();

  /// Uncompressed bytes after which a chunk is closed.
  static constexpr std::size_t kChunkBytes = 4 << 20;

 private:
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length, index_offset_start, index_length, records_size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void Emit(const std::string& bytes);  // to the file, counted in the data-section CRC until Close
  void FlushChunk();

  std::ofstream out_;
  std::string path_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<std::string> schema_records_, channel_records_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::string chunk_;  // records of the open chunk
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  // channel → (time, offset)
  std::vector<ChunkIndex> chunks_;
  std::uint64_t messages_ = 0, start_ns_ = 0, end_ns_ = 0;
  bool closed_ = false;
};

}  // namespace marssim::app
