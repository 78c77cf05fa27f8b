// The learner's Inbox keeps what a step can still use and nothing else: an answer to no pending
// group is dropped once no step can wait for it any more, a pending group's answer is kept.
#include <catch2/catch.hpp>

#include <thread>

#include "common/config.hpp"
#include "common/dds.hpp"
#include "common/topics.hpp"
#include "learner/eval_book.hpp"
#include "learner/inbox.hpp"
#include "tests/support/process.hpp"
#include "tests/support/samples.hpp"

using namespace lfh;
using namespace std::chrono_literals;

TEST_CASE("answers no step can use are dropped after twice the hindsight timeout; a pending group's stays", "[inbox]") {
  Domain d(test::on_domain(19));
  Participant p(d, "inbox");
  Config c;
  c.experiment = "inbox";
  c.learner.hindsight_timeout_s = 0.5;
  policy::Architecture arch;  // 64 px frames, 4 proprio, 4 actions: test::make_group's
  learner::EvalBook eval(0, 0, "");
  learner::Inbox box(p, c, arch, eval);
  Writer<TrajectoryGroup> groups(p);
  Writer<HindsightGroup> answers(p);
  REQUIRE(groups.wait_for_readers(1, 10s));
  REQUIRE(answers.wait_for_readers(1, 10s));

  TrajectoryGroup g = test::make_group(1);
  g.experiment = c.experiment;
  g.kind = GroupKind::Train;
  g.policy_version = 0;
  g.group_id = "pending";
  groups.write(g);
  for (const char* id : {"pending", "orphan"}) {  // "orphan": its group was refused, or trained already
    HindsightGroup h = test::make_hindsight(2);
    h.experiment = c.experiment;
    h.group_id = id;
    answers.write(h);
  }
  for (int i = 0; i < 100 && (box.ready() < 1 || box.answers_held() < 2); ++i) box.poll(0, 50ms);
  REQUIRE(box.ready() == 1);
  REQUIRE(box.answers_held() == 2);

  box.expire(0);  // younger than the horizon: both kept
  CHECK(box.answers_held() == 2);
  std::this_thread::sleep_for(1200ms);  // past 2 x 0.5 s
  box.expire(0);
  CHECK(box.answers_held() == 1);
  CHECK(box.answers_dropped() == 1);
  CHECK_FALSE(box.has_answer("orphan"));
  REQUIRE(box.take_groups(1).size() == 1);
  HindsightGroup out;
  CHECK(box.take_answer("pending", out));
  CHECK(out.group_id == "pending");
  CHECK(box.answers_held() == 0);
}
