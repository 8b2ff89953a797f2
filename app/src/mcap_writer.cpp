#include "mcap_writer.hpp"

#include <stdexcept>

#include "marssim/comm/wire.hpp"

namespace marssim::app {
namespace {

// Opcodes (spec, "Records").
enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kStatistics = 0x0B, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};
constexpr char kMagic[] = "\x89MCAP0\r\n";

/// Little-endian fields as the spec lays them out.
struct Fields {
  std::string b;
  template <class T>
  Fields& Int(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff));
    return *this;
  }
  Fields& Str(const std::string& s) {  // String: uint32 length, then the bytes
    Int<std::uint32_t>(s.size());
    b += s;
    return *this;
  }
  Fields& Raw(const std::string& s) {
    b += s;
    return *this;
  }
};

/// <opcode><uint64 content length><content>
std::string Record(std::uint8_t op, const std::string& content) {
  Fields f;
  f.Int(op).Int<std::uint64_t>(content.size()).Raw(content);
  return f.b;
}

std::uint32_t Crc(const std::string& bytes, std::uint32_t previous = 0) {
  return comm::Crc32(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), previous);
}

}  // namespace

McapWriter::McapWriter(const std::string& path, const std::string& library) : out_(path, std::ios::binary), path_(path) {
  if (!out_) throw std::runtime_error(path + ": cannot create the MCAP file");
  Emit(std::string(kMagic, 8));
  Emit(Record(kHeader, Fields().Str("").Str(library).b));
}

McapWriter::~McapWriter() {
  if (!closed_) {
    try {
      Close();
    } catch (...) {  // a destructor must not throw; Close() reports it when called
    }
  }
}

void McapWriter::Emit(const std::string& bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  data_crc_ = Crc(bytes, data_crc_);
  offset_ += bytes.size();
}

std::uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);  // 0 means "no schema"
  Fields f;
  f.Int(id).Str(name).Str(encoding).Str(data);
  schema_records_.push_back(Record(kSchema, f.b));
  Emit(schema_records_.back());
  return id;
}

std::uint16_t McapWriter::AddChannel(std::uint16_t schema, const std::string& topic, const std::string& message_encoding) {
  const auto id = static_cast<std::uint16_t>(channel_records_.size());
  Fields f;
  f.Int(id).Int(schema).Str(topic).Str(message_encoding).Int<std::uint32_t>(0);  // metadata: an empty map
  channel_records_.push_back(Record(kChannel, f.b));
  Emit(channel_records_.back());
  channel_counts_[id] = 0;
  return id;
}

void McapWriter::Write(std::uint16_t channel, std::uint64_t log_time_ns, const std::string& data) {
  if (channel >= channel_records_.size()) throw std::logic_error("McapWriter: unknown channel");
  if (chunk_.empty()) chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  start_ns_ = messages_ == 0 ? log_time_ns : std::min(start_ns_, log_time_ns);
  end_ns_ = std::max(end_ns_, log_time_ns);
  chunk_index_[channel].emplace_back(log_time_ns, chunk_.size());  // offset into the chunk's records
  Fields f;
  f.Int(channel).Int(static_cast<std::uint32_t>(channel_counts_[channel]++)).Int(log_time_ns).Int(log_time_ns).Raw(data);
  chunk_ += Record(kMessage, f.b);
  ++messages_;
  if (chunk_.size() >= kChunkBytes) FlushChunk();
}

void McapWriter::FlushChunk() {
  if (chunk_.empty()) return;
  ChunkIndex index{chunk_start_ns_, chunk_end_ns_, offset_, 0, 0, 0, chunk_.size(), {}};
  Fields f;
  f.Int(chunk_start_ns_).Int(chunk_end_ns_).Int<std::uint64_t>(chunk_.size()).Int(Crc(chunk_)).Str("");  // no compression
  f.Int<std::uint64_t>(chunk_.size()).Raw(chunk_);
  Emit(Record(kChunk, f.b));
  index.length = offset_ - index.offset;
  index.index_offset_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    Fields m;
    m.Int(channel).Int<std::uint32_t>(entries.size() * 16);
    for (const auto& [time, at] : entries) m.Int(time).Int(at);
    index.index_offsets[channel] = offset_;
    Emit(Record(kMessageIndex, m.b));
  }
  index.index_length = offset_ - index.index_offset_start;
  chunks_.push_back(index);
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::Close() {
  if (closed_) return;
  closed_ = true;
  FlushChunk();
  Emit(Record(kDataEnd, Fields().Int(data_crc_).b));  // the CRC of every byte before this record
  const std::uint64_t summary_start = offset_;
  std::uint32_t summary_crc = 0;
  auto summary = [&](const std::string& bytes) {
    out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    summary_crc = Crc(bytes, summary_crc);
    offset_ += bytes.size();
  };
  // Groups of the summary section, each found again through a summary offset.
  std::vector<std::pair<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>>> groups;
  auto group = [&](std::uint8_t op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const std::uint64_t start = offset_;
    for (const std::string& r : records) summary(r);
    groups.push_back({op, {start, offset_ - start}});
  };
  group(kSchema, schema_records_);
  group(kChannel, channel_records_);
  Fields stats;
  stats.Int(messages_).Int<std::uint16_t>(schema_records_.size()).Int<std::uint32_t>(channel_records_.size());
  stats.Int<std::uint32_t>(0).Int<std::uint32_t>(0).Int<std::uint32_t>(chunks_.size());  // attachments, metadata, chunks
  stats.Int(start_ns_).Int(end_ns_).Int<std::uint32_t>(channel_counts_.size() * 10);
  for (const auto& [channel, count] : channel_counts_) stats.Int(channel).Int(count);
  group(kStatistics, {Record(kStatistics, stats.b)});
  std::vector<std::string> chunk_indexes;
  for (const ChunkIndex& c : chunks_) {
    Fields f;
    f.Int(c.start_ns).Int(c.end_ns).Int(c.offset).Int(c.length).Int<std::uint32_t>(c.index_offsets.size() * 10);
    for (const auto& [channel, at] : c.index_offsets) f.Int(channel).Int(at);
    f.Int(c.index_length).Str("").Int(c.records_size).Int(c.records_size);  // compressed = uncompressed size
    chunk_indexes.push_back(Record(kChunkIndex, f.b));
  }
  group(kChunkIndex, chunk_indexes);
  const std::uint64_t summary_offset_start = offset_;
  for (const auto& [op, span] : groups) {
    summary(Record(kSummaryOffset, Fields().Int(op).Int(span.first).Int(span.second).b));
  }
  // The footer's CRC covers the summary up to and including its summary_offset_start field.
  Fields footer;
  footer.Int(kFooter).Int<std::uint64_t>(20).Int(summary_start).Int(summary_offset_start);
  summary_crc = Crc(footer.b, summary_crc);
  footer.Int(summary_crc);
  out_.write(footer.b.data(), static_cast<std::streamsize>(footer.b.size()));
  out_.write(kMagic, 8);
  if (!out_.flush()) throw std::runtime_error(path_ + ": cannot write the MCAP file");
}

}  // namespace marssim::app
