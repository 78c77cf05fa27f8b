#include "runner/methods.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <regex>

#include "common/config_node.hpp"
#include "common/data_files.hpp"
#include "common/error.hpp"

namespace lfh::runner {
namespace {

using config::ConfigError;

int line_of(const YAML::Node& n) { return n.Mark().line + 1; }

std::string at(const std::string& file, const YAML::Node& n) { return file + ":" + std::to_string(line_of(n)); }

std::vector<std::string> names_in(const std::string& file, const YAML::Node& n, const std::string& what) {
  if (!n.IsSequence()) throw ConfigError(at(file, n) + ": " + what + " must be a list of names");
  std::vector<std::string> out;
  for (const auto& e : n) {
    if (!e.IsScalar()) throw ConfigError(at(file, e) + ": " + what + " must be a list of names");
    out.push_back(e.Scalar());
  }
  return out;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

bool is_number(const std::string& s, bool whole) {
  static const std::regex decimal("[0-9]+(\\.[0-9]+)?"), integer("[0-9]+");
  return std::regex_match(s, whole ? integer : decimal);
}

}  // namespace

MethodBook MethodBook::load(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot be read");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(path + ": the top level must be a mapping with 'bases' and 'options'");
  MethodBook book;
  book.file_ = path;
  auto settings = [&](const YAML::Node& n, const std::string& what) {
    if (!n.IsMap()) throw ConfigError(at(path, n) + ": " + what + " must be a mapping of setting keys to values");
    std::vector<Setting> out;
    for (const auto& kv : n) {
      if (!kv.second.IsScalar())
        throw ConfigError(at(path, kv.second) + ": " + what + ": '" + kv.first.Scalar() +
                          "' must be one value (write nested keys with dots: learner.lr)");
      out.push_back({kv.first.Scalar(), kv.second.Scalar(), line_of(kv.second)});
    }
    return out;
  };
  for (const auto& top : root) {
    const std::string key = top.first.Scalar();
    if (key != "bases" && key != "options")
      throw ConfigError(at(path, top.first) + ": unknown key '" + key + "' (bases, options)");
    if (!top.second.IsMap()) throw ConfigError(at(path, top.second) + ": '" + key + "' must be a mapping of names");
    for (const auto& kv : top.second) {
      Part p;
      p.name = kv.first.Scalar();
      p.line = line_of(kv.first);
      if (key == "bases") {
        if (!std::regex_match(p.name, std::regex("[a-z][a-z0-9]*(-[a-z][a-z0-9]*)*")))
          throw ConfigError(at(path, kv.first) + ": base '" + p.name + "': lower-case words joined by '-'");
        p.set = settings(kv.second, "base '" + p.name + "'");
        book.bases_.push_back(p);
        continue;
      }
      if (!std::regex_match(p.name, std::regex("[a-z]+")))
        throw ConfigError(at(path, kv.first) + ": option '" + p.name +
                          "': lower-case letters only (its number follows the name)");
      if (!kv.second.IsMap()) throw ConfigError(at(path, kv.second) + ": option '" + p.name + "' must be a mapping");
      for (const auto& f : kv.second) {
        const std::string k = f.first.Scalar();
        if (k == "value") {
          p.value = f.second.Scalar();
          if (p.value != "number" && p.value != "integer" && p.value != "optional")
            throw ConfigError(at(path, f.second) + ": option '" + p.name + "': value is number, integer or optional");
        } else if (k == "for") {
          p.for_ = names_in(path, f.second, "option '" + p.name + "': for");
        } else if (k == "not_with") {
          p.not_with = names_in(path, f.second, "option '" + p.name + "': not_with");
        } else if (k == "set") {
          p.set = settings(f.second, "option '" + p.name + "': set");
        } else {
          throw ConfigError(at(path, f.first) + ": option '" + p.name + "': unknown key '" + k +
                            "' (value, for, not_with, set)");
        }
      }
      if (p.set.empty()) throw ConfigError(at(path, kv.first) + ": option '" + p.name + "' sets nothing");
      book.options_.push_back(p);
    }
  }
  // Every name an option refers to exists, so a typo in the file is found when it is read.
  std::vector<std::string> bases, options;
  for (const auto& b : book.bases_) bases.push_back(b.name);
  for (const auto& o : book.options_) options.push_back(o.name);
  for (const auto& o : book.options_) {
    for (const auto& b : o.for_)
      if (std::find(bases.begin(), bases.end(), b) == bases.end())
        throw ConfigError(path + ":" + std::to_string(o.line) + ": option '" + o.name + "' is for '" + b +
                          "', which is no base (" + joined(bases) + ")");
    for (const auto& n : o.not_with)
      if (std::find(options.begin(), options.end(), n) == options.end())
        throw ConfigError(path + ":" + std::to_string(o.line) + ": option '" + o.name + "' is not_with '" + n +
                          "', which is no option");
  }
  if (book.bases_.empty()) throw ConfigError(path + ": no bases");
  return book;
}

MethodBook MethodBook::load_default() { return load(data_dir(DataKind::Experiments) + "/methods.yaml"); }

const MethodBook::Part* MethodBook::base_of(const std::string& name) const {
  const Part* best = nullptr;
  for (const auto& b : bases_)
    if ((name == b.name || name.rfind(b.name + "-", 0) == 0) && (!best || b.name.size() > best->name.size())) best = &b;
  return best;
}

void MethodBook::add(const Part& part, const std::string& number, const std::string& method,
                     std::vector<Assignment>& out) const {
  for (const auto& s : part.set) {
    std::string v = s.value;
    if (v.find('$') != std::string::npos) {
      if (number.empty()) continue;  // an optional value left out
      for (size_t i; (i = v.find('$')) != std::string::npos;) v.replace(i, 1, number);
    }
    out.push_back(
        {s.key + "=" + v, file_ + ":" + std::to_string(s.line) + " (method '" + method + "', '" + part.name + "')"});
  }
}

Method MethodBook::resolve(const std::string& name) const {
  const Part* base = base_of(name);
  if (!base) {
    std::vector<std::string> b;
    for (const auto& x : bases_) b.push_back(x.name);
    throw Error("unknown method '" + name + "': it starts with none of the bases of " + file_ + " (" + joined(b) +
                "), each followed by options joined with '-'");
  }
  Method m{name, {}};
  add(*base, "", name, m.sets);
  std::vector<std::string> used;
  const std::string rest = name.substr(base->name.size());
  for (size_t start = 1; start <= rest.size();) {
    const size_t dash = rest.find('-', start);
    const std::string token = rest.substr(start, dash == std::string::npos ? std::string::npos : dash - start);
    start = dash == std::string::npos ? rest.size() + 1 : dash + 1;
    if (token.empty()) throw Error("method '" + name + "' has an empty option (two '-' in a row, or one at its end)");
    const Part* opt = nullptr;
    std::string number;
    for (const auto& o : options_) {
      if (token.rfind(o.name, 0) != 0 || (opt && o.name.size() <= opt->name.size())) continue;
      const std::string tail = token.substr(o.name.size());
      if (tail.empty() || (!o.value.empty() && is_number(tail, o.value == "integer"))) {
        opt = &o;
        number = tail;
      }
    }
    if (!opt) {
      std::vector<std::string> names;
      for (const auto& o : options_)
        names.push_back(o.name + (o.value.empty() ? "" : o.value == "optional" ? "[X]" : "X"));
      for (const auto& o : options_)
        if (token.rfind(o.name, 0) == 0 && !o.value.empty())
          throw Error("'" + token + "' in method '" + name + "': '" + o.name + "' takes " +
                      (o.value == "integer" ? "a whole number" : "a number") + " right after its name (e.g. " + o.name +
                      (o.value == "integer" ? "4" : "0.5") + ")");
      throw Error("'" + token + "' in method '" + name + "' is no option of " + file_ + " (" + joined(names) + ")");
    }
    if (number.empty() && (opt->value == "number" || opt->value == "integer"))
      throw Error("'" + token + "' in method '" + name + "' needs a number (e.g. " + opt->name +
                  (opt->value == "integer" ? "4" : "0.5") + ")");
    if (!opt->for_.empty() && std::find(opt->for_.begin(), opt->for_.end(), base->name) == opt->for_.end())
      throw Error("'" + token + "' in method '" + name + "' is an option of " + joined(opt->for_) + ", not of " +
                  base->name);
    for (const auto& u : used)
      if (std::find(opt->not_with.begin(), opt->not_with.end(), u) != opt->not_with.end())
        throw Error("method '" + name + "' has both '" + u + "' and '" + opt->name + "', which exclude each other");
    used.push_back(opt->name);
    add(*opt, number, name, m.sets);
  }
  return m;
}

}  // namespace lfh::runner
