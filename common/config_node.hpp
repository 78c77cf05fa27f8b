// A checked view of one YAML mapping: typed getters with defaults and ranges, and finish(),
// which rejects every key that no getter asked for. Errors name the file, line, key path and
// what was expected.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace lfh::config {

class ConfigError : public Error {
 public:
  using Error::Error;
};

class Node {
 public:
  // Parses a file; a missing file or a YAML syntax error throws ConfigError naming the file.
  static Node load_file(const std::string& path);
  // Parses text; `name` stands for the file in messages.
  static Node parse(const std::string& text, const std::string& name);

  // Applies one command-line `--set key.path=value` on top of this (top-level) mapping. The
  // value is YAML: a scalar, a list `[a, b]` or a mapping `{k: v}`; an empty value is the empty
  // string. Every later error about that key (type, range, unknown key) names the --set
  // instead of the file, or `origin` when given (e.g. "experiments/methods.yaml:12 (method
  // 'lfh-eta0.1')": an overlay read from a file). Throws ConfigError for a malformed assignment.
  void set(const std::string& assignment, const std::string& origin = "");

  // A nested mapping; a missing key gives an empty mapping (all defaults).
  Node section(const std::string& key);
  bool has(const std::string& key) const;

  int64_t get_int(const std::string& key, int64_t def, int64_t min, int64_t max);
  double get_double(const std::string& key, double def, double min, double max);
  bool get_bool(const std::string& key, bool def);
  std::string get_string(const std::string& key, const std::string& def);
  std::string get_enum(const std::string& key, const std::string& def, const std::vector<std::string>& allowed);
  std::vector<std::string> get_string_list(const std::string& key, const std::vector<std::string>& def);
  // `size` 0: any non-empty length.
  std::vector<double> get_double_list(const std::string& key, const std::vector<double>& def, double min, double max,
                                      size_t size);
  std::vector<int64_t> get_int_list(const std::string& key, const std::vector<int64_t>& def, int64_t min, int64_t max);

  // The keys of this mapping, for sections whose keys are names (e.g. object names); they
  // count as asked for.
  std::vector<std::string> keys();

  // Every leaf below this mapping as a key path relative to it ("learner.lr": nested mappings
  // and dotted keys alike), its value as YAML text, and where it came from (file:line or the
  // --set): a mapping of settings to lay on another config. Its keys count as asked for.
  struct Leaf {
    std::string key, value, where;
  };
  std::vector<Leaf> leaves();

  // Throws ConfigError on the first key in this mapping that no getter or section() asked for.
  void finish() const;

  const std::string& path() const { return path_; }  // "transport.peers" etc., "" at the top
  const std::string& file() const { return file_; }

 private:
  using Sets = std::map<std::string, std::string>;  // key path -> where the assignment that wrote it came from
  Node(YAML::Node node, std::string file, std::string path, std::shared_ptr<Sets> sets);
  std::string key_path(const std::string& key) const;
  // Where a key's value came from: "--set k=v" when a --set wrote it (or a mapping above
  // it), else file:line:column of `n`.
  std::string where(const std::string& key, const YAML::Node& n) const;
  [[noreturn]] void fail(const std::string& key, const YAML::Node& at, const std::string& expected) const;
  YAML::Node lookup(const std::string& key);

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> asked_;  // keys asked for in this mapping
  std::shared_ptr<Sets> sets_;                    // shared by the whole tree
};

}  // namespace lfh::config
