#include "relabeler/oracle.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "common/error.hpp"
#include "relabeler/rules.hpp"
#include "tasks/privileged.hpp"

namespace lfh::relabeler {
namespace {

using tasks::Direction;
using tasks::Goal;
using tasks::Pred;

std::string where(const TrajectoryGroup& g, size_t i) {
  return "group " + g.group_id + " trajectory " + std::to_string(i);
}

tasks::WorldState initial_world(const TrajectoryGroup& g, size_t i) {
  const auto& t = g.trajectories.at(i);
  if (t.steps.empty()) throw Error(where(g, i) + ": no steps");
  return tasks::world_from(t.steps.front().state, g.scene_objects, g.fixture_joints, where(g, i) + " step 0");
}

tasks::WorldState final_world(const TrajectoryGroup& g, size_t i) {
  return tasks::world_from(g.trajectories.at(i).final_state, g.scene_objects, g.fixture_joints,
                           where(g, i) + " final state");
}

std::set<std::string> touched(const TrajectoryGroup& g, size_t i) {
  std::set<std::string> out;
  const auto& t = g.trajectories.at(i);
  const auto add = [&](const PrivilegedState& p) {
    for (size_t k = 0; k < p.touching.size() && k < g.scene_objects.size(); ++k)
      if (p.touching[k]) out.insert(g.scene_objects[k]);
  };
  for (const auto& s : t.steps) add(s.state);
  add(t.final_state);
  return out;
}

int salience(Pred p) {
  switch (p) {
    case Pred::In:
      return 6;
    case Pred::On:
      return 5;
    case Pred::Open:
    case Pred::Closed:
      return 4;
    case Pred::Lifted:
      return 3;
    case Pred::Pushed:
      return 2;
    case Pred::Near:
      return 1;
    default:
      return 0;
  }
}

// Goals on the objects the gripper touched, and on every fixture: the contact flags cover objects
// only, but nothing in the scene moves a drawer except the arm (or what it pushes), so a drawer
// that changed state is the robot's doing.
std::vector<Goal> candidate_goals(const TrajectoryGroup& g, const std::set<std::string>& objects,
                                  const tasks::Thresholds& t) {
  std::vector<Goal> out;
  for (const auto& f : g.fixture_joints)
    for (auto p : {Pred::Open, Pred::Closed}) out.push_back({p, f, "", Direction::None});
  for (const auto& x : objects) {
    out.push_back({Pred::Lifted, x, "", Direction::None});
    for (auto d : {Direction::Left, Direction::Right, Direction::Forward, Direction::Back})
      out.push_back({Pred::Pushed, x, "", d});
    for (const auto& y : g.scene_objects) {
      if (y == x) continue;
      if (t.on.count(y)) out.push_back({Pred::On, x, y, Direction::None});
      if (t.in.count(y)) out.push_back({Pred::In, x, y, Direction::None});
      out.push_back({Pred::Near, x, y, Direction::None});
    }
  }
  return out;
}

}  // namespace

std::vector<Goal> achieved_goals(const TrajectoryGroup& g, size_t i, const tasks::Thresholds& t) {
  const auto w0 = initial_world(g, i), w1 = final_world(g, i);
  std::vector<std::pair<Goal, double>> held;
  for (const Goal& goal : candidate_goals(g, touched(g, i), t)) {
    const auto j = tasks::judge(goal, w0, w1, t);
    if (!j.holds) continue;
    // A relation or fixture state that already held at the start (cubes placed near each other, a
    // drawer left open) is no achievement.
    if (goal.pred == Pred::On || goal.pred == Pred::In || goal.pred == Pred::Near || goal.pred == Pred::Open ||
        goal.pred == Pred::Closed)
      if (tasks::judge(goal, w0, w0, t).holds) continue;
    held.emplace_back(goal, j.margin);
  }
  std::stable_sort(held.begin(), held.end(), [](const auto& a, const auto& b) {
    if (salience(a.first.pred) != salience(b.first.pred)) return salience(a.first.pred) > salience(b.first.pred);
    return a.second > b.second;
  });
  std::vector<Goal> out;
  for (auto& h : held) out.push_back(h.first);
  return out;
}

OracleBackend::OracleBackend(tasks::Thresholds thresholds, OracleConfig config, uint64_t seed, PromptParts parts)
    : thresholds_(std::move(thresholds)), config_(config), seed_(seed), parts_(parts) {}

// Without the Nothing option a VLM still names something: a goal of the scene drawn at random
// (seeded by the group), which the anchor did not achieve.
Proposal OracleBackend::guess(const TrajectoryGroup& g, const std::string& why) {
  const std::set<std::string> every(g.scene_objects.begin(), g.scene_objects.end());
  const auto all = candidate_goals(g, every, thresholds_);
  Proposal p;
  if (all.empty()) {
    p.kind = Proposal::Kind::Nothing;
    p.reasoning = why + "; the scene has no goal to guess";
    return p;
  }
  std::mt19937_64 rng(group_seed(seed_, g.group_id, "3"));  // "3": the forced guess
  p.kind = Proposal::Kind::Instruction;
  p.instruction = tasks::describe(all[rng() % all.size()]);
  p.reasoning = why + "; no Nothing option: a guess";
  return p;
}

Proposal OracleBackend::propose(const TrajectoryGroup& g, int anchor) {
  Proposal p;
  const auto contact = touched(g, static_cast<size_t>(anchor));
  const auto goals = achieved_goals(g, static_cast<size_t>(anchor), thresholds_);
  if (contact.empty() && goals.empty()) {
    if (!parts_.nothing) return guess(g, "the gripper never touched an object");
    p.kind = Proposal::Kind::Nothing;
    p.reasoning = "the gripper never touched an object and no fixture changed state";
    return p;
  }
  std::string touched_list;
  for (const auto& c : contact) touched_list += (touched_list.empty() ? "" : ", ") + c;
  if (touched_list.empty()) touched_list = "no object";
  std::mt19937_64 rng(group_seed(seed_, g.group_id, "1"));  // "1": description noise
  if (config_.wrong_rate > 0 && std::uniform_real_distribution<double>(0, 1)(rng) < config_.wrong_rate) {
    const auto all = candidate_goals(g, contact, thresholds_);
    const Goal wrong = all[rng() % all.size()];
    p.kind = Proposal::Kind::Instruction;
    p.instruction = tasks::describe(wrong);
    p.reasoning = "touched " + touched_list + "; (emulated hallucination)";
    return p;
  }
  if (goals.empty()) {
    if (!parts_.nothing) return guess(g, "touched " + touched_list + " but achieved nothing nameable");
    p.kind = Proposal::Kind::Nothing;
    p.reasoning = "touched " + touched_list + " but achieved nothing the task grammar can name";
    return p;
  }
  p.kind = Proposal::Kind::Instruction;
  p.instruction = tasks::describe(goals.front());
  p.reasoning = "touched " + touched_list + "; achieved " + std::to_string(goals.size()) +
                " nameable goal(s), the most salient: " + p.instruction;
  return p;
}

Scores OracleBackend::score(const TrajectoryGroup& g, const std::string& instruction) {
  Scores s;
  Goal goal;
  try {
    goal = tasks::parse(instruction, {g.scene_objects, g.fixture_joints});
  } catch (const Error& e) {
    s.failed = true;
    s.error = std::string("the oracle cannot judge '") + instruction + "': " + e.what();
    return s;
  }
  std::mt19937_64 rng(group_seed(seed_, g.group_id, "2"));  // "2": reward noise
  std::uniform_real_distribution<double> u(0, 1);
  for (size_t i = 0; i < g.trajectories.size(); ++i) {
    const auto j = tasks::judge(goal, initial_world(g, i), final_world(g, i), thresholds_);
    float r = j.holds ? 1.f : 0.f;
    if (parts_.unsure && config_.unsure_band > 0 && std::abs(j.margin) < config_.unsure_band) r = 0.5f;
    if (r != 0.5f && config_.flip_rate > 0 && u(rng) < config_.flip_rate) r = 1.f - r;
    if (r != 0.5f && config_.error_scale > 0 && u(rng) < judge_error(j.margin, config_.error_scale)) r = 1.f - r;
    s.rewards.push_back(r);
    ++s.queries;
  }
  return s;
}

double judge_error(double margin, double scale) { return scale > 0 ? 0.5 * std::exp(-std::abs(margin) / scale) : 0.0; }

Proposal OracleBackend::rephrase(const TrajectoryGroup& g) { return grammar_rephrase(g); }

}  // namespace lfh::relabeler
