#include "common/config_node.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace lfh::config {
namespace {

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

Node::Node(YAML::Node node, std::string file, std::string path, std::shared_ptr<Sets> sets)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      asked_(std::make_shared<std::set<std::string>>()),
      sets_(std::move(sets)) {}

Node Node::load_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": is a directory, not a config file");
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open config file");
  std::stringstream ss;
  ss << in.rdbuf();
  // An empty file would run on the defaults without a word: almost always the wrong file.
  if (ss.str().find_first_not_of(" \t\r\n") == std::string::npos)
    throw ConfigError(path + ": the config file is empty");
  Node n = parse(ss.str(), path);
  // So would a file of comments only (a template whose settings were never written in).
  if (n.node_.size() == 0)
    throw ConfigError(path + ": the config file holds no settings (only comments?); a run would take every default");
  return n;
}

Node Node::parse(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": YAML syntax error: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(name + ": the top level must be a mapping of keys to values");
  return Node(root, name, "", std::make_shared<Sets>());
}

void Node::set(const std::string& assignment, const std::string& origin) {
  const std::string label = origin.empty() ? "--set " + assignment : origin;
  const auto eq = assignment.find('=');
  const std::string key = assignment.substr(0, eq);
  if (eq == std::string::npos || key.empty())
    throw ConfigError(label + ": expected key.path=value (e.g. learner.lr=1e-4)");
  std::vector<std::string> parts;
  for (size_t start = 0;;) {
    const size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (parts.back().empty()) throw ConfigError(label + ": '" + key + "' has an empty key part");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  const std::string text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = text.empty() ? YAML::Node(std::string()) : YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(label + ": the value is not YAML: " + e.msg);
  }
  YAML::Node cur;
  cur.reset(node_);
  std::string walked;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    walked += (walked.empty() ? "" : ".") + parts[i];
    // reset() rebinds a handle; operator= would write into the tree through it.
    YAML::Node next;
    next.reset(cur[parts[i]]);
    if (!next.IsDefined() || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next.reset(cur[parts[i]]);
    } else if (!next.IsMap()) {
      throw ConfigError(label + ": '" + walked + "' is not a mapping in " + file_);
    }
    cur.reset(next);
  }
  cur[parts.back()] = value;
  (*sets_)[key] = label;
}

std::string Node::key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

std::string Node::where(const std::string& key, const YAML::Node& n) const {
  // The longest --set that wrote this key or a mapping above it, or one that made this key as a
  // mapping on its way to a key below it (--set nosuch.key=1 makes 'nosuch').
  for (std::string k = key_path(key);;) {
    const auto it = sets_->find(k);
    if (it != sets_->end()) return it->second;
    const auto dot = k.rfind('.');
    if (dot == std::string::npos) break;
    k.resize(dot);
  }
  const std::string below = key_path(key) + ".";
  for (const auto& [k, label] : *sets_)
    if (k.rfind(below, 0) == 0) return label;
  const auto m = n.Mark();
  if (m.line < 0) return file_;
  return file_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

void Node::fail(const std::string& key, const YAML::Node& at, const std::string& expected) const {
  throw ConfigError(where(key, at) + ": '" + key_path(key) + "': expected " + expected + ", got " + scalar_text(at));
}

YAML::Node Node::lookup(const std::string& key) {
  asked_->insert(key);
  if (!node_.IsMap()) return YAML::Node();
  return node_[key];
}

bool Node::has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }

Node Node::section(const std::string& key) {
  YAML::Node n = lookup(key);
  if (!n.IsDefined()) return Node(YAML::Node(YAML::NodeType::Map), file_, key_path(key), sets_);
  // `policy: ~` (or a section whose settings lost their indentation): defaults, said nowhere.
  if (n.IsNull())
    throw ConfigError(where(key, n) + ": '" + key_path(key) +
                      "' is empty: give its settings below it, or leave it out for the defaults");
  if (!n.IsMap()) fail(key, n, "a mapping");
  return Node(n, file_, key_path(key), sets_);
}

