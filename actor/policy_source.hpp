// Where an actor's policy comes from: the learner's newest PolicyWeights (lag-0 pacing: a
// budget of groups per version, then wait for the next) or a frozen checkpoint. Shared by the
// sim actor (lfh-actor) and the robot actor (lfh-robot-actor).
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "common/heartbeat.hpp"
#include "common/topics.hpp"
#include "policy/inference.hpp"

namespace lfh::actor {

struct PolicySourceOptions {
  std::string device = "cpu";  // actor.device
  std::string checkpoint;      // "" : the learner's weights
  int groups_per_version = 1;
  int eval_every = 0;  // evaluating actors: every M-th version only
  // Called while ready() waits for weights (a few times a second); may throw to stop the actor.
  std::function<void()> while_waiting;
};

class PolicySource {
 public:
  PolicySource(Participant& p, Heartbeat& hb, PolicySourceOptions o, std::string experiment);
  // The policy for the next group: waits for the first weights, and with lag 0 for a version
  // newer than the one that already produced `groups_per_version` groups. False on shutdown.
  bool ready();
  // Demand mode paces by the WorkOrder: weights are only taken, never budgeted.
  void take(std::chrono::milliseconds timeout);
  // Weights of at least `min_version`, published at or after `since_ns` (a learner's start: weights
  // of an earlier learner, e.g. before a restart, carry versions the new one has not reached).
  bool has_version(uint64_t min_version, int64_t since_ns) const {
    return inference_ && inference_->version() >= min_version && last_created_ns_ >= since_ns;
  }
  void used_once() { ++used_; }
  int used() const { return used_; }
  bool frozen() const { return !reader_; }
  policy::Inference& inference() { return *inference_; }

 private:
  bool stranger(const PolicyWeights& w);
  void accept(const PolicyWeights& w);

  Heartbeat& hb_;
  std::string experiment_;
  PolicySourceOptions o_;
  uint64_t refused_ = 0;
  int used_ = 0;
  int64_t last_created_ns_ = 0;
  std::unique_ptr<Reader<PolicyWeights>> reader_;
  std::unique_ptr<policy::Inference> inference_;
};

}  // namespace lfh::actor
