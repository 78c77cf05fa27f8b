// Task suites: data files (tasks/suites/*.yaml) listing tasks by instruction, a base
// layout with seeded jitter, and how many initial states each task has. Every instruction is
// parsed at load, so an unknown word or an object the scene lacks stops the load, naming the
// file and the task.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tasks/grammar.hpp"

namespace lfh::tasks {

// Where things start: the movable objects' (x, y, yaw) and the fixtures' joint positions.
struct InitialState {
  std::map<std::string, std::array<double, 3>> objects;  // name -> x, y, yaw (rad)
  std::map<std::string, double> fixtures;
  // Where the grip site starts (m, world frame) and whether the fingers start closed. Unset:
  // the arm's home posture with the fingers open.
  std::optional<std::array<double, 3>> gripper;
  bool gripper_closed = false;
};

struct Task {
  std::string id;
  std::string instruction;
  Goal goal;
  int max_steps = 0;
  // The task's own objects and where they start, when the suite's layout is not the one (a
  // blocks suite places each task's objects and a few others; the rest stay off the table).
  std::optional<InitialState> layout;
};

struct Suite {
  std::string name;
  std::string file;
  std::string scene = "tabletop";  // tasks/scenes/<scene>.yaml
  int max_steps = 40;
  int initial_states = 20;  // per task
  uint64_t seed = 0;
  double jitter = 0.03;     // +- m on x and y, per object
  double yaw_jitter = 0.3;  // +- rad
  InitialState layout;
  std::vector<Task> tasks;

  // The k-th initial state of a task: its layout (the task's own, else the suite's) with jitter
  // drawn from hash(seed, task id, k), so it is the same whatever else the suite holds.
  InitialState initial_state(const Task& task, int k) const;
  const InitialState& layout_of(const Task& task) const { return task.layout ? *task.layout : layout; }
};

// Loads a suite in the scene it names (its `scene:` key, tabletop by default).
Suite load_suite(const std::string& path);
// Loads a suite parsing its instructions against `scene`'s names (tests with a scene of their own).
Suite load_suite(const std::string& path, const SceneVocabulary& scene);

// A suite argument: an existing YAML path, or the name of one in tasks/suites. Throws
// config::ConfigError naming the known suites for anything else.
std::string suite_path(const std::string& name_or_path);

// Refuses a layout (the suite's and every task's own) whose jittered initial states could put two
// objects' footprints (radius by object name) into each other: such a start launches objects
// off the table.
void check_layout(const Suite& suite, const std::map<std::string, double>& footprints);

}  // namespace lfh::tasks
