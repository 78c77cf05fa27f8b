// What the learner says of this actor's groups. A learner that refuses them (rolled under other
// settings than its own: learner/inbox.hpp) counts them in its heartbeat, a counter
// "refused:<actor id>/<instance>" with the reason as its last error; after `limit` of them this
// actor stops with that reason instead of rolling groups nobody trains on.
#pragma once

#include <string>

#include "common/topics.hpp"

namespace lfh::actor {

class LearnerVerdict {
 public:
  LearnerVerdict(Participant& p, const std::string& actor_id, int limit = 3);
  // Takes the learners' heartbeats that arrived (never blocks); throws lfh::Error with the
  // learner's reason once one refused `limit` of this actor's groups.
  void check();

 private:
  Reader<Status> reader_;
  std::string counter_;
  int limit_;
};

}  // namespace lfh::actor
