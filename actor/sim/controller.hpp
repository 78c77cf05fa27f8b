// The operational-space controller: an action (delta end-effector position + gripper command)
// held for one control period, turned into joint position targets by damped least-squares IK
// that keeps the gripper pointing down and the arm near its home posture, inside the FR3's
// joint limits.
#pragma once

#include <functional>

#include <array>
#include <string>

#include "actor/sim/sim.hpp"

namespace lfh::sim {

struct ControllerConfig {
  double control_hz = 10;   // actions per simulated second
  double max_delta = 0.03;  // m per control step at |action| = 1
  int ik_every = 10;        // physics steps between IK updates
  double ik_damping = 0.05;
  std::array<double, 3> workspace_min = {-0.35, -0.40, 0.01};  // grip site bounds, m
  std::array<double, 3> workspace_max = {0.35, 0.40, 0.50};
};

// What check_action() did to an action.
struct ActionCheck {
  bool refused = false;  // non-finite: replaced by "hold still, keep the gripper as it is"
  bool clipped = false;  // some component outside [-1, 1]
};

inline constexpr int kActionDim = 4;  // dx, dy, dz, gripper (> 0 open, <= 0 close)

class Controller {
 public:
  Controller(const Model& model, ControllerConfig config);
  // Takes the current grip pose as the target; call after every reset of the sim.
  void reset(const Sim& sim);
  // Puts the arm, kinematically (no dynamics, no time passing), where the grip site is at `p`
  // with the gripper pointing down, fingers open or closed; then takes that pose as the target.
  // Returns the grip site's remaining distance from `p` (m): the caller decides what is close
  // enough. A start pose for suites that do not begin at home; objects in the way are not checked.
  double place(Sim& sim, const std::array<double, 3>& p, bool open);
  // Clips or refuses an action by rule; `out` receives what will be applied.
  ActionCheck check_action(const float* action, float* out) const;
  // Applies a checked action for one control period; false when the simulation went unstable.
  // `between` (optional) runs after each chunk of physics steps (every ik_every steps), e.g. to
  // see contacts that come and go within the control period.
  bool apply(Sim& sim, const float* action, const std::function<void()>& between = {});

  int substeps() const { return substeps_; }
  const std::array<double, 3>& target() const { return target_; }
  bool gripper_open() const { return gripper_open_; }

 private:
  void update_ik(Sim& sim);

  const mjModel* m_;
  ControllerConfig config_;
  int substeps_;
  int site_;
  int arm_qpos_[7], arm_dof_[7];
  int finger_qpos_[2];  // left, right
  double q_home_[7];
  std::array<double, 3> target_{};
  double target_rot_[9] = {};
  bool gripper_open_ = true;
};

}  // namespace lfh::sim
