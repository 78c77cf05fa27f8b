// The task grammar and its predicates, on sentences and hand-built states.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "tasks/grammar.hpp"
#include "tasks/predicates.hpp"
#include "common/config_node.hpp"
#include "tests/support/process.hpp"

using namespace lfh::tasks;
using Catch::Contains;

namespace {
const SceneVocabulary kScene{{"red cube", "green cube", "blue cube", "bowl", "plate", "mug"}, {"drawer"}};

Thresholds thresholds() { return load_thresholds(std::string(LFH_TASKS_DIR) + "/predicates.yaml"); }

WorldState table() {
  WorldState s;
  s.objects = {{"red cube", {0, 0, 0.02}},
               {"green cube", {0.05, 0.15, 0.02}},
               {"bowl", {0.2, -0.2, 0.005}},
               {"plate", {0.2, 0.2, 0.006}}};
  s.fixtures = {{"drawer", 0.0}};
  return s;
}
}  // namespace

TEST_CASE("every template parses and describes back", "[grammar]") {
  const std::vector<Goal> goals = {
      {Pred::Lifted, "red cube", "", Direction::None},  {Pred::On, "green cube", "plate", Direction::None},
      {Pred::In, "blue cube", "bowl", Direction::None}, {Pred::Near, "mug", "plate", Direction::None},
      {Pred::Pushed, "red cube", "", Direction::Left},  {Pred::Pushed, "mug", "", Direction::Back},
      {Pred::Open, "drawer", "", Direction::None},      {Pred::Closed, "drawer", "", Direction::None}};
  for (const auto& g : goals) {
    INFO(describe(g));
    CHECK(parse(describe(g), kScene) == g);
    CHECK(parse(paraphrase(g), kScene) == g);
    if (g.pred != Pred::Open && g.pred != Pred::Closed) CHECK(normalize(paraphrase(g)) != normalize(describe(g)));
  }
  CHECK(parse("Lift the red cube.", kScene) == goals[0]);
  CHECK(parse("place the green cube onto the plate", kScene) == goals[1]);
  CHECK(parse("push the red cube to the left", kScene) == goals[4]);
  CHECK(normalize("  Put the RED cube, on the plate! ") == "put the red cube on the plate");
}

TEST_CASE("bad instructions name the word and where it is", "[grammar]") {
  CHECK_THROWS_WITH(parse("pick up the toaster", kScene), Contains("unknown word 'toaster' at word 4"));
  CHECK_THROWS_WITH(parse("put the red cube on the drawer", kScene), Contains("'drawer' at word 7 is not a object"));
  CHECK_THROWS_WITH(parse("open the bowl", kScene), Contains("'bowl' at word 3 is not a fixture"));
  CHECK_THROWS_WITH(parse("push the mug up", kScene), Contains("'up' is not a direction"));
  CHECK_THROWS_WITH(parse("the red cube", kScene), Contains("no template starts with 'the'"));
  CHECK_THROWS_WITH(parse("put the plate on the plate", kScene), Contains("the same"));
  CHECK_THROWS_WITH(parse("", kScene), Contains("empty"));
  CHECK_THROWS_WITH(parse("pick up the red cube the", kScene), Contains("unexpected 'the' at word 6"));
}

TEST_CASE("the vocabulary holds every word the grammar can say", "[grammar]") {
  const auto v = vocabulary(kScene);
  for (const char* w : {"pick", "cube", "red", "drawer", "left", "mug"})
    CHECK(std::binary_search(v.begin(), v.end(), w));
  CHECK(std::is_sorted(v.begin(), v.end()));
}

TEST_CASE("Lifted, Pushed and Near on hand-built states", "[predicates]") {
  const Thresholds t = thresholds();
  const WorldState s0 = table();
  WorldState s = s0;
  s.objects["red cube"][2] = 0.02 + 0.06;
  CHECK(judge({Pred::Lifted, "red cube"}, s0, s, t).holds);
  CHECK(judge({Pred::Lifted, "red cube"}, s0, s, t).margin == Approx(0.01));
  s.objects["red cube"][2] = 0.02 + 0.04;
  CHECK_FALSE(judge({Pred::Lifted, "red cube"}, s0, s, t).holds);

  s = s0;
  s.objects["red cube"][1] = 0.07;  // slid left
  CHECK(judge({Pred::Pushed, "red cube", "", Direction::Left}, s0, s, t).holds);
  CHECK_FALSE(judge({Pred::Pushed, "red cube", "", Direction::Right}, s0, s, t).holds);
  s.objects["red cube"][2] = 0.1;  // carried, not pushed
  CHECK_FALSE(judge({Pred::Pushed, "red cube", "", Direction::Left}, s0, s, t).holds);

  s = s0;
  s.objects["red cube"] = {0.12, 0.15, 0.02};  // 7 cm from the green cube
  CHECK(judge({Pred::Near, "red cube", "green cube"}, s0, s, t).holds);
  s.objects["red cube"] = {0.0, 0.02, 0.02};
  CHECK_FALSE(judge({Pred::Near, "red cube", "green cube"}, s0, s, t).holds);
}

