// The blocks world's suites, made by construction rather than by hand: every goal the grammar
// composes over the scene's small objects, split into a pretraining suite and three disjoint
// held-out suites (validation, claim, final) so that what a held-out goal asks was never
// pretrained while each of its words was, many times.
//
//   Goals of a small object o: pick up o; push o left / right / forward / back; put o on each
//   "on" receptacle; put o in each "in" receptacle; move o near every other small object.
//   Held-out suite s holds two kinds of goal:
//     novel object   every goal of one object no other suite and no pretraining task ever names
//                    (its colour and its shape each belong to pretrained objects): none of its
//                    word pairs (colour-shape, verb-object, object-relation) was pretrained;
//     novel pairing  a verb and relation pretrained with other objects, on a pretrained object
//                    never pretrained with them (the object pushed every way but this one).
//   Pretraining holds every goal of the other objects except the novel pairings.
//
// Layouts: the receptacles at fixed places, the task's objects and distractors on `on_table`
// of the slots (a seeded draw per task), every other small object off the table.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "tasks/grammar.hpp"
#include "tasks/scene.hpp"

namespace lfh::tasks {

struct SplitSpec {
  uint64_t seed = 31;
  int on_table = 4;  // small objects per layout, the task's own included
  // Where the scripted experts work: objects further back (x = -0.08) are dragged toward the base
  // by the arm reaching behind them (lfh-bench experts --why --video-dir showed it).
  std::vector<std::array<double, 2>> slots = {{0.0, -0.13}, {0.0, 0.0}, {0.0, 0.13}, {0.11, -0.065}, {0.11, 0.065}};
  // A near's two objects start on slots of one row (same x) closer than this: the expert's push
  // between them is sideways, the one it does reliably.
  double near_slots = 0.16;
  std::map<std::string, std::array<double, 3>> receptacles = {{"plate", {0.2, 0.22, 0}}, {"bowl", {0.2, -0.22, 0}}};
  std::vector<std::string> on = {"plate"}, in = {"bowl"};  // what "put on" / "put in" may target
  // The held-out suites in order, each with its novel object.
  std::vector<std::pair<std::string, std::string>> held_out = {
      {"validation", "blue block"}, {"claim", "yellow cube"}, {"final", "purple block"}};
  int novel_pairings = 6;  // per held-out suite: 2 pushes, a pick, an on, an in, a near
  int retain = 6;          // pretrained goals in the retention suite
  int min_word_count = 3;  // every word of a held-out goal in at least this many pretraining tasks
  int pretrain_states = 100, held_out_states = 50;
};

struct SplitTask {
  std::string id;
  Goal goal;
  std::string kind;  // "pretrain", "novel object", "novel pairing", "retain"
  std::map<std::string, std::array<double, 3>> layout;
};

struct SplitSuite {
  std::string name;  // "blocks_pretrain", "blocks_validation", ...
  std::string description;
  int initial_states = 0;
  uint64_t seed = 0;
  std::vector<SplitTask> tasks;
};

// The suites of the split: pretrain, each held-out suite, retain. Throws lfh::Error when the
// spec cannot be met (a novel object unknown to the scene, a word of a held-out goal pretrained
// fewer than min_word_count times, too few slots).
std::vector<SplitSuite> make_split(const Scene& scene, const SplitSpec& spec);

// A suite as a tasks/suites file (what load_suite reads back).
std::string suite_yaml(const SplitSuite& s, const std::string& scene);

// The words of a goal's instruction that carry meaning (colour, shape, verb, relation; not
// "the", "up", "on", "in"...), for coverage counts.
std::vector<std::string> content_words(const Goal& g);

// Checks the split's properties on suites as loaded: the held-out goals appear in no pretraining
// task and in no other held-out suite, every content word of a held-out goal in at least
// `min_word_count` pretraining tasks, and every novel object (named by a held-out suite and no
// other suite) in no pretraining task. Returns one line per violation (empty: the split holds).
std::vector<std::string> check_split(const std::vector<Goal>& pretrain, const std::vector<std::vector<Goal>>& held_out,
                                     int min_word_count);

}  // namespace lfh::tasks
