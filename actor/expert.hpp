// Scripted experts: one waypoint plan per task family, driven through the same controller and
// action space as the policy, from the privileged state. They give SFT its demonstrations and
// show that every task is solvable.
#pragma once

#include <array>

#include "actor/env.hpp"

namespace lfh::actor {

class Expert {
 public:
  // Throws lfh::Error for a goal family it has no plan for, or an object the scene lacks.
  Expert(const tasks::Goal& goal, const tasks::Scene& scene);
  // The next action for the current observation.
  std::array<float, sim::kActionDim> act(const Observation& obs, const sim::ControllerConfig& c);
  int phase() const { return phase_; }

 private:
  tasks::Goal goal_;
  int phase_ = 0;
  int wait_ = 0;
  // A push is planned once, when it starts: where the fingers go down, the direction, how far.
  tasks::Vec3 anchor_{}, push_dir_{};
  tasks::Vec3 start_{};  // a drawer plan: where the fingers go down (anchor_: where they stop)
  double push_travel_ = 0;
  double footprint_ = 0;  // the object's, for where a push starts
  bool anchored_ = false;
};

}  // namespace lfh::actor
