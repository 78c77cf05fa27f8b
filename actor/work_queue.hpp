// The actor's side of actor.work: demand: the learner's newest WorkOrder, and which of the
// draws it gives this actor are still to roll. Orders of another experiment, and orders older
// than the newest taken (a replayed recording), are refused and counted; a restarted learner's
// order (another learner_started_ns) starts the bookkeeping afresh, since what was rolled for
// the old learner died with it.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <set>
#include <string>

#include "common/topics.hpp"

namespace lfh::actor {

struct Job {
  uint64_t draw = 0;
  uint64_t step = 0;
  uint64_t min_version = 0;        // roll with weights of this version or newer
  int64_t learner_started_ns = 0;  // ... published by this learner since its start
};

class WorkQueue {
 public:
  WorkQueue(Participant& p, std::string experiment, std::string actor_id);
  // Takes the orders that arrive within `timeout`.
  void poll(std::chrono::milliseconds timeout);
  // The first draw of the newest order that is this actor's and not yet rolled.
  std::optional<Job> next() const;
  void done(uint64_t draw) { done_.insert(draw); }
  bool has_order() const { return have_; }

 private:
  void accept(WorkOrder&& o);

  Reader<WorkOrder> reader_;
  std::string experiment_, actor_id_;
  WorkOrder order_;
  bool have_ = false;
  std::set<uint64_t> done_;
  uint64_t refused_ = 0;
};

}  // namespace lfh::actor
