#include "mcap_reader.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "marssim/comm/wire.hpp"

namespace marssim::testing {
namespace {

const std::string kMagic("\x89MCAP0\r\n", 8);

[[noreturn]] void Bad(const std::string& what, std::uint64_t at) {
  throw std::runtime_error("MCAP: " + what + " at byte " + std::to_string(at));
}

/// A little-endian cursor over [begin, end) of a buffer.
struct Cursor {
  const std::string& b;
  std::uint64_t at, end;
  template <class T>
  T Int() {
    if (at + sizeof(T) > end) Bad("a field runs past its record", at);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(b[at + i])) << (8 * i);
    at += sizeof(T);
    return static_cast<T>(v);
  }
  std::string Bytes(std::uint64_t n) {
    if (at + n > end) Bad("a field runs past its record", at);
    std::string s = b.substr(at, n);
    at += n;
    return s;
  }
  std::string Str() { return Bytes(Int<std::uint32_t>()); }
};

struct Rec {
  std::uint8_t op;
  std::uint64_t start, body, end;  // start of the opcode, of the content, one past it
};

Rec RecordAt(const std::string& b, std::uint64_t at, std::uint64_t limit) {
  if (at + 9 > limit) Bad("a record header runs past its section", at);
  Cursor c{b, at, limit};
  Rec r{c.Int<std::uint8_t>(), at, 0, 0};
  const std::uint64_t length = c.Int<std::uint64_t>();
  r.body = c.at;
  if (length > limit - r.body) Bad("a record's length runs past its section", at);
  r.end = r.body + length;
  if (r.op < 0x01 || r.op > 0x0F) Bad("unknown opcode " + std::to_string(r.op), at);
  return r;
}

std::uint32_t Crc(const std::string& b, std::uint64_t from, std::uint64_t to) {
  return comm::Crc32(reinterpret_cast<const std::uint8_t*>(b.data()) + from, to - from);
}

McapMessage ParseMessage(const std::string& b, const Rec& r) {
  Cursor c{b, r.body, r.end};
  McapMessage m;
  m.channel = c.Int<std::uint16_t>();
  m.sequence = c.Int<std::uint32_t>();
  m.log_time = c.Int<std::uint64_t>();
  m.publish_time = c.Int<std::uint64_t>();
  m.data = c.Bytes(r.end - c.at);
  return m;
}

}  // namespace

