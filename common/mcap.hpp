// MCAP reader and writer, written from the format specification (mcap.dev/spec, major version 0).
//
// The writer produces chunked files (uncompressed by default, zstd as an option) with message
// indexes after every chunk and a full summary section (schemas, channels, statistics, chunk
// indexes, summary offsets), so that standard indexed readers open them. Schema and Channel
// records go in the data section outside chunks, ahead of their first message.
//
// The reader streams a file front to back. It never throws on bad content: a truncated or
// corrupted file ends the stream with problem() naming the offset and what was wrong, after
// every complete message before that point has been returned.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lfh::mcap {

struct Schema {
  uint16_t id = 0;
  std::string name;      // e.g. "lfh::TrajectoryGroup"
  std::string encoding;  // e.g. "omgidl"
  std::string data;      // e.g. the IDL text
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // e.g. "cdr"
  std::map<std::string, std::string> metadata;
};

struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;      // ns since epoch, when the recorder received it
  uint64_t publish_time = 0;  // ns since epoch, the writer's source timestamp
  std::vector<uint8_t> data;
};

struct WriterOptions {
  size_t chunk_size = 4 << 20;  // a chunk is closed once its records reach this size
  bool zstd = false;            // compress chunks with zstd
  int zstd_level = 3;
  std::string profile;  // Header.profile
  std::string library = "lfh";
};

// CRC-32 (IEEE 802.3, reflected), as MCAP uses for chunk, data and summary checks.
uint32_t crc32(const uint8_t* data, size_t size, uint32_t crc = 0);

class Writer {
 public:
  // Opens `path` for writing (truncating it) and writes the magic and Header. Throws lfh::Error.
  Writer(const std::string& path, WriterOptions options = {});
  ~Writer();  // closes the file properly if close() was not called
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  uint16_t add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata);
  // Appends a message to the open chunk; closes the chunk when it is full.
  void write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, const uint8_t* data, size_t size);
  // Closes the open chunk (if any) and flushes it to disk: what was written survives a crash.
  void flush();
  // Writes DataEnd, the summary and the footer. Idempotent.
  void close();

  uint64_t message_count() const { return stats_message_count_; }
  uint64_t bytes_written() const { return offset_; }

 private:
  struct ChunkIndex {
    uint64_t start_time, end_time, chunk_offset, chunk_length;
    std::map<uint16_t, uint64_t> index_offsets;
    uint64_t index_length;
    std::string compression;
    uint64_t compressed_size, uncompressed_size;
  };

  void put(const void* data, size_t size);
  void put_record(uint8_t opcode, const std::vector<uint8_t>& body);
  void close_chunk();

  std::string path_;
  WriterOptions options_;
  std::FILE* file_ = nullptr;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;  // running CRC of the data section
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  // Open chunk.
  std::vector<uint8_t> chunk_records_;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;  // channel -> (log_time, offset)
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::vector<ChunkIndex> chunk_indexes_;
  std::map<uint16_t, uint32_t> sequence_;
  // Statistics.
  uint64_t stats_message_count_ = 0, stats_start_ = 0, stats_end_ = 0;
  std::map<uint16_t, uint64_t> stats_channel_counts_;
  bool closed_ = false;
};

// The most a reader allocates for one decompressed chunk: LFH_MCAP_MAX_CHUNK_MB (1024 when
// unset). A zstd chunk's header states its uncompressed size; a damaged or hostile file must not
// make the reader allocate whatever it claims.
uint64_t default_max_chunk_bytes();

class Reader {
 public:
  // Opens `path`; a file that cannot be opened or does not start with the MCAP magic throws
  // lfh::Error naming the file. A chunk that claims more than `max_chunk_bytes` uncompressed
  // ends the stream with a problem naming its offset.
  explicit Reader(const std::string& path, uint64_t max_chunk_bytes = default_max_chunk_bytes());
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Next message in file order; false at the end of the data or at the first problem.
  bool next(Message& out);

  const std::map<uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<uint16_t, Channel>& channels() const { return channels_; }
  // Set when the stream ended early: "<file>: <what> at offset <n>".
  const std::optional<std::string>& problem() const { return problem_; }
  std::optional<uint64_t> problem_offset() const { return problem_offset_; }
  // True once the footer and trailing magic were read and checked.
  bool complete() const { return complete_; }
  uint64_t messages_read() const { return messages_read_; }

 private:
  bool fail(uint64_t offset, const std::string& what);
  bool read_exact(void* buf, size_t n);
  bool parse_record(uint8_t opcode, const uint8_t* body, size_t size, uint64_t offset, bool in_chunk, Message* out,
                    bool* got_message);
  bool next_from_chunk(Message& out);
  bool load_chunk(const std::vector<uint8_t>& body, uint64_t offset, bool truncated);

  std::string path_;
  std::FILE* file_ = nullptr;
  uint64_t file_size_ = 0;
  uint64_t max_chunk_bytes_ = 0;
  uint64_t offset_ = 0;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  std::optional<std::string> problem_;
  std::optional<uint64_t> problem_offset_;
  bool done_ = false;
  bool complete_ = false;
  bool in_summary_ = false;
  uint64_t messages_read_ = 0;
  // Current chunk being iterated.
  std::vector<uint8_t> chunk_;
  size_t chunk_pos_ = 0;
  uint64_t chunk_offset_ = 0;       // file offset of the chunk record
  uint64_t chunk_data_offset_ = 0;  // file offset of the first record inside the chunk (uncompressed only)
  bool chunk_truncated_ = false;
};

}  // namespace lfh::mcap