int64_t Node::get_int(const std::string& key, int64_t def, int64_t min, int64_t max) {
  YAML::Node n = lookup(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  const std::string range = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  int64_t v;
  if (!n.IsScalar() || !YAML::convert<int64_t>::decode(n, v)) fail(key, n, range);
  if (v < min || v > max) fail(key, n, range);
  return v;
}

double Node::get_double(const std::string& key, double def, double min, double max) {
  YAML::Node n = lookup(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  std::ostringstream range;
  range << "a number in [" << min << ", " << max << "]";
  double v;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) fail(key, n, range.str());
  if (v < min || v > max) fail(key, n, range.str());
  return v;
}

bool Node::get_bool(const std::string& key, bool def) {
  YAML::Node n = lookup(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  bool v;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(key, n, "true or false");
  return v;
}

std::string Node::get_string(const std::string& key, const std::string& def) {
  YAML::Node n = lookup(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  if (!n.IsScalar()) fail(key, n, "a string");
  return n.Scalar();
}

std::string Node::get_enum(const std::string& key, const std::string& def, const std::vector<std::string>& allowed) {
  YAML::Node n = lookup(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  if (n.IsScalar())
    for (const auto& a : allowed)
      if (n.Scalar() == a) return a;
  fail(key, n, "one of " + join(allowed));
}

std::vector<std::string> Node::get_string_list(const std::string& key, const std::vector<std::string>& def) {
  YAML::Node n = lookup(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  if (!n.IsSequence()) fail(key, n, "a list of strings");
  std::vector<std::string> v;
  for (const auto& e : n) {
    if (!e.IsScalar()) fail(key, e, "a list of strings");
    v.push_back(e.Scalar());
  }
  return v;
}

std::vector<int64_t> Node::get_int_list(const std::string& key, const std::vector<int64_t>& def, int64_t min,
                                        int64_t max) {
  YAML::Node n = lookup(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  const std::string expected =
      "a non-empty list of integers in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!n.IsSequence() || n.size() == 0) fail(key, n, expected);
  std::vector<int64_t> v;
  for (const auto& e : n) {
    int64_t x;
    if (!e.IsScalar() || !YAML::convert<int64_t>::decode(e, x) || x < min || x > max) fail(key, e, expected);
    v.push_back(x);
  }
  return v;
}

std::vector<double> Node::get_double_list(const std::string& key, const std::vector<double>& def, double min,
                                          double max, size_t size) {
  YAML::Node n = lookup(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  std::ostringstream expected;
  expected << (size ? "a list of " + std::to_string(size) : std::string("a non-empty list of")) << " numbers in ["
           << min << ", " << max << "]";
  if (!n.IsSequence() || n.size() == 0 || (size && n.size() != size)) fail(key, n, expected.str());
  std::vector<double> v;
  for (const auto& e : n) {
    double x;
    if (!e.IsScalar() || !YAML::convert<double>::decode(e, x) || !std::isfinite(x) || x < min || x > max)
      fail(key, e, expected.str());
    v.push_back(x);
  }
  return v;
}

std::vector<std::string> Node::keys() {
  std::vector<std::string> k;
  if (!node_.IsMap()) return k;
  for (const auto& kv : node_) {
    k.push_back(kv.first.Scalar());
    asked_->insert(k.back());
  }
  return k;
}

namespace {

void collect_leaves(const YAML::Node& n, const std::string& prefix,
                    std::vector<std::pair<std::string, YAML::Node>>& out) {
  for (const auto& kv : n) {
    const std::string k = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    if (kv.second.IsMap() && kv.second.size() > 0)
      collect_leaves(kv.second, k, out);
    else
      out.emplace_back(k, kv.second);
  }
}

}  // namespace

std::vector<Node::Leaf> Node::leaves() {
  std::vector<Leaf> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) asked_->insert(kv.first.Scalar());
  std::vector<std::pair<std::string, YAML::Node>> found;
  collect_leaves(node_, "", found);
  for (const auto& [key, value] : found) {
    std::string text;
    if (value.IsScalar()) {
      text = value.Scalar();
    } else if (!value.IsNull()) {
      YAML::Emitter e;
      e << YAML::Flow << value;
      text = e.c_str();
    }
    out.push_back({key, text, where(key, value)});
  }
  return out;
}

void Node::finish() const {
  if (!node_.IsMap()) return;
  std::map<std::string, YAML::Mark> first;
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    // YAML forbids a key twice in one mapping; yaml-cpp would keep the first silently.
    if (const auto [it, fresh] = first.emplace(k, kv.first.Mark()); !fresh)
      throw ConfigError(where(k, kv.first) + ": '" + key_path(k) + "' is given twice (first at line " +
                        std::to_string(it->second.line + 1) + ")");
    if (asked_->count(k)) continue;
    std::vector<std::string> known(asked_->begin(), asked_->end());
    throw ConfigError(where(k, kv.first) + ": unknown key '" + key_path(k) + "'" +
                      (path_.empty() ? " at the top level" : " in '" + path_ + "'") + " (known: " + join(known) + ")");
  }
}

}  // namespace lfh::config
