// One tabletop environment: a spec (scene, image sizes, episode length, controller) and the
// reset/step of one episode toward one goal. A pool of these (lock-stepped by the actor) is
// separate from any one env.
#pragma once

#include <algorithm>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "actor/sim/controller.hpp"
#include "actor/sim/sim.hpp"
#include "tasks/grammar.hpp"
#include "tasks/predicates.hpp"
#include "tasks/scene.hpp"
#include "tasks/suite.hpp"

namespace lfh::actor {

struct EnvSpec {
  std::string camera = "agentview";
  int image_size = 64;           // policy frames, square
  int max_steps = 40;            // control steps per episode
  double settle_s = 0.1;         // physics time after a reset before the first observation
  bool progress_reward = false;  // an episode that fails ends with tasks::progress, not 0
  // false: the goal is judged only when the episode's time is up (a lab episode runs its whole
  // length; nothing in the scene tells the robot it has succeeded).
  bool end_on_success = true;
  sim::ControllerConfig controller;
};

using InitialState = tasks::InitialState;

// The tabletop every env of a process runs: the scene's names, its model (loaded once, const,
// shared by every env) and the grammar's thresholds. The one place that names their files.
struct Tabletop {
  std::shared_ptr<const sim::Model> model;
  tasks::Thresholds thresholds;
  tasks::Scene scene;
};
// `scene`: a name in tasks/scenes (a suite's `scene:`). Throws lfh::Error naming the scene file
// when the model lacks one of its objects or fixtures.
Tabletop load_tabletop(const std::string& scene = "tabletop");

struct Observation {
  std::vector<uint8_t> rgb;        // image_size^2 * 3, top row first
  std::array<float, 4> proprio{};  // grip site x, y, z; gripper opening (m between pads)
  tasks::WorldState world;         // privileged state
  // Privileged too, for the scripted experts: where each fixture's handle is (site
  // "<fixture> handle"; the space between a bar handle and its panel).
  std::map<std::string, std::array<double, 3>> handles;
};

struct StepResult {
  bool done = false;
  float reward = 0.f;  // 1 when the goal holds (the episode then ends); else 0, or with
                       // EnvSpec::progress_reward the goal's progress when the episode ends
  bool success = false;
  std::string termination;  // "success", "timeout", "unstable: ..."
  sim::ActionCheck check;   // what the env did to the action
};

class Env {
 public:
  // Without a scene: the tabletop scene's names (the model must be tabletop.xml's).
  Env(std::shared_ptr<const sim::Model> model, EnvSpec spec, tasks::Thresholds thresholds);
  Env(std::shared_ptr<const sim::Model> model, EnvSpec spec, tasks::Thresholds thresholds, tasks::Scene scene);
  Env(const Tabletop& t, EnvSpec spec) : Env(t.model, std::move(spec), t.thresholds, t.scene) {}

  // The scene's names, in the order the privileged state lists them.
  const std::vector<std::string>& objects() const { return objects_; }
  const std::vector<std::string>& fixtures() const { return fixtures_; }
  tasks::SceneVocabulary vocabulary() const { return {objects_, fixtures_}; }
  const tasks::Scene& scene() const { return scene_; }
  // The tabletop scene's names without an env (no renderer is made).
  static tasks::SceneVocabulary tabletop_vocabulary();
  // Radius of each of the tabletop scene's objects' footprint on the table, m (layout checks).
  static const std::map<std::string, double>& footprints();
  const EnvSpec& spec() const { return spec_; }

  // Starts an episode (max_steps 0: the spec's); throws lfh::Error for an initial state
  // naming unknown things.
  Observation reset(const InitialState& init, const tasks::Goal& goal, int max_steps = 0);
  // One control step with the raw action (kActionDim floats).
  StepResult step(const float* action, Observation* next);

  tasks::WorldState world() const;
  int object_body(size_t k) const;      // body id of objects()[k]
  void render(int size, uint8_t* rgb);  // any size up to the scene's offscreen buffer
  sim::Sim& sim() { return sim_; }
  const sim::Controller& controller() const { return controller_; }
  int steps() const { return steps_; }

 private:
  Observation observe(tasks::WorldState w);  // w: world() of the current state

  std::shared_ptr<const sim::Model> model_;
  tasks::Scene scene_;
  EnvSpec spec_;
  tasks::Thresholds thresholds_;
  sim::Sim sim_;
  sim::Controller controller_;
  std::unique_ptr<sim::Renderer> renderer_;
  std::unique_ptr<sim::Renderer> big_renderer_;
  int camera_;
  std::vector<std::string> objects_, fixtures_;
  std::vector<int> object_bodies_, object_joints_, fixture_joints_, fixture_handles_;
  int pad_left_, pad_right_, finger_left_joint_, grip_site_;
  std::vector<int> gripper_bodies_;  // hand and fingers: contact with any of them is "touching"
  std::set<std::string> touched_;    // objects touched during the last control period
  void add_contacts(std::set<std::string>& out) const;
  bool is_gripper(int body) const {
    return std::find(gripper_bodies_.begin(), gripper_bodies_.end(), body) != gripper_bodies_.end();
  }
  tasks::Goal goal_;
  tasks::WorldState initial_;
  int steps_ = 0;
  int max_steps_ = 0;
  bool warned_action_ = false;
};

}  // namespace lfh::actor
