#include "common/file_io.hpp"

#include <filesystem>
#include <fstream>

#include "common/error.hpp"

namespace lfh {

std::string read_file(const std::string& path, const std::string& who) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(who + ": cannot read " + path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_file_atomic(const std::string& path, const std::string& bytes, const std::string& who) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw Error(who + ": cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace lfh
