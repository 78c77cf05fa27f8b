#include "learner/run_state.hpp"

#include <spdlog/spdlog.h>

#include <sstream>

#include "learner/loss.hpp"

namespace lfh::learner {

RunState RunState::fresh(const LearnerConfig& c) {
  RunState s;
  s.cap = c.hindsight_cap;
  s.cap_fixed = !c.auto_cap;
  s.rng.seed(c.seed);
  return s;
}

RunState RunState::restored(const policy::CheckpointMeta& m) {
  RunState s;
  std::istringstream(m.rng_state) >> s.rng;
  s.version = m.version;
  s.step = m.step;
  s.rollouts = m.rollouts;
  s.cap = m.cap;
  s.cap_fixed = m.cap_fixed;
  s.early_losses = m.early_hindsight_losses;
  return s;
}

policy::CheckpointMeta RunState::meta(const policy::Architecture& arch, const std::string& config_hash) const {
  policy::CheckpointMeta m;
  m.version = version;
  m.step = step;
  m.architecture = arch.to_json();
  m.config_hash = config_hash;
  std::ostringstream r;
  r << rng;
  m.rng_state = r.str();
  m.rollouts = rollouts;
  m.cap = cap;
  m.cap_fixed = cap_fixed;
  m.early_hindsight_losses = early_losses;
  return m;
}

void RunState::advance(const UpdateStats& us, const LearnerConfig& c) {
  ++step;
  ++version;
  if (cap_fixed) return;
  early_losses.insert(early_losses.end(), us.hindsight_losses.begin(), us.hindsight_losses.end());
  if (step >= c.auto_cap_steps && !early_losses.empty()) {
    cap = quantile(early_losses, c.auto_cap_quantile);
    cap_fixed = true;
    spdlog::info("auto cap: c = {:.4f}, the {:.0f}th percentile of {} hindsight losses of the first {} steps", cap,
                 100 * c.auto_cap_quantile, early_losses.size(), step);
  }
}

}  // namespace lfh::learner
