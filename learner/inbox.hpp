// What arrives at the learner over DDS, and the rules for which of it a step may use: TRAIN
// groups of the current policy version (within the configured lag), each taken once, and the
// relabeler's answers made in the relabel mode this run expects. EVAL groups go to the
// EvalBook; DEMO groups are ignored. Samples of another experiment and groups the policy cannot
// take (another frame size, action or proprio dimension) are logged, counted and skipped: one
// bad sample never stops the learner. A TRAIN group must have been rolled under this learner's
// settings (the settings it carries, each compared with this config's: actor.k, ...), and a
// second group with an id already seen is refused unless it is the same group (its digest);
// an answer trains only on the group whose digest it carries.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/config.hpp"
#include "common/topics.hpp"
#include "learner/eval_book.hpp"
#include "policy/architecture.hpp"

namespace lfh::learner {

class Inbox {
 public:
  Inbox(Participant& p, const Config& c, const policy::Architecture& arch, EvalBook& eval);

  // Pulls what arrived within `timeout`.
  void poll(uint64_t version, std::chrono::milliseconds timeout);
  // Drops groups that became too old for `version` (counted), and answers that no step can use
  // any more: for no pending group, and older than twice learner.hindsight_timeout_s (a group
  // taken for a step waits at most that long for its answer; an answer that came before its
  // group is joined by it long before). Without it a long run keeps every answer to a refused,
  // unwanted or already trained group.
  void expire(uint64_t version);
  size_t ready() const { return pending_.size(); }
  // Pending groups per actor id.
  std::map<std::string, size_t> pending_by_actor() const;
  // The first B pending groups by group_id; their answers stay until taken with take_answer.
  std::vector<TrajectoryGroup> take_groups(size_t b);
  bool has_answer(const std::string& group_id) const { return answers_.count(group_id) > 0; }
  // When a pending group, or one of the last take_groups, arrived (dds_time, this host's clock).
  int64_t arrived_ns(const std::string& group_id) const;
  // Moves a group's answer out (false when there is none, or when the answer was computed on
  // other rollouts than `group`'s: refused, logged and counted).
  bool take_answer(const TrajectoryGroup& group, HindsightGroup& out);
  uint64_t dropped_stale() const { return dropped_stale_; }
  uint64_t refused() const { return refused_; }
  uint64_t foreign() const { return foreign_; }
  uint64_t malformed() const { return malformed_; }
  uint64_t answers_dropped() const { return answers_dropped_; }
  uint64_t refused_settings() const { return refused_settings_; }
  uint64_t collisions() const { return collisions_; }
  uint64_t answers_mismatched() const { return answers_mismatched_; }
  // Per actor (id and incarnation) whose groups were refused for their settings: how many, and
  // the last reason ("actor.k: 2 in the group, 4 here").
  struct Refusal {
    std::string actor_id, incarnation, why;
    uint64_t count = 0;
  };
  const std::map<std::string, Refusal>& refusals() const { return refusals_; }
  size_t answers_held() const { return answers_.size(); }
  // A last say over TRAIN groups that pass every other rule (actor.work: demand: is it for an
  // open draw?); a group it refuses is dropped, the filter counts it.
  void set_filter(std::function<bool(const TrajectoryGroup&)> f) { filter_ = std::move(f); }

 private:
  void accept(TrajectoryGroup&& g, uint64_t version);
  void accept(HindsightGroup&& h);
  // True (logged, counted) for a sample to skip.
  bool refuse_foreign(const std::string& experiment, const char* what, const std::string& id);
  bool refuse_malformed(const TrajectoryGroup& g);
  bool refuse_settings(const TrajectoryGroup& g);

  Reader<TrajectoryGroup> groups_;
  Reader<HindsightGroup> hindsight_;
  const Config& full_;
  const LearnerConfig& config_;
  std::string experiment_;
  RelabelMode mode_;
  const policy::Architecture& arch_;
  EvalBook& eval_;
  std::map<std::string, TrajectoryGroup> pending_;
  std::map<std::string, int64_t> arrived_, taken_arrived_;
  std::map<std::string, HindsightGroup> answers_;
  std::map<std::string, int64_t> answer_arrived_;
  std::map<std::string, uint64_t> consumed_;  // trained group ids -> their digests
  std::map<std::string, Refusal> refusals_;
  std::function<bool(const TrajectoryGroup&)> filter_;
  uint64_t dropped_stale_ = 0, refused_ = 0, foreign_ = 0, malformed_ = 0, answers_dropped_ = 0;
  uint64_t refused_settings_ = 0, collisions_ = 0, answers_mismatched_ = 0;
};

}  // namespace lfh::learner
