// One learner step's metrics line in metrics.jsonl (its fields: docs/ARCHITECTURE.md, learner):
// what the step took in, what the relabeler answered, the update's statistics and the timing.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/messages.hpp"
#include "learner/batch.hpp"
#include "learner/update.hpp"

namespace lfh::learner {

struct StepRecord {
  std::string run_id;  // which training run (RunState::run_id)
  int64_t step = 0;
  uint64_t version = 0;
  std::string algorithm;
  bool critic = false;   // the algorithm has a value head (its loss and explained variance are recorded)
  int64_t rollouts = 0;  // trajectories consumed so far, this step's included
  size_t groups = 0;
  int trajectories = 0, successes = 0;
  int groups_kept = 0, groups_grpo = 0, groups_hindsight = 0;
  bool hindsight_run = false;          // LfH: relabel outcomes and named goals are recorded
  std::map<std::string, int> relabel;  // answer status -> groups ("missing": no answer came)
  nlohmann::ordered_json named;        // per relabeled group: g, g', rollouts achieving g'
  int64_t samples_grpo = 0, samples_hindsight = 0;
  uint64_t dropped_stale = 0, refused = 0;
  uint64_t foreign = 0, malformed = 0;  // samples of another experiment; groups the policy cannot take
  // Groups rolled under other settings than the learner's; groups whose id another group with
  // other rollouts had; hindsight answers computed on other rollouts than their group's.
  uint64_t refused_settings = 0, collisions = 0, answers_mismatched = 0;
  // How old the step's groups were: versions between each group's and the one it updates.
  double lag_mean = 0;
  uint64_t lag_max = 0;
  std::map<std::string, int> groups_by_actor;
  // Per source (actor id: actor<N>, robot<N>): trajectories and successes, so a sim actor and a
  // lab robot feeding one learner are told apart.
  std::map<std::string, std::pair<int, int>> success_by_actor;
  bool on_demand = false;  // actor.work: demand (the two counts below, cumulative)
  uint64_t work_unwanted = 0, work_reassigned = 0;
  uint64_t work_open = 0;  // the most draws out at once since the last step's record
  UpdateStats update;
  double cap = 0;
  double lambda = 1;  // the hindsight weight in force
  double wait_s = 0, compute_s = 0, publish_s = 0, wall_s = 0;

  double train_success() const { return trajectories ? double(successes) / trajectories : 0.0; }
  nlohmann::ordered_json to_json() const;
};

// Drops the lines of a JSONL file whose integer `field` is above `limit` — what a run killed
// past its newest checkpoint wrote for the steps it is about to do again — through a temporary
// file and a rename; returns how many lines it dropped (0 for a missing file). Throws lfh::Error
// naming the file and line for a line that is not JSON with that field.
int cut_jsonl(const std::string& path, const char* field, int64_t limit);

// The counts of one step: what its groups achieved, which gave gradient, what was answered.
StepRecord describe_step(const std::vector<TrajectoryGroup>& groups, const StepBatch& batch,
                         const std::map<std::string, HindsightGroup>& answers, bool hindsight_run);

}  // namespace lfh::learner
