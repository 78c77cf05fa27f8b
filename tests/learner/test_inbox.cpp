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
  g.settings.clear();  // (the settings rule is the next test's)
  groups.write(g);
  for (const char* id : {"pending", "orphan"}) {  // "orphan": its group was refused, or trained already
    HindsightGroup h = test::make_hindsight(2);
    h.experiment = c.experiment;
    h.group_id = id;
    h.group_digest = group_digest(g);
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
  CHECK(box.take_answer(g, out));
  CHECK(out.group_id == "pending");
  CHECK(box.answers_held() == 0);
}

namespace {

// A learner's Inbox on its own domain, with writers of groups and answers.
struct Bench {
  Domain d{test::on_domain(19)};
  Participant p{d, "inbox-integrity"};
  Config c;
  policy::Architecture arch;
  learner::EvalBook eval{0, 0, ""};
  std::unique_ptr<learner::Inbox> box;
  Writer<TrajectoryGroup> groups{p};
  Writer<HindsightGroup> answers{p};
  Bench() {
    c.experiment = "inbox-integrity";
    c.actor.k = 4;
    box = std::make_unique<learner::Inbox>(p, c, arch, eval);
    REQUIRE(groups.wait_for_readers(1, 10s));
    REQUIRE(answers.wait_for_readers(1, 10s));
  }
  // A group of K = 4 rolled under this learner's settings.
  TrajectoryGroup group(uint64_t seed, const std::string& id) {
    TrajectoryGroup g = test::make_group(seed, 4);
    g.experiment = c.experiment;
    g.policy_version = 0;
    g.group_id = id;
    g.settings.clear();
    for (const auto& [k, v] : actor_shared_settings(c, false)) g.settings.push_back({k, v});
    return g;
  }
  // Polls until `done` holds (generously), every group and answer that came taken.
  template <class F>
  void poll_until(F done) {
    for (int i = 0; i < 200 && !done(); ++i) box->poll(0, 50ms);
  }
};

}  // namespace

TEST_CASE("a group rolled under other settings is refused, naming the setting, both values and the actor", "[inbox]") {
  Bench b;
  TrajectoryGroup k2 = b.group(1, "actor7-k2");  // an actor started with --k 2 in a K = 4 run
  k2.actor_id = "actor7";
  k2.incarnation = "aaaa000011112222";
  k2.trajectories.resize(2);
  for (auto& s : k2.settings)
    if (s.key == "actor.k") s.value = "2";
  b.groups.write(k2);
  TrajectoryGroup short_one = b.group(2, "actor8-short");  // claims K = 4, holds 3
  short_one.actor_id = "actor8";
  short_one.trajectories.resize(3);
  b.groups.write(short_one);
  const TrajectoryGroup good = b.group(3, "actor0-good");
  b.groups.write(good);
  b.poll_until([&] { return b.box->ready() >= 1 && b.box->refused_settings() >= 2; });
  CHECK(b.box->ready() == 1);  // only the good one
  CHECK(b.box->refused_settings() == 2);
  REQUIRE(b.box->refusals().count("actor7/aaaa000011112222") == 1);
  const auto& r = b.box->refusals().at("actor7/aaaa000011112222");
  CHECK(r.why == "actor.k: 2 in the group, 4 here");
  CHECK(r.count == 1);
  bool short_named = false;
  for (const auto& [key, x] : b.box->refusals())
    short_named |= x.actor_id == "actor8" && x.why == "actor.k 4, but the group holds 3 rollouts";
  CHECK(short_named);
}

TEST_CASE("a second group with a seen id and other rollouts is refused; an answer trains only its own group",
          "[inbox]") {
  Bench b;
  const TrajectoryGroup first = b.group(1, "actor0-s1-v0-0");
  TrajectoryGroup other = b.group(2, "actor0-s1-v0-0");  // a second copy of actor0: same id, other rollouts
  other.incarnation = "bbbb000011112222";
  REQUIRE(group_digest(first) != group_digest(other));
  b.groups.write(first);
  b.poll_until([&] { return b.box->ready() >= 1; });
  b.groups.write(other);
  b.groups.write(first);  // the same group again (a redelivery): not a collision
  b.poll_until([&] { return b.box->collisions() >= 1; });
  CHECK(b.box->collisions() == 1);
  CHECK(b.box->ready() == 1);

  // Answers: one computed on the other copy's rollouts (same id), refused; one on this group's, taken.
  HindsightGroup wrong = test::make_hindsight(1);
  wrong.experiment = b.c.experiment;
  wrong.group_id = first.group_id;
  wrong.group_digest = group_digest(other);
  b.answers.write(wrong);
  b.poll_until([&] { return b.box->has_answer(first.group_id); });
  auto taken = b.box->take_groups(1);
  REQUIRE(taken.size() == 1);
  HindsightGroup out;
  CHECK_FALSE(b.box->take_answer(taken[0], out));
  CHECK(b.box->answers_mismatched() == 1);
  HindsightGroup right = wrong;
  right.group_digest = group_digest(first);
  b.answers.write(right);
  b.poll_until([&] { return b.box->has_answer(first.group_id); });
  CHECK(b.box->take_answer(taken[0], out));
  CHECK(b.box->answers_mismatched() == 1);
  // After training, the other copy's group is still refused as a collision.
  b.groups.write(other);
  b.poll_until([&] { return b.box->collisions() >= 2; });
  CHECK(b.box->collisions() == 2);
}
