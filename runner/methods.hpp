// Method names as data: experiments/methods.yaml holds the bases (grpo, ppo, lfh and the data
// ablations) and the options a name chains after its base (lfh-dec-fade-eta0.1), each an
// overlay of config settings. A name resolves to the assignments it lays on a run's config,
// each naming the line of methods.yaml it came from, so a bad value is reported there.
#pragma once

#include <string>
#include <vector>

#include "common/config.hpp"

namespace lfh::runner {

struct Method {
  std::string name;
  std::vector<Assignment> sets;  // applied in order on the plan's config
};

class MethodBook {
 public:
  // Reads a methods file; throws config::ConfigError naming the file and line of what is wrong.
  static MethodBook load(const std::string& path);
  // The file lfh ships (experiments/methods.yaml, found like every data file).
  static MethodBook load_default();

  // What `name` means; throws lfh::Error naming the part that is unknown, lacks its number, or
  // does not go with the base or another option, and listing what would.
  Method resolve(const std::string& name) const;
  const std::string& file() const { return file_; }

 private:
  struct Setting {
    std::string key, value;  // value: YAML text, "$" standing for the option's number
    int line = 0;
  };
  struct Part {
    std::string name;
    std::string value;              // "" (none), "number", "integer" or "optional"
    std::vector<std::string> for_;  // the bases it may follow; empty: every one
    std::vector<std::string> not_with;
    std::vector<Setting> set;
    int line = 0;
  };
  const Part* base_of(const std::string& name) const;
  void add(const Part& part, const std::string& number, const std::string& method, std::vector<Assignment>& out) const;

  std::string file_;
  std::vector<Part> bases_, options_;
};

}  // namespace lfh::runner
