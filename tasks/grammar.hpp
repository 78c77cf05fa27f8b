// The task grammar: one small language of goals, used by the env's success check, the oracle
// relabeler (describe and score) and evaluation, all judging a goal on the final state.
//
//   Lifted(x)        "pick up the x"            x raised above its start by >= lifted_height
//   On(x, y)         "put the x on the y"       x resting on top of y
//   In(x, y)         "put the x in the y"       x inside y
//   Near(x, y)       "move the x near the y"    x within near_distance of y, both on the table
//   Pushed(x, dir)   "push the x left"          x slid >= pushed_distance along dir, still on the table
//   Open(f)          "open the drawer"          fixture joint >= open_position
//   Closed(f)        "close the drawer"         fixture joint <= closed_position
#pragma once

#include <string>
#include <vector>

namespace lfh::tasks {

enum class Pred { Lifted, On, In, Near, Pushed, Open, Closed };
enum class Direction { None, Left, Right, Forward, Back };  // robot frame: left = +y, forward = +x

struct Goal {
  Pred pred = Pred::Lifted;
  std::string object;  // x, or the fixture for Open/Closed
  std::string target;  // y for On/In/Near
  Direction direction = Direction::None;
  bool operator==(const Goal&) const = default;
};

const char* to_string(Pred p);
const char* to_string(Direction d);

// The names a scene offers: movable objects and articulated fixtures.
struct SceneVocabulary {
  std::vector<std::string> objects;   // e.g. "red cube", "bowl"
  std::vector<std::string> fixtures;  // e.g. "drawer"
};

// Parses an instruction (case and punctuation ignored). Throws lfh::Error naming the first
// unknown word and its position, an object not in the scene, or a sentence that fits no template.
Goal parse(const std::string& instruction, const SceneVocabulary& scene);

// The canonical instruction for a goal (parse(describe(g)) == g).
std::string describe(const Goal& g);
// Another wording of the same goal where the grammar has one (parse(paraphrase(g)) == g); the
// rephrase-only ablation's g'. Open and Closed have a single wording.
std::string paraphrase(const Goal& g);

// What two goals have in common, part by part: the verb (the predicate), the object, and the
// relation — a push's direction, or the target of On / In / Near (two goals without one, such
// as two lifts, share no relation). How transfer between goals is bucketed.
struct SharedParts {
  bool verb = false, object = false, relation = false;
  int count() const { return int(verb) + int(object) + int(relation); }
  // "verb+object+relation" (the same goal), "verb+relation", ..., "nothing".
  std::string name() const;
  bool operator==(const SharedParts&) const = default;
};
SharedParts shared_parts(const Goal& a, const Goal& b);

// Lower case, punctuation removed, single spaces: how instructions are compared.
std::string normalize(const std::string& text);

// Every word the grammar can produce for this scene, sorted (the policy's vocabulary).
std::vector<std::string> vocabulary(const SceneVocabulary& scene);

}  // namespace lfh::tasks
