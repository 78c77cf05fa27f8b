// The MCAP writer and reader: round trips, chunking, compression, and every way a file can be bad.
#include <catch2/catch.hpp>
#include <sys/resource.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "common/error.hpp"
#include "common/mcap.hpp"
#include "tests/support/process.hpp"

using namespace lfh;

namespace {

std::string path_of(const std::string& name) { return test::scratch_dir() + "/" + name; }

std::vector<uint8_t> payload(int i, size_t n) {
  std::vector<uint8_t> v(n);
  for (size_t k = 0; k < n; ++k) v[k] = static_cast<uint8_t>(i * 31 + k);
  return v;
}

// Writes `count` messages alternating over two channels; returns the file offset after each
// message's chunk was flushed (one message per chunk when flush_each).
std::vector<uint64_t> write_file(const std::string& path, int count, size_t size, mcap::WriterOptions o,
                                 bool flush_each) {
  mcap::Writer w(path, o);
  const uint16_t s = w.add_schema("test::Blob", "omgidl", "module test { struct Blob { sequence<octet> b; }; };");
  const uint16_t a = w.add_channel(s, "a", "cdr", {{"k", "v"}});
  const uint16_t b = w.add_channel(s, "b", "cdr", {});
  std::vector<uint64_t> ends;
  for (int i = 0; i < count; ++i) {
    auto p = payload(i, size);
    w.write(i % 2 ? b : a, 1000 + i, 500 + i, p.data(), p.size());
    if (flush_each) {
      w.flush();
      ends.push_back(w.bytes_written());
    }
  }
  w.close();
  return ends;
}

std::vector<mcap::Message> read_all(mcap::Reader& r) {
  std::vector<mcap::Message> out;
  mcap::Message m;
  while (r.next(m)) out.push_back(m);
  return out;
}

void truncate_copy(const std::string& from, const std::string& to, uint64_t size) {
  std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(to, size);
}

}  // namespace

TEST_CASE("crc32 matches the IEEE check value", "[mcap]") {
  const std::string s = "123456789";
  CHECK(mcap::crc32(reinterpret_cast<const uint8_t*>(s.data()), s.size()) == 0xCBF43926u);
  // Incremental use gives the same value.
  uint32_t c = mcap::crc32(reinterpret_cast<const uint8_t*>(s.data()), 4);
  CHECK(mcap::crc32(reinterpret_cast<const uint8_t*>(s.data()) + 4, 5, c) == 0xCBF43926u);
}

TEST_CASE("messages round-trip through chunked files, plain and zstd", "[mcap]") {
  for (bool zstd : {false, true}) {
    mcap::WriterOptions o;
    o.zstd = zstd;
    o.chunk_size = 10000;  // several chunks
    const std::string path = path_of(zstd ? "rt-zstd.mcap" : "rt.mcap");
    write_file(path, 50, 3000, o, false);
    mcap::Reader r(path);
    auto msgs = read_all(r);
    INFO("zstd " << zstd);
    CHECK_FALSE(r.problem());
    CHECK(r.complete());
    REQUIRE(msgs.size() == 50);
    for (int i = 0; i < 50; ++i) {
      CHECK(msgs[i].data == payload(i, 3000));
      CHECK(msgs[i].log_time == 1000u + i);
      CHECK(msgs[i].publish_time == 500u + i);
      CHECK(msgs[i].channel_id == (i % 2 ? 1 : 0));
      CHECK(msgs[i].sequence == static_cast<uint32_t>(i / 2));
    }
    REQUIRE(r.channels().size() == 2);
    CHECK(r.channels().at(0).topic == "a");
    CHECK(r.channels().at(0).metadata.at("k") == "v");
    CHECK(r.schemas().at(1).name == "test::Blob");
  }
}

TEST_CASE("zstd chunks are smaller for compressible payloads", "[mcap]") {
  mcap::WriterOptions plain, z;
  z.zstd = true;
  write_file(path_of("c-plain.mcap"), 20, 20000, plain, false);
  write_file(path_of("c-zstd.mcap"), 20, 20000, z, false);
  CHECK(std::filesystem::file_size(path_of("c-zstd.mcap")) < std::filesystem::file_size(path_of("c-plain.mcap")) / 4);
}

