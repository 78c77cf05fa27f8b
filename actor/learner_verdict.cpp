#include "actor/learner_verdict.hpp"

#include "common/error.hpp"

namespace lfh::actor {

LearnerVerdict::LearnerVerdict(Participant& p, const std::string& actor_id, int limit)
    : reader_(p), counter_("refused:" + actor_id + "/" + process_incarnation()), limit_(limit) {}

void LearnerVerdict::check() {
  for (const Status& s : reader_.take(std::chrono::milliseconds(0), 64)) {
    if (s.role != "learner") continue;
    for (const Counter& c : s.counters)
      if (c.name == counter_ && c.value >= limit_)
        throw Error("the learner (" + s.process_id + " on " + s.host + ") refused " + std::to_string(int(c.value)) +
                    " of this actor's groups (" + s.last_error +
                    "): this actor stops; start it with the experiment's config");
  }
}

}  // namespace lfh::actor
