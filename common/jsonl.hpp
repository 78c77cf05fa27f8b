// JSON Lines files (metrics.jsonl, eval.jsonl) read back whole, for the benches and tests that
// check what a run wrote.
#pragma once

#include <nlohmann/json.hpp>

#include <fstream>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace lfh {

// One value per non-empty line. Throws lfh::Error naming the file and line of a line that is
// not JSON (a run killed mid-write leaves a cut last line).
inline std::vector<nlohmann::json> read_jsonl(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (line.empty()) continue;
    try {
      out.push_back(nlohmann::json::parse(line));
    } catch (const nlohmann::json::parse_error& e) {
      throw Error(path + ":" + std::to_string(n) + ": not JSON (" + e.what() + ")");
    }
  }
  return out;
}

}  // namespace lfh