TEST_CASE("a truncated file yields every message before the cut and names the offset", "[mcap]") {
  const std::string full = path_of("full.mcap");
  const auto ends = write_file(full, 6, 2000, {}, true);  // one message per chunk
  const uint64_t size = std::filesystem::file_size(full);

  SECTION("cut inside each chunk") {
    for (size_t k = 0; k < ends.size(); ++k) {
      const uint64_t start = k == 0 ? ends[0] - 2100 : ends[k - 1];  // inside message k's chunk
      const uint64_t cut = start + 40;
      const std::string cut_path = path_of("cut.mcap");
      truncate_copy(full, cut_path, cut);
      mcap::Reader r(cut_path);
      auto msgs = read_all(r);
      INFO("cut at " << cut << " (message " << k << ")");
      CHECK(msgs.size() == k);
      REQUIRE(r.problem());
      CHECK(r.problem()->find("truncated") != std::string::npos);
      CHECK(r.problem()->find("offset") != std::string::npos);
      CHECK_FALSE(r.complete());
      REQUIRE(r.problem_offset());
      CHECK(*r.problem_offset() <= cut);
    }
  }
  SECTION("cut after the last chunk: all messages, no footer") {
    truncate_copy(full, path_of("nofooter.mcap"), ends.back());
    mcap::Reader r(path_of("nofooter.mcap"));
    CHECK(read_all(r).size() == 6);
    REQUIRE(r.problem());
    CHECK(r.problem()->find("without a footer") != std::string::npos);
  }
  SECTION("cut inside the trailing magic") {
    truncate_copy(full, path_of("nomagic.mcap"), size - 3);
    mcap::Reader r(path_of("nomagic.mcap"));
    CHECK(read_all(r).size() == 6);
    REQUIRE(r.problem());
    CHECK_FALSE(r.complete());
  }
}

