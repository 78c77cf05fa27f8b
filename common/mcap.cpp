#include "common/mcap.hpp"

#include <zstd.h>

#include <array>
#include <bit>
#include <cstdlib>
#include <cstring>

#include "common/error.hpp"

static_assert(std::endian::native == std::endian::little, "MCAP fields are little-endian; so must the host be");

namespace lfh::mcap {
namespace {

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

const char* op_name(uint8_t op) {
  static const char* names[] = {"?",          "Header",        "Footer",          "Schema",
                                "Channel",    "Message",       "Chunk",           "MessageIndex",
                                "ChunkIndex", "Attachment",    "AttachmentIndex", "Statistics",
                                "Metadata",   "MetadataIndex", "SummaryOffset",   "DataEnd"};
  return op <= kDataEnd ? names[op] : "unknown";
}

constexpr size_t kRecordHeader = 9;    // opcode + uint64 length
constexpr size_t kMessagePrefix = 22;  // channel_id, sequence, log_time, publish_time

// Little-endian record body builder.
struct Buf {
  std::vector<uint8_t> b;
  template <class T>
  void put(T v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
  }
  void bytes(const void* p, size_t n) {
    const auto* q = static_cast<const uint8_t*>(p);
    b.insert(b.end(), q, q + n);
  }
  void str(const std::string& s) {
    put<uint32_t>(static_cast<uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  void str_map(const std::map<std::string, std::string>& m) {
    Buf inner;
    for (const auto& [k, v] : m) {
      inner.str(k);
      inner.str(v);
    }
    put<uint32_t>(static_cast<uint32_t>(inner.b.size()));
    bytes(inner.b.data(), inner.b.size());
  }
};

// Bounds-checked reader over one record body; `ok` turns false on the first overrun.
struct Cursor {
  const uint8_t* p;
  size_t n;
  size_t i = 0;
  bool ok = true;
  template <class T>
  T get() {
    T v{};
    if (n - i < sizeof(T)) {
      ok = false;
      i = n;
      return v;
    }
    std::memcpy(&v, p + i, sizeof(T));
    i += sizeof(T);
    return v;
  }
  std::string str() {
    uint32_t len = get<uint32_t>();
    if (!ok || n - i < len) {
      ok = false;
      return {};
    }
    std::string s(reinterpret_cast<const char*>(p + i), len);
    i += len;
    return s;
  }
  std::map<std::string, std::string> str_map() {
    std::map<std::string, std::string> m;
    uint32_t len = get<uint32_t>();
    if (!ok || n - i < len) {
      ok = false;
      return m;
    }
    size_t end = i + len;
    while (ok && i < end) {
      std::string k = str();
      m[k] = str();
    }
    if (i != end) ok = false;
    return m;
  }
};

std::vector<uint8_t> schema_body(const Schema& s) {
  Buf b;
  b.put<uint16_t>(s.id);
  b.str(s.name);
  b.str(s.encoding);
  b.str(s.data);  // uint32 length-prefixed bytes: same layout as a string
  return b.b;
}

std::vector<uint8_t> channel_body(const Channel& c) {
  Buf b;
  b.put<uint16_t>(c.id);
  b.put<uint16_t>(c.schema_id);
  b.str(c.topic);
  b.str(c.message_encoding);
  b.str_map(c.metadata);
  return b.b;
}

std::array<uint32_t, 256> make_crc_table() {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

}  // namespace

uint32_t crc32(const uint8_t* data, size_t size, uint32_t crc) {
  static const std::array<uint32_t, 256> table = make_crc_table();
  crc = ~crc;
  for (size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

// ================================================================ Writer

Writer::Writer(const std::string& path, WriterOptions options) : path_(path), options_(std::move(options)) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw Error("mcap: cannot open '" + path + "' for writing: " + std::strerror(errno));
  put(kMagic, sizeof kMagic);
  Buf h;
  h.str(options_.profile);
  h.str(options_.library);
  put_record(kHeader, h.b);
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; close() errors surface when close() is called explicitly.
  }
}

void Writer::put(const void* data, size_t size) {
  if (std::fwrite(data, 1, size, file_) != size)
    throw Error("mcap: write to '" + path_ + "' failed at offset " + std::to_string(offset_) + ": " +
                std::strerror(errno));
  data_crc_ = crc32(static_cast<const uint8_t*>(data), size, data_crc_);
  offset_ += size;
}

void Writer::put_record(uint8_t opcode, const std::vector<uint8_t>& body) {
  uint8_t head[kRecordHeader];
  head[0] = opcode;
  uint64_t len = body.size();
  std::memcpy(head + 1, &len, 8);
  put(head, sizeof head);
  put(body.data(), body.size());
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  close_chunk();
  Schema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
  put_record(kSchema, schema_body(s));
  schemas_.push_back(s);
  return s.id;
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                             const std::map<std::string, std::string>& metadata) {
  close_chunk();
  Channel c{static_cast<uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  put_record(kChannel, channel_body(c));
  channels_.push_back(c);
  return c.id;
}

void Writer::write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, const uint8_t* data, size_t size) {
  if (closed_) throw Error("mcap: write to '" + path_ + "' after close");
  if (channel_id >= channels_.size())
    throw Error("mcap: write to unknown channel " + std::to_string(channel_id) + " in '" + path_ + "'");
  if (chunk_records_.empty()) {
    chunk_start_ = log_time;
    chunk_end_ = log_time;
  }
  chunk_index_[channel_id].emplace_back(log_time, chunk_records_.size());
  Buf r;
  r.b.reserve(kRecordHeader + kMessagePrefix);
  r.put<uint8_t>(kMessage);
  r.put<uint64_t>(kMessagePrefix + size);
  r.put<uint16_t>(channel_id);
  r.put<uint32_t>(sequence_[channel_id]++);
  r.put<uint64_t>(log_time);
  r.put<uint64_t>(publish_time);
  chunk_records_.insert(chunk_records_.end(), r.b.begin(), r.b.end());
  chunk_records_.insert(chunk_records_.end(), data, data + size);
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);

  if (stats_message_count_ == 0) stats_start_ = stats_end_ = log_time;
  stats_start_ = std::min(stats_start_, log_time);
  stats_end_ = std::max(stats_end_, log_time);
  ++stats_message_count_;
  ++stats_channel_counts_[channel_id];

  if (chunk_records_.size() >= options_.chunk_size) close_chunk();
}

void Writer::close_chunk() {
  if (chunk_records_.empty()) return;
  const uint32_t crc = crc32(chunk_records_.data(), chunk_records_.size());
  std::vector<uint8_t> compressed;
  const std::vector<uint8_t>* records = &chunk_records_;
  std::string compression;
  if (options_.zstd) {
    compressed.resize(ZSTD_compressBound(chunk_records_.size()));
    size_t n = ZSTD_compress(compressed.data(), compressed.size(), chunk_records_.data(), chunk_records_.size(),
                             options_.zstd_level);
    if (ZSTD_isError(n)) throw Error(std::string("mcap: zstd compression failed: ") + ZSTD_getErrorName(n));
    compressed.resize(n);
    records = &compressed;
    compression = "zstd";
  }
  Buf b;
  b.b.reserve(records->size() + 64);
  b.put<uint64_t>(chunk_start_);
  b.put<uint64_t>(chunk_end_);
  b.put<uint64_t>(chunk_records_.size());
  b.put<uint32_t>(crc);
  b.str(compression);
  b.put<uint64_t>(records->size());
  b.bytes(records->data(), records->size());

  ChunkIndex ci{};
  ci.start_time = chunk_start_;
  ci.end_time = chunk_end_;
  ci.chunk_offset = offset_;
  put_record(kChunk, b.b);
  ci.chunk_length = offset_ - ci.chunk_offset;
  const uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    Buf m;
    m.put<uint16_t>(channel);
    m.put<uint32_t>(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      m.put<uint64_t>(t);
      m.put<uint64_t>(off);
    }
    ci.index_offsets[channel] = offset_;
    put_record(kMessageIndex, m.b);
  }
  ci.index_length = offset_ - index_start;
  ci.compression = compression;
  ci.compressed_size = records->size();
  ci.uncompressed_size = chunk_records_.size();
  chunk_indexes_.push_back(std::move(ci));
  chunk_records_.clear();
  chunk_index_.clear();
}

void Writer::flush() {
  if (closed_) return;
  close_chunk();
  if (std::fflush(file_) != 0) throw Error("mcap: flush of '" + path_ + "' failed: " + std::strerror(errno));
}

void Writer::close() {
  if (closed_) return;
  closed_ = true;
  close_chunk();
  Buf de;
  de.put<uint32_t>(data_crc_);
  put_record(kDataEnd, de.b);

  // Summary section; its CRC runs from here through the footer's summary_offset_start.
  const uint64_t summary_start = offset_;
  data_crc_ = 0;
  struct Group {
    uint8_t opcode;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](uint8_t opcode, auto&& write_records) {
    const uint64_t start = offset_;
    write_records();
    if (offset_ > start) groups.push_back({opcode, start, offset_ - start});
  };
  group(kSchema, [&] {
    for (const auto& s : schemas_) put_record(kSchema, schema_body(s));
  });
  group(kChannel, [&] {
    for (const auto& c : channels_) put_record(kChannel, channel_body(c));
  });
  group(kStatistics, [&] {
    Buf b;
    b.put<uint64_t>(stats_message_count_);
    b.put<uint16_t>(static_cast<uint16_t>(schemas_.size()));
    b.put<uint32_t>(static_cast<uint32_t>(channels_.size()));
    b.put<uint32_t>(0);  // attachments
    b.put<uint32_t>(0);  // metadata
    b.put<uint32_t>(static_cast<uint32_t>(chunk_indexes_.size()));
    b.put<uint64_t>(stats_start_);
    b.put<uint64_t>(stats_end_);
    b.put<uint32_t>(static_cast<uint32_t>(stats_channel_counts_.size() * 10));
    for (const auto& [ch, n] : stats_channel_counts_) {
      b.put<uint16_t>(ch);
      b.put<uint64_t>(n);
    }
    put_record(kStatistics, b.b);
  });
  group(kChunkIndex, [&] {
    for (const auto& ci : chunk_indexes_) {
      Buf b;
      b.put<uint64_t>(ci.start_time);
      b.put<uint64_t>(ci.end_time);
      b.put<uint64_t>(ci.chunk_offset);
      b.put<uint64_t>(ci.chunk_length);
      b.put<uint32_t>(static_cast<uint32_t>(ci.index_offsets.size() * 10));
      for (const auto& [ch, off] : ci.index_offsets) {
        b.put<uint16_t>(ch);
        b.put<uint64_t>(off);
      }
      b.put<uint64_t>(ci.index_length);
      b.str(ci.compression);
      b.put<uint64_t>(ci.compressed_size);
      b.put<uint64_t>(ci.uncompressed_size);
      put_record(kChunkIndex, b.b);
    }
  });
  const uint64_t summary_offset_start = offset_;
  for (const auto& g : groups) {
    Buf b;
    b.put<uint8_t>(g.opcode);
    b.put<uint64_t>(g.start);
    b.put<uint64_t>(g.length);
    put_record(kSummaryOffset, b.b);
  }
  Buf f;
  f.put<uint8_t>(kFooter);
  f.put<uint64_t>(20);
  f.put<uint64_t>(summary_start);
  f.put<uint64_t>(summary_offset_start);
  put(f.b.data(), f.b.size());
  const uint32_t summary_crc = data_crc_;
  put(&summary_crc, 4);
  put(kMagic, sizeof kMagic);
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok) throw Error("mcap: closing '" + path_ + "' failed: " + std::strerror(errno));
}

// ================================================================ Reader

uint64_t default_max_chunk_bytes() {
  const char* mb = std::getenv("LFH_MCAP_MAX_CHUNK_MB");
  const uint64_t n = mb && *mb ? std::strtoull(mb, nullptr, 10) : 0;
  return (n > 0 ? n : 1024) << 20;
}

Reader::Reader(const std::string& path, uint64_t max_chunk_bytes) : path_(path), max_chunk_bytes_(max_chunk_bytes) {
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw Error("mcap: cannot open '" + path + "': " + std::strerror(errno));
  std::fseek(file_, 0, SEEK_END);
  file_size_ = static_cast<uint64_t>(std::ftell(file_));
  std::fseek(file_, 0, SEEK_SET);
  uint8_t magic[8] = {};
  if (file_size_ < sizeof magic || std::fread(magic, 1, 8, file_) != 8 || std::memcmp(magic, kMagic, 8) != 0) {
    std::fclose(file_);
    file_ = nullptr;
    throw Error("mcap: '" + path + "' is not an MCAP file: bad magic at offset 0 (" + std::to_string(file_size_) +
                " bytes)");
  }
  offset_ = 8;
}

Reader::~Reader() {
  if (file_) std::fclose(file_);
}

bool Reader::fail(uint64_t offset, const std::string& what) {
  if (!problem_) {
    problem_ = path_ + ": " + what + " at offset " + std::to_string(offset);
    problem_offset_ = offset;
  }
  done_ = true;
  chunk_.clear();
  return false;
}

bool Reader::read_exact(void* buf, size_t n) {
  if (std::fread(buf, 1, n, file_) != n) return false;
  offset_ += n;
  return true;
}

bool Reader::next(Message& out) {
  while (!done_) {
    if (!chunk_.empty()) {
      if (next_from_chunk(out)) return true;
      continue;
    }
    const uint64_t at = offset_;
    if (file_size_ - at < kRecordHeader) {
      return fail(at, file_size_ == at
                          ? "truncated: file ends without a footer"
                          : "truncated: partial record header (" + std::to_string(file_size_ - at) + " bytes)");
    }
    uint8_t head[kRecordHeader];
    read_exact(head, sizeof head);
    const uint8_t opcode = head[0];
    uint64_t len;
    std::memcpy(&len, head + 1, 8);
    if (opcode == 0) return fail(at, "corrupt: invalid record opcode 0x00");
    const uint64_t available = file_size_ - offset_;
    const bool truncated = len > available;
    if (opcode > kDataEnd) {
      // The specification: a reader skips a record of an opcode it does not know (a later
      // version's, or a user-defined 0x80-0xFF one), unread, when it fits in the file.
      char hex[8];
      std::snprintf(hex, sizeof hex, "%02x", opcode);
      if (truncated)
        return fail(at, std::string("truncated: record of unknown opcode 0x") + hex + " and " + std::to_string(len) +
                            " bytes runs past the end of the file");
      if (std::fseek(file_, static_cast<long>(len), SEEK_CUR) != 0) return fail(at, "seek error");
      offset_ += len;
      continue;
    }
    if (truncated && opcode != kChunk)
      return fail(at, std::string("truncated: ") + op_name(opcode) + " record of " + std::to_string(len) +
                          " bytes runs past the end of the file (" + std::to_string(available) + " bytes left)");
    std::vector<uint8_t> body(truncated ? available : len);
    if (!read_exact(body.data(), body.size())) return fail(at, "read error");
    if (opcode == kChunk) {
      if (!load_chunk(body, at, truncated)) return false;
      continue;
    }
    bool got = false;
    if (!parse_record(opcode, body.data(), body.size(), at, false, &out, &got)) return false;
    if (got) return true;
  }
  return false;
}

bool Reader::load_chunk(const std::vector<uint8_t>& body, uint64_t at, bool truncated) {
  Cursor c{body.data(), body.size()};
  c.get<uint64_t>();  // start time
  c.get<uint64_t>();  // end time
  const uint64_t uncompressed_size = c.get<uint64_t>();
  const uint32_t crc = c.get<uint32_t>();
  const std::string compression = c.str();
  const uint64_t records_len = c.get<uint64_t>();
  if (!c.ok) return fail(at, truncated ? "truncated: inside a Chunk header" : "corrupt: malformed Chunk header");
  const size_t have = body.size() - c.i;
  if (!truncated && records_len != have) return fail(at, "corrupt: Chunk records length does not match its record");
  chunk_offset_ = at;
  chunk_data_offset_ = at + kRecordHeader + c.i;
  chunk_pos_ = 0;
  chunk_truncated_ = truncated;
  if (compression.empty()) {
    chunk_.assign(body.begin() + static_cast<long>(c.i), body.end());
    if (!truncated && crc != 0 && crc32(chunk_.data(), chunk_.size()) != crc)
      return fail(at, "corrupt: Chunk CRC mismatch");
  } else if (compression == "zstd") {
    if (truncated) return fail(at, "truncated: zstd Chunk cut off (its messages cannot be recovered)");
    // Checked before anything is allocated: the size the zstd frame itself declares must agree,
    // and neither may pass the ceiling.
    const unsigned long long framed = ZSTD_getFrameContentSize(body.data() + c.i, have);
    if (framed == ZSTD_CONTENTSIZE_ERROR) return fail(at, "corrupt: zstd Chunk does not start with a zstd frame");
    if (framed != ZSTD_CONTENTSIZE_UNKNOWN && framed != uncompressed_size)
      return fail(at, "corrupt: zstd Chunk header claims " + std::to_string(uncompressed_size) +
                          " bytes uncompressed, its frame " + std::to_string(framed));
    if (uncompressed_size > max_chunk_bytes_)
      return fail(at, "refused: zstd Chunk claims " + std::to_string(uncompressed_size) +
                          " bytes uncompressed, above the reader's ceiling of " + std::to_string(max_chunk_bytes_) +
                          " (LFH_MCAP_MAX_CHUNK_MB raises it)");
    chunk_.resize(uncompressed_size);
    size_t n = ZSTD_decompress(chunk_.data(), chunk_.size(), body.data() + c.i, have);
    if (ZSTD_isError(n) || n != uncompressed_size)
      return fail(at, std::string("corrupt: zstd Chunk does not decompress (") +
                          (ZSTD_isError(n) ? ZSTD_getErrorName(n) : "size mismatch") + ")");
    if (crc != 0 && crc32(chunk_.data(), chunk_.size()) != crc) return fail(at, "corrupt: Chunk CRC mismatch");
  } else {
    return fail(at, "unsupported Chunk compression '" + compression + "'");
  }
  if (chunk_.empty() && truncated) return fail(at, "truncated: inside a Chunk, no complete record recovered");
  return true;
}

bool Reader::next_from_chunk(Message& out) {
  while (chunk_pos_ < chunk_.size()) {
    const size_t left = chunk_.size() - chunk_pos_;
    // Offsets inside a compressed chunk have no file position; report the chunk's.
    const uint64_t at = chunk_data_offset_ + chunk_pos_;
    if (left < kRecordHeader) break;
    const uint8_t opcode = chunk_[chunk_pos_];
    uint64_t len;
    std::memcpy(&len, &chunk_[chunk_pos_ + 1], 8);
    if (len > left - kRecordHeader) break;
    const uint8_t* body = &chunk_[chunk_pos_ + kRecordHeader];
    chunk_pos_ += kRecordHeader + len;
    bool got = false;
    if (!parse_record(opcode, body, len, at, true, &out, &got)) return false;
    if (got) return true;
  }
  const bool partial = chunk_pos_ < chunk_.size();
  const uint64_t at = chunk_data_offset_ + chunk_pos_;
  chunk_.clear();
  if (chunk_truncated_)
    return fail(chunk_offset_, "truncated: file ends inside a Chunk (complete messages before byte " +
                                   std::to_string(at) + " were recovered, unchecked by CRC)");
  if (partial) return fail(at, "corrupt: record inside a Chunk runs past the chunk's end");
  return false;
}

bool Reader::parse_record(uint8_t opcode, const uint8_t* body, size_t size, uint64_t at, bool in_chunk, Message* out,
                          bool* got_message) {
  Cursor c{body, size};
  switch (opcode) {
    case kSchema: {
      Schema s;
      s.id = c.get<uint16_t>();
      s.name = c.str();
      s.encoding = c.str();
      s.data = c.str();
      if (!c.ok) return fail(at, "corrupt: malformed Schema record");
      if (!in_summary_) schemas_[s.id] = s;
      return true;
    }
    case kChannel: {
      Channel ch;
      ch.id = c.get<uint16_t>();
      ch.schema_id = c.get<uint16_t>();
      ch.topic = c.str();
      ch.message_encoding = c.str();
      ch.metadata = c.str_map();
      if (!c.ok) return fail(at, "corrupt: malformed Channel record");
      if (ch.schema_id != 0 && !schemas_.count(ch.schema_id))
        return fail(at, "corrupt: Channel '" + ch.topic + "' names unknown schema " + std::to_string(ch.schema_id));
      if (!in_summary_) channels_[ch.id] = ch;
      return true;
    }
    case kMessage: {
      if (size < kMessagePrefix) return fail(at, "corrupt: malformed Message record");
      out->channel_id = c.get<uint16_t>();
      out->sequence = c.get<uint32_t>();
      out->log_time = c.get<uint64_t>();
      out->publish_time = c.get<uint64_t>();
      if (!channels_.count(out->channel_id))
        return fail(at, "corrupt: Message on unknown channel " + std::to_string(out->channel_id));
      out->data.assign(body + kMessagePrefix, body + size);
      ++messages_read_;
      *got_message = true;
      return true;
    }
    case kHeader:
    case kMessageIndex:
    case kChunkIndex:
    case kAttachment:
    case kAttachmentIndex:
    case kStatistics:
    case kMetadata:
    case kMetadataIndex:
    case kSummaryOffset:
      if (in_chunk && opcode != kHeader)
        return fail(at, std::string("corrupt: ") + op_name(opcode) + " inside a Chunk");
      return true;
    case kDataEnd:
      in_summary_ = true;
      return true;
    case kFooter: {
      uint8_t magic[8];
      if (file_size_ - offset_ < 8 || !read_exact(magic, 8)) return fail(offset_, "truncated: missing trailing magic");
      if (std::memcmp(magic, kMagic, 8) != 0) return fail(offset_ - 8, "corrupt: bad trailing magic");
      complete_ = true;
      done_ = true;
      return true;
    }
    default:
      // The specification: a reader skips records of an opcode it does not know (later
      // versions', or user-defined 0x80-0xFF ones); a known one where it cannot be is damage.
      if (opcode > kDataEnd) return true;
      return fail(at, std::string("corrupt: unexpected ") + op_name(opcode) + " record");
  }
}

}  // namespace lfh::mcap
