// The learner's side of evaluation through EVAL actors (`lfh-actor --eval --eval-every M`):
// EVAL groups of the versions it asked to be evaluated, tallied per version and written to
// eval.jsonl as one line each once all of a version's episodes are in. They never enter a
// training batch.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <optional>
#include <string>

#include "common/messages.hpp"

namespace lfh::learner {

class EvalBook {
 public:
  // every 0: EVAL groups are ignored (and nothing is written); else every version divisible by
  // `every` is evaluated once `episodes` of its EVAL trajectories have arrived.
  EvalBook(int every, int episodes, const std::string& path);
  bool enabled() const { return every_ > 0; }
  // Rollouts collected when `version` was published: the x axis of its evaluation.
  void published(uint64_t version, int64_t rollouts);
  void add(const TrajectoryGroup& g);
  // True while the newest evaluated version up to `version` has not been written yet (EVAL
  // actors take the newest weights, so an older one may have been skipped for good).
  bool pending(uint64_t version) const;
  // Logs every version whose evaluation never completed.
  void drop_pending();
  // The evaluated version with the highest success so far (the earliest of equals), if any:
  // the checkpoint a pruning keeps.
  std::optional<uint64_t> best() const { return best_; }

 private:
  using Tally = std::map<std::string, std::pair<int, int>>;  // task id -> episodes, successes
  static std::pair<int, int> totals(const Tally& t);
  int every_, episodes_;
  std::ofstream out_;
  std::map<uint64_t, int64_t> rollouts_at_;
  std::map<uint64_t, Tally> tally_;
  std::optional<uint64_t> best_;
  double best_rate_ = -1;
};

}  // namespace lfh::learner
