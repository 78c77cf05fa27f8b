// The blocks world's split: the committed suites are what the construction makes, and what it
// promises holds on them as loaded — no held-out goal pretrained or shared between held-out
// suites, every word of a held-out goal pretrained, a novel object never seen in pretraining
// (not even as a distractor), a novel pairing's verb and relation pretrained on other objects.
#include <catch2/catch.hpp>

#include <fstream>
#include <set>
#include <sstream>

#include "common/error.hpp"
#include "tasks/scene.hpp"
#include "tasks/split.hpp"
#include "tasks/suite.hpp"

using namespace lfh::tasks;

namespace {

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<Goal> goals(const Suite& s) {
  std::vector<Goal> g;
  for (const auto& t : s.tasks) g.push_back(t.goal);
  return g;
}

const char* kHeldOut[] = {"blocks_validation", "blocks_claim", "blocks_final"};

}  // namespace

TEST_CASE("the committed blocks suites are the split's construction", "[split]") {
  const auto suites = make_split(load_scene("blocks"), SplitSpec{});
  REQUIRE(suites.size() == 5);
  for (const auto& s : suites) {
    INFO(s.name);
    CHECK(suite_yaml(s, "blocks") == read(suite_path(s.name)));  // lfh-suite split --out tasks/suites
  }
}

TEST_CASE("the blocks split holds on the suites as loaded", "[split]") {
  const Suite pre = load_suite(suite_path("blocks_pretrain"));
  CHECK(pre.scene == "blocks");
  CHECK(pre.tasks.size() >= 70);
  std::vector<std::vector<Goal>> held;
  for (const char* name : kHeldOut) held.push_back(goals(load_suite(suite_path(name))));
  CHECK(check_split(goals(pre), held, 3).empty());

  std::set<std::string> pre_objects;  // every object any pretraining layout puts on the table
  std::set<std::pair<Pred, std::string>> verb_object;
  std::set<std::pair<Pred, std::string>> verb_relation;
  for (const auto& t : pre.tasks) {
    REQUIRE(t.layout);
    for (const auto& [o, p] : t.layout->objects) pre_objects.insert(o);
    verb_object.insert({t.goal.pred, t.goal.object});
    verb_relation.insert({t.goal.pred, t.goal.target + to_string(t.goal.direction)});
  }
  for (const char* name : kHeldOut) {
    const Suite s = load_suite(suite_path(name));
    std::set<std::string> novel;
    for (const auto& t : s.tasks)
      if (!pre_objects.count(t.goal.object)) novel.insert(t.goal.object);
    INFO(name);
    CHECK(novel.size() == 1);  // one novel object per held-out suite, never on a pretraining table
    for (const auto& t : s.tasks) {
      INFO(t.id);
      if (novel.count(t.goal.object)) continue;
      // A novel pairing: the object pretrained with other verbs, the verb and relation with other
      // objects, never the two together.
      CHECK(verb_relation.count({t.goal.pred, t.goal.target + to_string(t.goal.direction)}) == 1);
      bool object_pretrained = false;
      for (const auto& [p, o] : verb_object) object_pretrained = object_pretrained || o == t.goal.object;
      CHECK(object_pretrained);
      if (t.goal.pred != Pred::Pushed && t.goal.pred != Pred::Near)
        CHECK(verb_object.count({t.goal.pred, t.goal.object}) == 0);
    }
  }
}

TEST_CASE("check_split names what breaks a split", "[split]") {
  const Goal pick_red{Pred::Lifted, "red cube"};
  const Goal push_red{Pred::Pushed, "red cube", "", Direction::Left};
  const Goal push_green{Pred::Pushed, "green cube", "", Direction::Left};
  const Goal pick_blue{Pred::Lifted, "blue cube"};
  const std::vector<Goal> pre = {pick_red, push_red, push_green, {Pred::Lifted, "green cube"}};

  CHECK(check_split(pre, {{{Pred::Lifted, "green cube"}}}, 1).front() ==
        "held-out suite 0: 'pick up the green cube' is a pretraining task");
  const auto shared = check_split(
      pre, {{{Pred::Pushed, "green cube", "", Direction::Right}}, {{Pred::Pushed, "green cube", "", Direction::Right}}},
      0);
  REQUIRE_FALSE(shared.empty());
  CHECK(shared.front() == "held-out suite 0: 'push the green cube right' is also in held-out suite 1");
  // "right" is pretrained nowhere.
  const auto words = check_split(pre, {{{Pred::Pushed, "green cube", "", Direction::Right}}}, 1);
  REQUIRE(words.size() == 1);
  CHECK(words.front() ==
        "held-out suite 0: 'push the green cube right': 'right' is in 0 pretraining tasks, fewer than 1");
  const auto novel = check_split(pre, {{pick_blue}, {{Pred::Pushed, "blue cube", "", Direction::Left}}}, 0);
  REQUIRE_FALSE(novel.empty());
  CHECK(novel.back() == "novel object 'blue cube' is named by more than one held-out suite");
  CHECK(check_split(pre, {{pick_blue}}, 0).empty());
}

