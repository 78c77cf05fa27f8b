// What the learner says of this actor, from its Status heartbeats:
// - a learner that refuses this actor's groups (rolled under other settings than its own:
//   learner/inbox.hpp) counts them in its heartbeat, a counter "refused:<actor id>/<instance>"
//   with the reason as its last error; after `limit` of them this actor stops with that reason
//   instead of rolling groups nobody trains on;
// - a learner that falls silent (killed, hung, its link cut) or stops is said once in this
//   actor's log, and said again when it is heard: otherwise an actor waiting for weights looks
//   the same whether the learner is busy or gone.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "common/topics.hpp"

namespace lfh::actor {

class LearnerVerdict {
 public:
  // `silent_s`: how long without a learner heartbeat before it is called silent (heartbeats
  // come about once a second; the learner calls an actor silent after 5 s).
  LearnerVerdict(Participant& p, const std::string& actor_id, int limit = 3, double silent_s = 5.0);
  // Takes the learners' heartbeats that arrived (never blocks) and logs a learner that fell
  // silent, stopped or was heard again; throws lfh::Error with the learner's reason once one
  // refused `limit` of this actor's groups.
  void check();
  // What check() last said of the learner's liveness ("" until something changed): for tests
  // and for a caller that shows it elsewhere.
  const std::string& news() const { return news_; }
  // True while the learner heard last is silent or stopped (false before any was heard).
  bool learner_gone() const { return gone_; }

 private:
  void watch(std::chrono::steady_clock::time_point now);

  Reader<Status> reader_;
  std::string counter_;
  int limit_;
  double silent_s_;
  std::optional<Status> last_;  // the newest learner heartbeat
  std::chrono::steady_clock::time_point last_at_{};
  bool gone_ = false;
  std::string news_;
};

}  // namespace lfh::actor
