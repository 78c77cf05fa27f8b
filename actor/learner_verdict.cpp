#include "actor/learner_verdict.hpp"

#include <spdlog/spdlog.h>

#include <fmt/format.h>

#include "common/error.hpp"

namespace lfh::actor {

LearnerVerdict::LearnerVerdict(Participant& p, const std::string& actor_id, int limit, double silent_s)
    : reader_(p), counter_("refused:" + actor_id + "/" + process_incarnation()), limit_(limit), silent_s_(silent_s) {}

void LearnerVerdict::check() {
  const auto now = std::chrono::steady_clock::now();
  // Drained to the end: after a long rollout the learner's heartbeat may sit behind many others,
  // and one not taken would read as silence.
  for (;;) {
    const std::vector<Status> batch = reader_.take(std::chrono::milliseconds(0), 64);
    for (const Status& s : batch) {
      if (s.role != "learner") continue;
      last_ = s;
      last_at_ = now;
      for (const Counter& c : s.counters)
        if (c.name == counter_ && c.value >= limit_)
          throw Error("the learner (" + s.process_id + " on " + s.host + ") refused " + std::to_string(int(c.value)) +
                      " of this actor's groups (" + s.last_error +
                      "): this actor stops; start it with the experiment's config");
    }
    if (batch.size() < 64) break;
  }
  watch(now);
}

void LearnerVerdict::watch(std::chrono::steady_clock::time_point now) {
  if (!last_) return;
  const Status& s = *last_;
  const std::string who = fmt::format("the learner ({} on {}, pid {})", s.process_id, s.host, s.pid);
  const bool stopped = s.state == ProcessState::Stopped || s.state == ProcessState::Failed;
  const double age = std::chrono::duration<double>(now - last_at_).count();
  if (!gone_ && (stopped || age > silent_s_)) {
    gone_ = true;
    news_ = stopped ? fmt::format("{} {}{}; this actor waits for a learner to publish weights again", who,
                                  s.state == ProcessState::Failed ? "failed" : "stopped",
                                  s.last_error.empty() ? "" : " (" + s.last_error + ")")
                    : fmt::format(
                          "{} has sent no heartbeat for {:.0f} s (its last said {}): killed, hung or cut off "
                          "from this host; this actor waits for its weights (a restarted learner's are taken)",
                          who, age, to_string(s.state));
    spdlog::warn("{}", news_);
  } else if (gone_ && !stopped && age <= silent_s_) {
    gone_ = false;
    news_ = fmt::format("{} is heard again ({})", who, to_string(s.state));
    spdlog::info("{}", news_);
  }
}

}  // namespace lfh::actor
