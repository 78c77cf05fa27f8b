// The pretraining suite and its held-out compositions: the base policy must have met every word
// of a held-out instruction and none of the held-out instructions themselves, and both suites
// must be the same scene, or "task perturbation" would be a position perturbation too.
#include <catch2/catch.hpp>

#include <set>
#include <sstream>

#include "tasks/grammar.hpp"
#include "tasks/suite.hpp"

using namespace lfh::tasks;

namespace {
const SceneVocabulary kScene{{"red cube", "green cube", "blue cube", "bowl", "plate", "mug"}, {"drawer"}};

std::set<std::string> words_of(const std::string& instruction) {
  std::set<std::string> out;
  std::istringstream in(normalize(instruction));
  for (std::string w; in >> w;) out.insert(w);
  return out;
}
}  // namespace

TEST_CASE("no held-out composition is pretrained, and every word of one is", "[suites]") {
  const Suite pre = load_suite(suite_path("pretrain"), kScene);
  const Suite held = load_suite(suite_path("heldout_compose"), kScene);
  std::set<std::string> trained, trained_words;
  std::set<Pred> preds;
  std::set<Direction> directions;
  std::set<std::string> objects;
  for (const auto& t : pre.tasks) {
    trained.insert(normalize(t.instruction));
    const auto w = words_of(t.instruction);
    trained_words.insert(w.begin(), w.end());
    preds.insert(t.goal.pred);
    directions.insert(t.goal.direction);
    objects.insert(t.goal.object);
    if (!t.goal.target.empty()) objects.insert(t.goal.target);
  }
  REQUIRE(held.tasks.size() >= 6);
  for (const auto& t : held.tasks) {
    INFO(t.id << ": " << t.instruction);
    CHECK(trained.count(normalize(t.instruction)) == 0);
    for (const auto& w : words_of(t.instruction)) {
      INFO("word '" << w << "'");
      CHECK(trained_words.count(w) == 1);
    }
    // The same goal under another wording would be no held-out composition either.
    for (const auto& p : pre.tasks) CHECK_FALSE(p.goal == t.goal);
  }
  // Broad: every verb and relation the tabletop's suites use, every direction, every cube and
  // container. (The mug stays a distractor in both; the drawer is another scene's fixture.)
  for (Pred p : {Pred::Lifted, Pred::On, Pred::In, Pred::Near, Pred::Pushed}) CHECK(preds.count(p) == 1);
  for (Direction d : {Direction::Left, Direction::Right, Direction::Forward, Direction::Back})
    CHECK(directions.count(d) == 1);
  for (const char* o : {"red cube", "green cube", "blue cube", "bowl", "plate"}) CHECK(objects.count(o) == 1);
}

TEST_CASE("the held-out compositions are posed in the pretraining scene", "[suites]") {
  const Suite pre = load_suite(suite_path("pretrain"), kScene);
  const Suite held = load_suite(suite_path("heldout_compose"), kScene);
  CHECK(held.layout.objects == pre.layout.objects);
  CHECK(held.jitter == pre.jitter);
  CHECK(held.yaw_jitter == pre.yaw_jitter);
  // Other seeds: the held-out initial states are not the pretraining ones.
  CHECK(held.seed != pre.seed);
}

TEST_CASE("an unknown suite is named as one, with the suites there are", "[suites]") {
  CHECK_THROWS_WITH(suite_path("heldout_nosuch"), Catch::Contains("unknown suite 'heldout_nosuch'") &&
                                                      Catch::Contains("heldout_compose") &&
                                                      Catch::Contains("pretrain"));
  CHECK(suite_path("pretrain").find("suites/pretrain.yaml") != std::string::npos);
}
