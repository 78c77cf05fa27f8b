#include "runner/console.hpp"

#include <cstdio>
#include <fstream>
#include <mutex>

namespace lfh::runner {
namespace {

std::mutex mutex;
std::ofstream log_file;

void line(std::FILE* to, const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex);
  std::fprintf(to, "lfh-experiment: %s\n", text.c_str());
  std::fflush(to);
  if (log_file.is_open()) log_file << text << std::endl;
}

}  // namespace

void console_log_to(const std::string& path) {
  std::lock_guard<std::mutex> lock(mutex);
  if (log_file.is_open()) log_file.close();
  if (!path.empty()) log_file.open(path, std::ios::app);
}

void say(const std::string& text) { line(stdout, text); }
void say_warning(const std::string& text) { line(stderr, text); }

}  // namespace lfh::runner