TEST_CASE("progress: the share of the initial shortfall closed, 1 only on success", "[predicates][progress]") {
  const Thresholds t = thresholds();
  const WorldState s0 = table();
  const Goal left{Pred::Pushed, "red cube", "", Direction::Left};
  WorldState s = s0;
  CHECK(progress(left, s0, s, t) == 0.0);  // nothing moved
  s.objects["red cube"][1] = 0.025;        // half the 5 cm push
  CHECK(progress(left, s0, s, t) == Approx(0.5));
  s.objects["red cube"][1] = -0.03;  // the wrong way
  CHECK(progress(left, s0, s, t) == 0.0);
  s.objects["red cube"][1] = 0.049;  // just short: below 1
  CHECK(progress(left, s0, s, t) < 1.0);
  CHECK(progress(left, s0, s, t) == Approx(0.98));
  s.objects["red cube"][1] = 0.06;
  CHECK(progress(left, s0, s, t) == 1.0);

  const Goal near{Pred::Near, "red cube", "bowl"};  // 28 cm apart; near is 10 cm
  s = s0;
  s.objects["red cube"] = {0.1, -0.1, 0.02};  // 14 cm away
  const double shortfall0 = std::hypot(0.2, 0.2) - 0.10, shortfall = std::hypot(0.1, 0.1) - 0.10;
  CHECK(progress(near, s0, s, t) == Approx(1.0 - shortfall / shortfall0));
}

TEST_CASE("On and In need the object released on or in the receptacle", "[predicates]") {
  const Thresholds t = thresholds();
  const WorldState s0 = table();
  WorldState s = s0;
  s.objects["red cube"] = {0.21, 0.19, 0.006 + 0.026};
  CHECK(judge({Pred::On, "red cube", "plate"}, s0, s, t).holds);
  s.touching.insert("red cube");  // still held
  CHECK_FALSE(judge({Pred::On, "red cube", "plate"}, s0, s, t).holds);
  s.touching.clear();
  s.objects["red cube"][2] = 0.2;  // hovering well above
  CHECK_FALSE(judge({Pred::On, "red cube", "plate"}, s0, s, t).holds);
  s.objects["red cube"] = {0.2, -0.2, 0.005 + 0.03};
  CHECK(judge({Pred::In, "red cube", "bowl"}, s0, s, t).holds);
  s.objects["red cube"] = {0.2, -0.27, 0.005 + 0.03};  // beside the bowl
  CHECK_FALSE(judge({Pred::In, "red cube", "bowl"}, s0, s, t).holds);
  CHECK_THROWS_WITH(judge({Pred::In, "red cube", "plate"}, s0, s, t), Contains("nothing can be put in the plate"));
}

TEST_CASE("Open and Closed judge the fixture joint", "[predicates]") {
  const Thresholds t = thresholds();
  const WorldState s0 = table();
  WorldState s = s0;
  s.fixtures["drawer"] = 0.1;
  CHECK(judge({Pred::Open, "drawer"}, s0, s, t).holds);
  CHECK_FALSE(judge({Pred::Closed, "drawer"}, s0, s, t).holds);
  s.fixtures["drawer"] = 0.01;
  CHECK(judge({Pred::Closed, "drawer"}, s0, s, t).holds);
  CHECK_THROWS_WITH(judge({Pred::Open, "cupboard"}, s0, s, t), Contains("no fixture 'cupboard'"));
}

TEST_CASE("a thresholds file with a bad key or value is refused", "[predicates]") {
  const std::string path = lfh::test::scratch_dir() + "/thresholds.yaml";
  std::ofstream(path) << "lifted_height: 0.05\nnear_distanse: 0.1\n";
  CHECK_THROWS_WITH(load_thresholds(path), Contains("unknown key 'near_distanse'"));
  std::ofstream(path) << "on:\n  plate: {radius: -1}\n";
  CHECK_THROWS_WITH(load_thresholds(path), Contains("'on.plate.radius'"));
}

TEST_CASE("shared parts bucket two goals by verb, object and relation", "[grammar]") {
  const auto g = [](const char* s) { return parse(s, kScene); };
  const auto shared = [&](const char* a, const char* b) { return shared_parts(g(a), g(b)).name(); };
  CHECK(shared("push the red cube left", "push the red cube left") == "verb+object+relation");
  CHECK(shared("push the red cube left", "push the bowl left") == "verb+relation");
  CHECK(shared("push the red cube left", "push the red cube right") == "verb+object");
  CHECK(shared("push the red cube left", "push the bowl right") == "verb");
  CHECK(shared("push the red cube left", "pick up the red cube") == "object");
  CHECK(shared("put the red cube in the bowl", "put the blue cube in the bowl") == "verb+relation");
  CHECK(shared("put the red cube on the plate", "move the green cube near the plate") == "relation");
  CHECK(shared("pick up the red cube", "pick up the blue cube") == "verb");  // no relation to share
  CHECK(shared("pick up the red cube", "open the drawer") == "nothing");
  CHECK(shared_parts(g("push the bowl left"), g("push the red cube left")).count() == 2);
}
