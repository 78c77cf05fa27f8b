// Judging a goal on a state: the one rule the env, the oracle relabeler and evaluation share.
// A predicate is judged on the final state of an episode (with its initial state for the goals
// that speak of motion: Lifted, Pushed). Every threshold comes from one data file
// (tasks/predicates.yaml).
#pragma once

#include <array>
#include <map>
#include <set>
#include <string>

#include "tasks/grammar.hpp"

namespace lfh::tasks {

using Vec3 = std::array<double, 3>;

// What the predicates look at: object positions (body origins, world frame), fixture joint
// positions, and which objects the gripper (hand, fingers, pads) touches.
struct WorldState {
  std::map<std::string, Vec3> objects;
  std::map<std::string, double> fixtures;
  std::set<std::string> touching;
};

struct Receptacle {
  double radius = 0.05;      // horizontal distance from its centre that still counts
  double max_height = 0.06;  // highest the object's centre may sit above the receptacle's origin
};

struct Thresholds {
  double lifted_height = 0.05;    // m above the start
  double near_distance = 0.10;    // m, horizontal
  double pushed_distance = 0.05;  // m along the direction
  double table_tolerance = 0.02;  // m of height change that still counts as "on the table"
  double open_position = 0.08;    // fixture joint, m (drawer) or rad
  double closed_position = 0.02;
  std::map<std::string, Receptacle> on;  // what can be put on (e.g. plate, bowl)
  std::map<std::string, Receptacle> in;  // what can be put in (e.g. bowl, drawer)
};

// Loads and validates the thresholds file; throws config::ConfigError naming the file and key.
Thresholds load_thresholds(const std::string& path);

struct Judgement {
  bool holds = false;
  // Distance to the nearest threshold, in its own unit: positive inside (by how much),
  // negative outside. The oracle's "unsure" band is |margin| < band.
  double margin = 0;
};

// Throws lfh::Error when the goal names something the states do not hold, or a target that
// cannot receive (On/In on something not listed in the thresholds).
Judgement judge(const Goal& g, const WorldState& initial, const WorldState& final, const Thresholds& t);

// A dense reward toward g: 1 when g holds on `final`, else the share of the initial shortfall
// (the margin of g judged on the initial state itself) that `final` has closed, in [0, 1);
// 0 when it got worse or when g held already at the start. Throws as judge does.
double progress(const Goal& g, const WorldState& initial, const WorldState& final, const Thresholds& t);

}  // namespace lfh::tasks