McapFile ReadMcap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream all;
  all << in.rdbuf();
  const std::string b = all.str();
  if (b.size() < 8 + 9 + 29 + 8 || b.compare(0, 8, kMagic) != 0 || b.compare(b.size() - 8, 8, kMagic) != 0) Bad("no magic", 0);
  McapFile file;
  std::map<std::uint16_t, std::string> schema_of;  // schema id → name
  // Footer: the last record before the closing magic, 20 bytes of content.
  const std::uint64_t footer_at = b.size() - 8 - 29;
  const Rec footer = RecordAt(b, footer_at, b.size() - 8);
  if (footer.op != 0x02 || footer.end != b.size() - 8) Bad("no footer before the closing magic", footer_at);
  Cursor f{b, footer.body, footer.end};
  const std::uint64_t summary_start = f.Int<std::uint64_t>(), summary_offset_start = f.Int<std::uint64_t>();
  const std::uint32_t summary_crc = f.Int<std::uint32_t>();

  // Data section.
  Rec r = RecordAt(b, 8, footer_at);
  if (r.op != 0x01) Bad("the first record is not the header", 8);
  std::map<std::uint64_t, std::uint64_t> chunk_lengths;  // chunk record start → record length
  std::map<std::uint64_t, std::uint16_t> index_records;  // message index record start → channel
  std::uint64_t at = r.end, data_end = 0;
  std::uint64_t open_chunk_body = 0;  // the last chunk's records, for its message indexes
  std::map<std::uint64_t, McapMessage> chunk_messages;  // by offset in the last chunk's records
  while (!data_end) {
    r = RecordAt(b, at, footer_at);
    if (r.op == 0x03) {
      Cursor c{b, r.body, r.end};
      const auto id = c.Int<std::uint16_t>();
      schema_of[id] = c.Str();
    } else if (r.op == 0x04) {
      Cursor c{b, r.body, r.end};
      const auto id = c.Int<std::uint16_t>();
      const auto schema = c.Int<std::uint16_t>();
      file.topics[id] = c.Str();
      if (!schema_of.count(schema)) Bad("a channel names an unknown schema", r.start);
      file.schema_names[id] = schema_of[schema];
    } else if (r.op == 0x06) {
      Cursor c{b, r.body, r.end};
      const auto start = c.Int<std::uint64_t>(), end = c.Int<std::uint64_t>(), size = c.Int<std::uint64_t>();
      const auto crc = c.Int<std::uint32_t>();
      if (!c.Str().empty()) Bad("a compressed chunk", r.start);
      const auto length = c.Int<std::uint64_t>();
      if (length != size || c.at + length != r.end) Bad("a chunk's records length", r.start);
      if (Crc(b, c.at, r.end) != crc) Bad("a chunk's CRC does not match", r.start);
      open_chunk_body = c.at;
      chunk_messages.clear();
      for (std::uint64_t in_chunk = c.at; in_chunk < r.end;) {
        const Rec m = RecordAt(b, in_chunk, r.end);
        if (m.op != 0x05) Bad("a chunk holds a record other than a message", in_chunk);
        McapMessage msg = ParseMessage(b, m);
        if (msg.log_time < start || msg.log_time > end) Bad("a message outside its chunk's time range", in_chunk);
        if (!file.topics.count(msg.channel)) Bad("a message on an unknown channel", in_chunk);
        chunk_messages[in_chunk - open_chunk_body] = msg;
        file.messages.push_back(std::move(msg));
        in_chunk = m.end;
      }
      chunk_lengths[r.start] = r.end - r.start;
      ++file.chunks;
    } else if (r.op == 0x07) {
      Cursor c{b, r.body, r.end};
      const auto channel = c.Int<std::uint16_t>();
      const auto bytes = c.Int<std::uint32_t>();
      if (bytes % 16 != 0 || c.at + bytes != r.end) Bad("a message index's length", r.start);
      while (c.at < r.end) {
        const auto time = c.Int<std::uint64_t>(), offset = c.Int<std::uint64_t>();
        const auto it = chunk_messages.find(offset);
        if (it == chunk_messages.end() || it->second.channel != channel || it->second.log_time != time) {
          Bad("a message index entry that points at no message of its channel and time", r.start);
        }
      }
      index_records[r.start] = channel;
    } else if (r.op == 0x0F) {
      data_end = r.start;
      Cursor c{b, r.body, r.end};
      if (c.Int<std::uint32_t>() != Crc(b, 0, r.start)) Bad("the data section CRC does not match", r.start);
      if (r.end != summary_start) Bad("the summary does not start after data end", r.end);
    } else {
      Bad("a record the data section should not hold here", r.start);
    }
    at = r.end;
  }

  // Summary and summary offsets.
  if (Crc(b, summary_start, footer.body + 16) != summary_crc) Bad("the summary CRC does not match", summary_start);
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> groups;  // opcode → (start, end) seen
  std::uint64_t indexed_chunks = 0;
  std::map<std::uint16_t, std::uint64_t> counted;
  for (const McapMessage& m : file.messages) ++counted[m.channel];
  for (at = summary_start; at < summary_offset_start;) {
    r = RecordAt(b, at, summary_offset_start);
    auto& g = groups[r.op];
    if (g.second == 0) g.first = r.start;
    g.second = r.end;
    Cursor c{b, r.body, r.end};
    if (r.op == 0x0B) {
      file.statistics_messages = c.Int<std::uint64_t>();
      c.Int<std::uint16_t>();
      if (c.Int<std::uint32_t>() != file.topics.size()) Bad("statistics: channel count", r.start);
      c.Int<std::uint32_t>();
      c.Int<std::uint32_t>();
      if (c.Int<std::uint32_t>() != file.chunks) Bad("statistics: chunk count", r.start);
      c.Int<std::uint64_t>();
      c.Int<std::uint64_t>();
      const auto bytes = c.Int<std::uint32_t>();
      for (const std::uint64_t stop = c.at + bytes; c.at < stop;) {
        const auto channel = c.Int<std::uint16_t>();
        if (c.Int<std::uint64_t>() != counted[channel]) Bad("statistics: a channel's message count", r.start);
      }
    } else if (r.op == 0x08) {
      c.Int<std::uint64_t>();
      c.Int<std::uint64_t>();
      const auto chunk_at = c.Int<std::uint64_t>(), chunk_length = c.Int<std::uint64_t>();
      if (!chunk_lengths.count(chunk_at) || chunk_lengths[chunk_at] != chunk_length) Bad("a chunk index that misses its chunk", r.start);
      const auto bytes = c.Int<std::uint32_t>();
      for (const std::uint64_t stop = c.at + bytes; c.at < stop;) {
        const auto channel = c.Int<std::uint16_t>();
        const auto index_at = c.Int<std::uint64_t>();
        if (!index_records.count(index_at) || index_records[index_at] != channel) Bad("a chunk index's message index offset", r.start);
      }
      ++indexed_chunks;
    } else if (r.op != 0x03 && r.op != 0x04) {
      Bad("a record the summary should not hold", r.start);
    }
    at = r.end;
  }
  if (indexed_chunks != file.chunks) Bad("chunks without a chunk index", summary_start);
  if (file.statistics_messages != file.messages.size()) Bad("statistics: message count", summary_start);
  std::size_t offsets = 0;
  for (at = summary_offset_start; at < footer_at; ++offsets) {
    r = RecordAt(b, at, footer_at);
    if (r.op != 0x0E) Bad("a summary offset section record that is not a summary offset", r.start);
    Cursor c{b, r.body, r.end};
    const auto op = c.Int<std::uint8_t>();
    const auto start = c.Int<std::uint64_t>(), length = c.Int<std::uint64_t>();
    if (!groups.count(op) || groups[op].first != start || groups[op].second - start != length) Bad("a summary offset's group", r.start);
    at = r.end;
  }
  if (offsets != groups.size()) Bad("summary groups without a summary offset", summary_offset_start);
  return file;
}

}  // namespace marssim::testing