TEST_CASE("a split the scene cannot make is refused, naming why", "[split]") {
  SplitSpec spec;
  spec.held_out[1].second = "teapot";
  CHECK_THROWS_WITH(make_split(load_scene("blocks"), spec),
                    Catch::Contains("novel object 'teapot' of suite claim is not a small object of scene blocks"));
  spec = SplitSpec{};
  spec.held_out[1].second = spec.held_out[0].second;
  CHECK_THROWS_WITH(make_split(load_scene("blocks"), spec), Catch::Contains("is the novel object of two suites"));
  spec = SplitSpec{};
  spec.min_word_count = 1000;
  CHECK_THROWS_WITH(make_split(load_scene("blocks"), spec), Catch::Contains("fewer than 1000"));
}

TEST_CASE("scenes are data: names in order, footprints, unknown scenes listed", "[scene]") {
  const Scene t = load_scene("tabletop");
  CHECK(t.model == "tabletop.xml");
  CHECK(t.objects == std::vector<std::string>{"red cube", "green cube", "blue cube", "bowl", "plate", "mug"});
  CHECK(t.fixtures == std::vector<std::string>{"drawer"});
  CHECK(t.footprint("bowl") == Approx(0.081));
  CHECK_THROWS_WITH(t.footprint("teapot"), Catch::Contains("scene 'tabletop': no object 'teapot'"));
  CHECK(load_scene("blocks").objects.size() == 12);
  CHECK_THROWS_WITH(load_scene("kitchen"),
                    Catch::Contains("unknown scene 'kitchen'") && Catch::Contains("blocks, tabletop"));
  CHECK(suite_scene(suite_path("pretrain")) == "tabletop");
  CHECK(suite_scene(suite_path("blocks_claim")) == "blocks");
  // A blocks suite read with the tabletop's names stops at the first object it lacks.
  CHECK_THROWS_WITH(load_suite(suite_path("blocks_claim"), t.vocabulary()),
                    Catch::Contains("blocks_claim.yaml") && Catch::Contains("not a"));
}

TEST_CASE("a task's own layout replaces the suite's, and is checked like it", "[suite]") {
  const std::string path = "/tmp/lfh_test_split_suite.yaml";
  {
    std::ofstream f(path);
    f << "suite: s\nscene: blocks\nlayout: {plate: [0.2, 0.2, 0]}\ntasks:\n"
         "  a: {instruction: pick up the red cube, layout: {red cube: [0, 0, 0], bowl: [0.2, -0.2, 0]}}\n"
         "  b: {instruction: pick up the red block}\n";
  }
  const Suite s = load_suite(path);
  REQUIRE(s.tasks[0].layout);
  CHECK(s.initial_state(s.tasks[0], 0).objects.count("plate") == 0);
  CHECK(s.initial_state(s.tasks[0], 0).objects.count("bowl") == 1);
  CHECK_FALSE(s.tasks[1].layout);
  CHECK(s.initial_state(s.tasks[1], 0).objects.count("plate") == 1);
  CHECK_NOTHROW(check_layout(s, load_scene("blocks").footprints));
  {
    std::ofstream f(path);
    f << "suite: s\nscene: blocks\ntasks:\n"
         "  a: {instruction: pick up the red cube, layout: {red cube: [0, 0, 0], green cube: [0.03, 0, 0]}}\n";
  }
  CHECK_THROWS_WITH(check_layout(load_suite(path), load_scene("blocks").footprints),
                    Catch::Contains("'tasks.a.layout': the green cube and the red cube are"));
  {
    std::ofstream f(path);
    f << "suite: s\nscene: blocks\ntasks:\n  a: {instruction: pick up the red cube, layout: {teapot: [0, 0, 0]}}\n";
  }
  CHECK_THROWS_WITH(load_suite(path), Catch::Contains("'tasks.a.layout.teapot': not an object of the scene"));
}
