#include "common/data_files.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "common/error.hpp"

namespace lfh {
namespace {

namespace fs = std::filesystem;

// The folder's name in a data tree, and where the source tree keeps it.
struct Where {
  const char* name;
  const char* source;
};

Where where(DataKind k) {
  switch (k) {
    case DataKind::Tasks:
      return {"tasks", LFH_SOURCE_TREE "/tasks"};
    case DataKind::Assets:
      return {"assets", LFH_SOURCE_TREE "/actor/sim/assets"};
    case DataKind::Prompts:
      return {"prompts", LFH_SOURCE_TREE "/relabeler/prompts"};
    case DataKind::Page:
      return {"page", LFH_SOURCE_TREE "/actor/robot/page"};
    case DataKind::Experiments:
      return {"experiments", LFH_SOURCE_TREE "/experiments"};
  }
  return {"?", ""};
}

std::string installed_tree() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  return (exe.parent_path().parent_path() / "share" / "lfh").string();
}

}  // namespace

std::string data_dir(DataKind kind) {
  const Where w = where(kind);
  std::vector<std::string> tried;
  if (const char* env = std::getenv("LFH_DATA"); env && *env) tried.push_back(std::string(env) + "/" + w.name);
  if (const std::string t = installed_tree(); !t.empty()) tried.push_back(t + "/" + w.name);
  tried.push_back(w.source);
  for (const auto& d : tried) {
    std::error_code ec;
    if (fs::is_directory(d, ec)) return d;
  }
  std::string list;
  for (const auto& d : tried) list += (list.empty() ? "" : ", ") + d;
  throw Error(std::string("lfh's data files (") + w.name + ") are in none of " + list +
              ": set LFH_DATA to a folder holding tasks/, assets/, prompts/, page/ and experiments/ (cmake --install "
              "puts them in "
              "<prefix>/share/lfh)");
}

}  // namespace lfh
