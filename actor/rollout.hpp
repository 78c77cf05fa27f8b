// One group's rollouts: K envs reset to the same initial state and goal, stepped in lock-step
// (one batched decision per step for all envs still running), recorded as a TrajectoryGroup.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "actor/env.hpp"
#include "tasks/suite.hpp"
#include "common/messages.hpp"

namespace lfh::actor {

// One decision for every env still running: env_ids[b] is the env of obs[b]; step 0 starts
// an episode.
struct PolicyInput {
  const std::vector<int>& env_ids;
  const std::vector<const Observation*>& obs;
  const tasks::Goal& goal;
  const tasks::Scene& scene;  // the envs' scene (objects' footprints for the scripted experts)
  int step;
  // A policy may fill this (one action per obs) to execute something other than the action it
  // records: the scripted experts' noise injection records the expert's action (the label)
  // while the env executes a perturbed one, so the demonstrations show how to recover.
  std::vector<std::array<float, sim::kActionDim>>* executed = nullptr;
};
// Fills actions[b] (kActionDim floats) and the log-prob of each action under the distribution
// it was sampled from.
using BatchPolicy = std::function<void(const PolicyInput& in, std::vector<std::array<float, sim::kActionDim>>& actions,
                                       std::vector<float>& logprobs)>;

struct RolloutOptions {
  int relabel_size = 128;  // relabeler frames, square
  // Control steps between relabeler frames (10 Hz -> 2 fps), the last frame always added; 0: no
  // relabeler frames at all (evaluation: nobody relabels EVAL groups).
  int relabel_every = 5;
  int jpeg_quality = 90;
};

class EnvPool {
 public:
  // Without a tabletop: the tabletop scene (the model must be tabletop.xml's).
  EnvPool(std::shared_ptr<const sim::Model> model, const EnvSpec& spec, const tasks::Thresholds& thresholds, int k);
  EnvPool(const Tabletop& tabletop, const EnvSpec& spec, int k);
  int size() const { return static_cast<int>(envs_.size()); }
  Env& env(int i) { return *envs_[i]; }

  // Runs the K episodes of one group and fills `group.trajectories` (and the scene names).
  void rollout(const tasks::Task& task, const InitialState& init, const BatchPolicy& policy,
               const RolloutOptions& options, TrajectoryGroup& group);

 private:
  std::vector<std::unique_ptr<Env>> envs_;
};

// The privileged state of `env` at world state `w` (object poses, fixture joints, contacts): what
// a simulated group carries for the oracle relabeler.
PrivilegedState privileged_state(Env& env, const tasks::WorldState& w);

// The scripted expert of the goal as a BatchPolicy (one expert per env; log-prob 0). With
// noise > 0 the env executes the expert's motion plus Gaussian noise of that std (gripper
// unperturbed) while the expert's own action is recorded (DART-style demonstrations).
BatchPolicy expert_policy(int k, const sim::ControllerConfig& controller, double noise = 0, uint64_t seed = 0);

}  // namespace lfh::actor
