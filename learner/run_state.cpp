#include "learner/run_state.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "learner/loss.hpp"

namespace lfh::learner {
namespace {

// 16 hex digits from the random device: unique across restarts, machines and copies of a command.
std::string new_run_id() {
  std::random_device rd;
  char b[17];
  std::snprintf(b, sizeof b, "%08x%08x", rd(), rd());
  return b;
}

}  // namespace

RunState RunState::fresh(const LearnerConfig& c) {
  RunState s;
  s.cap = c.hindsight_cap;
  s.cap_fixed = !c.auto_cap;
  s.lambda = c.hindsight_lambda;
  s.lambda_fixed = !c.auto_lambda;
  s.rng.seed(c.seed);
  s.run_id = new_run_id();
  return s;
}

RunState RunState::restored(const policy::CheckpointMeta& m, const LearnerConfig& c) {
  RunState s;
  std::istringstream(m.rng_state) >> s.rng;
  s.version = m.version;
  s.step = m.step;
  s.rollouts = m.rollouts;
  s.cap = m.cap;
  s.cap_fixed = m.cap_fixed;
  s.early_losses = m.early_hindsight_losses;
  s.lambda = m.lambda >= 0 ? m.lambda : c.hindsight_lambda;
  s.lambda_fixed = m.lambda >= 0 ? m.lambda_fixed : !c.auto_lambda;
  s.early_grad_ratios = m.early_grad_ratios;
  s.run_id = m.run_id;
  if (s.run_id.empty()) {
    s.run_id = new_run_id();
    spdlog::info("the checkpoint predates run ids: this run is {} from now on", s.run_id);
  }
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
  m.lambda = lambda;
  m.lambda_fixed = lambda_fixed;
  m.early_grad_ratios = early_grad_ratios;
  m.run_id = run_id;
  return m;
}

void RunState::advance(const UpdateStats& us, const LearnerConfig& c) {
  ++step;
  ++version;
  if (!lambda_fixed) {
    if (c.lambda_rule == "loss") {
      // The step's mean losses; a step without hindsight samples (L_H 0) is no measurement.
      const double h = std::abs(std::min(us.loss_hindsight, cap));
      if (h > 0 && us.micro_batches > 0) early_grad_ratios.push_back(std::abs(us.loss_grpo) / h);
    } else if (us.grad_norm_grpo > 0 && us.grad_norm_hindsight > 0 && lambda > 0) {
      // grad_norm_hindsight is of lambda * min(L_H, c): divided by lambda, the term's own pull.
      early_grad_ratios.push_back(us.grad_norm_grpo / (us.grad_norm_hindsight / lambda));
    }
    if (step >= c.auto_cap_steps && !early_grad_ratios.empty()) {
      lambda = std::clamp(c.hindsight_pull * quantile(early_grad_ratios, 0.5), 0.01, 100.0);
      lambda_fixed = true;
      spdlog::info("auto lambda: lambda = {:.4f}, {} x the median {} of {} steps", lambda, c.hindsight_pull,
                   c.lambda_rule == "loss" ? "|L_original| / |min(L_H, c)|" : "|grad L_original| / |grad L_H|",
                   early_grad_ratios.size());
    }
  }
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