TEST_CASE("complete messages of a cut uncompressed chunk are recovered", "[mcap]") {
  mcap::WriterOptions o;
  o.chunk_size = 1 << 20;  // all 10 messages in one chunk
  const std::string full = path_of("onechunk.mcap");
  write_file(full, 10, 1000, o, false);
  // Each message record is 9 + 22 + 1000 bytes; cut after about 4.5 of them.
  const std::string cut = path_of("onechunk-cut.mcap");
  std::ifstream in(full, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const size_t first = bytes.find(std::string("\x05\xfe\x03\x00\x00\x00\x00\x00\x00", 9));  // opcode 5, length 1022
  REQUIRE(first != std::string::npos);
  truncate_copy(full, cut, first + 4 * 1031 + 500);
  mcap::Reader r(cut);
  auto msgs = read_all(r);
  REQUIRE(msgs.size() == 4);
  CHECK(msgs[3].data == payload(3, 1000));
  REQUIRE(r.problem());
  CHECK(r.problem()->find("inside a Chunk") != std::string::npos);
}

TEST_CASE("a flipped byte inside a chunk is caught by its CRC", "[mcap]") {
  const std::string full = path_of("crc.mcap");
  const auto ends = write_file(full, 4, 2000, {}, true);
  std::fstream f(full, std::ios::in | std::ios::out | std::ios::binary);
  const uint64_t where = ends[1] + 200;  // inside message 2's chunk payload
  f.seekg(static_cast<std::streamoff>(where));
  char c;
  f.get(c);
  f.seekp(static_cast<std::streamoff>(where));
  f.put(static_cast<char>(c ^ 0x55));
  f.close();
  mcap::Reader r(full);
  auto msgs = read_all(r);
  CHECK(msgs.size() == 2);
  REQUIRE(r.problem());
  CHECK(r.problem()->find("CRC mismatch") != std::string::npos);
  CHECK(*r.problem_offset() == ends[1]);
}

TEST_CASE("a file of random bytes is refused with a clear error", "[mcap]") {
  const std::string path = path_of("random.bin");
  std::mt19937 rng(7);
  std::ofstream out(path, std::ios::binary);
  for (int i = 0; i < 4096; ++i) out.put(static_cast<char>(rng()));
  out.close();
  try {
    mcap::Reader r(path);
    FAIL("random bytes were accepted");
  } catch (const Error& e) {
    CHECK_THAT(e.what(),
               Catch::Contains("not an MCAP file") && Catch::Contains("offset 0") && Catch::Contains("random.bin"));
  }
  CHECK_THROWS_WITH(mcap::Reader(path_of("does-not-exist.mcap")), Catch::Contains("cannot open"));
}

TEST_CASE("random bytes after a valid header end the stream with an error, not a crash", "[mcap]") {
  const std::string path = path_of("garbage-tail.mcap");
  write_file(path, 2, 100, {}, true);
  std::ofstream out(path, std::ios::binary | std::ios::in | std::ios::out);
  out.seekp(40);
  std::mt19937 rng(3);
  for (int i = 0; i < 64; ++i) out.put(static_cast<char>(rng()));
  out.close();
  mcap::Reader r(path);
  read_all(r);
  CHECK(r.problem());
}

namespace {

// The file offset of the first Chunk record (opcode 0x06), walking the records from the magic.
uint64_t first_chunk_offset(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  for (uint64_t at = 8; at + 9 <= bytes.size();) {
    uint64_t len = 0;
    std::memcpy(&len, bytes.data() + at + 1, 8);
    if (bytes[at] == 0x06) return at;
    at += 9 + len;
  }
  FAIL("no chunk in " << path);
  return 0;
}

long max_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

}  // namespace

TEST_CASE("a zstd chunk's claimed size is checked before it is allocated", "[mcap]") {
  mcap::WriterOptions o;
  o.zstd = true;
  const std::string good = path_of("claim.mcap");
  write_file(good, 4, 1000, o, false);
  const uint64_t chunk = first_chunk_offset(good);
  for (uint64_t claim : {uint64_t{3} << 30, uint64_t{1} << 62}) {
    INFO("claimed " << claim);
    const std::string bad = path_of("claim-bad.mcap");
    std::filesystem::copy_file(good, bad, std::filesystem::copy_options::overwrite_existing);
    {
      std::fstream f(bad, std::ios::binary | std::ios::in | std::ios::out);
      f.seekp(static_cast<std::streamoff>(chunk + 9 + 16));  // opcode, length, start and end time
      f.write(reinterpret_cast<const char*>(&claim), 8);
    }
    const long rss_before = max_rss_kib();
    mcap::Reader r(bad);
    CHECK(read_all(r).empty());
    REQUIRE(r.problem());
    CHECK_THAT(*r.problem(), Catch::Contains("claim-bad.mcap") && Catch::Contains("offset " + std::to_string(chunk)) &&
                                 Catch::Contains("claims " + std::to_string(claim)));
    CHECK(max_rss_kib() - rss_before < 100 * 1024);  // nothing near the claim was allocated
  }
  // A chunk whose frame agrees with its header but exceeds the reader's ceiling is refused too.
  mcap::Reader small(good, 1000);
  CHECK(read_all(small).empty());
  REQUIRE(small.problem());
  CHECK_THAT(*small.problem(), Catch::Contains("above the reader's ceiling of 1000"));
  // And within the ceiling the same file reads whole.
  mcap::Reader whole(good);
  CHECK(read_all(whole).size() == 4);
}

TEST_CASE("a record of an opcode the reader does not know is skipped, as the specification says", "[mcap]") {
  const std::string good = path_of("known.mcap"), odd = path_of("unknown-op.mcap");
  write_file(good, 4, 100, {}, true);
  std::ifstream in(good, std::ios::binary);
  std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  uint64_t header_len = 0;
  std::memcpy(&header_len, bytes.data() + 9, 8);
  const size_t after_header = 8 + 9 + header_len;
  const std::vector<char> unknown = {char(0x90), 5, 0, 0, 0, 0, 0, 0, 0, 'h', 'e', 'l', 'l', 'o'};
  bytes.insert(bytes.begin() + static_cast<long>(after_header), unknown.begin(), unknown.end());
  std::ofstream(odd, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  mcap::Reader r(odd);
  CHECK(read_all(r).size() == 4);
  CHECK_FALSE(r.problem());
  CHECK(r.complete());
}
