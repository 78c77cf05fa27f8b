// The actor's view of the learner from its heartbeats: a learner that falls silent or stops is
// said once, and said again when it is heard; a learner that refused this actor's groups stops it.
#include <catch2/catch.hpp>

#include <thread>

#include "actor/learner_verdict.hpp"
#include "common/dds.hpp"
#include "common/error.hpp"
#include "common/topics.hpp"
#include "tests/support/process.hpp"
#include "tests/support/samples.hpp"

using namespace lfh;
using namespace std::chrono_literals;

namespace {

Status learner_status(uint64_t seq, ProcessState state = ProcessState::Running) {
  Status s = test::make_status(seq);
  s.experiment = "lv";
  s.role = "learner";
  s.process_id = "learner0";
  s.host = "hostA";
  s.state = state;
  s.counters = {};
  return s;
}

// Calls check() every 50 ms for `d`, writing `beat` (if any) every 100 ms.
void run_for(actor::LearnerVerdict& v, std::chrono::milliseconds d, Writer<Status>* w = nullptr,
             const Status* beat = nullptr) {
  const auto end = std::chrono::steady_clock::now() + d;
  auto next_beat = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() < end) {
    if (w && beat && std::chrono::steady_clock::now() >= next_beat) {
      w->write(*beat);
      next_beat += 100ms;
    }
    v.check();
    std::this_thread::sleep_for(50ms);
  }
}

}  // namespace

TEST_CASE("an actor says when the learner falls silent, stops, and is heard again", "[learner_verdict]") {
  Domain d(test::on_domain(67));
  Participant p(d, "lv");
  Writer<Status> w(p);
  actor::LearnerVerdict v(p, "actor0", 3, 0.6);
  REQUIRE(w.wait_for_readers(1, 10s));

  // Heartbeats of other roles are not the learner's: no learner heard, nothing said.
  Status other = test::make_status(1);
  other.experiment = "lv";
  run_for(v, 1000ms, &w, &other);
  CHECK_FALSE(v.learner_gone());
  CHECK(v.news().empty());

  // A learner beating is not silent.
  Status beat = learner_status(2);
  run_for(v, 1200ms, &w, &beat);
  CHECK_FALSE(v.learner_gone());
  CHECK(v.news().empty());

  // It stops beating without a word: silent after 0.6 s, said once with who and its last state.
  run_for(v, 1200ms);
  REQUIRE(v.learner_gone());
  CHECK_THAT(v.news(),
             Catch::Contains("learner0 on hostA") && Catch::Contains("no heartbeat") && Catch::Contains("running"));

  // Heard again.
  run_for(v, 800ms, &w, &beat);
  CHECK_FALSE(v.learner_gone());
  CHECK_THAT(v.news(), Catch::Contains("heard again"));

  // A STOPPED heartbeat is said at once, as stopped.
  const Status stopped = learner_status(3, ProcessState::Stopped);
  run_for(v, 400ms, &w, &stopped);
  CHECK(v.learner_gone());
  CHECK_THAT(v.news(), Catch::Contains("stopped"));
}

TEST_CASE("an actor the learner refused stops with the learner's reason", "[learner_verdict]") {
  Domain d(test::on_domain(67));
  Participant p(d, "lv2");
  Writer<Status> w(p);
  actor::LearnerVerdict v(p, "actor0", 3, 5.0);
  REQUIRE(w.wait_for_readers(1, 10s));
  Status s = learner_status(1);
  s.experiment = "lv2";
  s.last_error = "actor0 rolled K=2, the run's actor.k is 8";
  s.counters = {{"refused:actor0/" + process_incarnation(), 2.0}};
  run_for(v, 500ms, &w, &s);  // two refusals: below the limit
  s.counters = {{"refused:actor0/" + process_incarnation(), 3.0}};
  w.write(s);
  bool threw = false;
  for (int i = 0; i < 100 && !threw; ++i) {
    try {
      v.check();
    } catch (const Error& e) {
      threw = true;
      CHECK_THAT(std::string(e.what()), Catch::Contains("refused 3") && Catch::Contains("actor.k is 8"));
    }
    std::this_thread::sleep_for(50ms);
  }
  CHECK(threw);
}
