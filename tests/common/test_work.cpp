// Demand-driven work: draws fixed by (seed, number) alone and spread over the task suite; group
// ids that carry their draw; round-robin assignment that appends to what an actor holds.
#include <catch2/catch.hpp>

#include <map>
#include <set>

#include "common/work.hpp"

using namespace lfh;

TEST_CASE("a draw depends on the seed and its number only, and covers the suite", "[work]") {
  const work::Draw a = work::draw(3, 42, 10, 50), b = work::draw(3, 42, 10, 50);
  CHECK(a.task == b.task);
  CHECK(a.initial_state == b.initial_state);
  CHECK(a.noise_seed == b.noise_seed);
  CHECK(work::draw(4, 42, 10, 50).noise_seed != a.noise_seed);
  CHECK(work::draw(3, 43, 10, 50).noise_seed != a.noise_seed);
  std::map<size_t, int> tasks;
  std::set<int> states;
  for (uint64_t n = work::first_draw(5); n < work::first_draw(5) + 2000; ++n) {
    const work::Draw d = work::draw(1, n, 10, 50);
    REQUIRE(d.task < 10);
    REQUIRE(d.initial_state >= 0);
    REQUIRE(d.initial_state < 50);
    ++tasks[d.task];
    states.insert(d.initial_state);
  }
  CHECK(tasks.size() == 10);
  for (const auto& [t, n] : tasks) CHECK(n > 140);  // 200 expected each: neighbouring numbers do not cluster
  CHECK(states.size() == 50);
}

TEST_CASE("a group id carries its draw, and other ids carry none", "[work]") {
  const std::string id = work::group_id("actor7", 3, 12, work::first_draw(12) + 5);
  CHECK(id == "actor7-s3-v12-d12582917");
  REQUIRE(work::draw_of(id));
  CHECK(*work::draw_of(id) == work::first_draw(12) + 5);
  CHECK_FALSE(work::draw_of("actor1-s1-v3-2"));  // a static actor's id
  CHECK_FALSE(work::draw_of("actor1-s1-v3-d"));
  CHECK_FALSE(work::draw_of("actor1-s1-v3-d12x"));
  CHECK_FALSE(work::draw_of("actor1-s1-v3-d-4"));
}

TEST_CASE("draws go round-robin to the actors, appended to what they hold", "[work]") {
  std::vector<WorkItem> items;
  work::assign(items, {10, 11, 12, 13, 14}, {"actor1", "actor2"});
  REQUIRE(items.size() == 2);
  CHECK(items[0].actor_id == "actor1");
  CHECK(items[0].draws == std::vector<uint64_t>{10, 12, 14});
  CHECK(items[1].draws == std::vector<uint64_t>{11, 13});
  work::assign(items, {20, 21}, {"actor2", "actor3"});  // actor1 left: its draws given again
  REQUIRE(items.size() == 3);
  CHECK(items[1].draws == std::vector<uint64_t>{11, 13, 20});
  CHECK(items[2].actor_id == "actor3");
  CHECK(items[2].draws == std::vector<uint64_t>{21});
  work::assign(items, {30}, {});  // nobody to give them to
  CHECK(items.size() == 3);
  WorkOrder o;
  o.items = items;
  CHECK(work::draws_for(o, "actor3") == std::vector<uint64_t>{21});
  CHECK(work::draws_for(o, "actor9").empty());
}

TEST_CASE("deals that start where the last one ended give every actor its turn", "[work]") {
  // Eight actors, four draws a step, names that sort out of numeric order: over two steps each
  // actor gets one draw (a deal from the first each time would give actor1..actor4 all of them).
  const std::vector<std::string> actors = {"actor1", "actor10", "actor2", "actor3",
                                           "actor4", "actor5",  "actor6", "actor7"};
  std::map<std::string, int> got;
  size_t dealt = 0;
  for (uint64_t step = 1; step <= 4; ++step) {
    std::vector<WorkItem> items;
    std::vector<uint64_t> draws;
    for (uint64_t i = 0; i < 4; ++i) draws.push_back(work::first_draw(step) + i);
    work::assign(items, draws, actors, dealt % actors.size());
    dealt += draws.size();
    for (const auto& it : items) got[it.actor_id] += static_cast<int>(it.draws.size());
  }
  REQUIRE(got.size() == actors.size());
  for (const auto& [a, n] : got) {
    INFO(a);
    CHECK(n == 2);
  }
  std::vector<WorkItem> items;
  work::assign(items, {1, 2, 3}, {"a", "b"}, 5);  // first wraps around the actors
  CHECK(work::draws_for(WorkOrder{.items = items}, "b") == std::vector<uint64_t>{1, 3});
}
