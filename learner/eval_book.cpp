#include "learner/eval_book.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "common/error.hpp"

namespace lfh::learner {

EvalBook::EvalBook(int every, int episodes, const std::string& path) : every_(every), episodes_(episodes) {
  if (every_ <= 0) return;
  out_.open(path, std::ios::app);
  if (!out_) throw Error("learner: cannot open evaluation file " + path);
}

void EvalBook::published(uint64_t version, int64_t rollouts) {
  if (enabled() && version % static_cast<uint64_t>(every_) == 0) rollouts_at_[version] = rollouts;
}

void EvalBook::add(const TrajectoryGroup& g) {
  auto at = rollouts_at_.find(g.policy_version);
  if (at == rollouts_at_.end()) {
    spdlog::warn("EVAL group {} of policy version {}: not a version this learner evaluates (every {}); ignored",
                 g.group_id, g.policy_version, every_);
    return;
  }
  Tally& per_task = tally_[g.policy_version];
  for (const auto& tr : g.trajectories) {
    ++per_task[g.task_id].first;
    per_task[g.task_id].second += tr.success;
  }
  const auto [episodes, successes] = totals(per_task);
  if (episodes < episodes_) return;
  nlohmann::ordered_json j;
  j["version"] = g.policy_version;
  j["rollouts"] = at->second;
  j["episodes"] = episodes;
  j["success_rate"] = double(successes) / episodes;
  for (const auto& [id, c] : per_task) j["tasks"][id] = {{"episodes", c.first}, {"success", c.second}};
  out_ << j.dump() << "\n";
  out_.flush();
  if (double(successes) / episodes > best_rate_) {
    best_rate_ = double(successes) / episodes;
    best_ = g.policy_version;
  }
  spdlog::info("eval of policy version {}: success {:.3f} ({}/{} episodes, mean action)", g.policy_version,
               j["success_rate"].get<double>(), successes, episodes);
  tally_.erase(g.policy_version);
  rollouts_at_.erase(at);
}

bool EvalBook::pending(uint64_t version) const { return rollouts_at_.upper_bound(version) != rollouts_at_.begin(); }

void EvalBook::drop_pending() {
  for (const auto& [v, r] : rollouts_at_)
    spdlog::warn("no complete evaluation of policy version {} arrived ({} of {} episodes): not written", v,
                 tally_.count(v) ? totals(tally_.at(v)).first : 0, episodes_);
}

std::pair<int, int> EvalBook::totals(const Tally& t) {
  std::pair<int, int> sum{0, 0};
  for (const auto& [id, c] : t) {
    sum.first += c.first;
    sum.second += c.second;
  }
  return sum;
}

}  // namespace lfh::learner
