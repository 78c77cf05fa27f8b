#include "common/file_io.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/error.hpp"

namespace lfh {

std::string read_file(const std::string& path, const std::string& who) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(who + ": cannot read " + path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_file(const std::string& path, const void* data, size_t size, const std::string& who) {
  const auto failed = [&](int err) { return Error(who + ": cannot write " + path + ": " + std::strerror(err)); };
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw failed(errno);
  const size_t wrote = size ? std::fwrite(data, 1, size, f) : 0;
  const int write_errno = errno;
  // A full disk often shows only at the flush in fclose.
  if (std::fclose(f) != 0) throw failed(errno);
  if (wrote != size) throw failed(write_errno ? write_errno : EIO);
}

void write_file_atomic(const std::string& path, const std::string& bytes, const std::string& who) {
  const std::string tmp = path + ".tmp";
  write_file(tmp, bytes.data(), bytes.size(), who);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(who + ": cannot rename " + tmp + " to " + path + ": " + ec.message());
}

}  // namespace lfh
