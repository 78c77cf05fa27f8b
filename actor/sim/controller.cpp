#include "actor/sim/controller.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace lfh::sim {
namespace {
constexpr double kGripperOpen = 0.04, kGripperClosed = 0.0;
constexpr double kMaxJointStep = 0.15;  // rad per IK update: bounds what one update can ask
}  // namespace

Controller::Controller(const Model& model, ControllerConfig config) : m_(model.get()), config_(config) {
  const double period = 1.0 / config_.control_hz;
  substeps_ = static_cast<int>(std::lround(period / m_->opt.timestep));
  if (substeps_ < 1)
    throw Error("controller: control_hz " + std::to_string(config_.control_hz) + " is above the physics rate");
  site_ = mj_name2id(m_, mjOBJ_SITE, "grip");
  if (site_ < 0) throw Error("controller: the model has no 'grip' site");
  finger_qpos_[0] = m_->jnt_qposadr[model.joint("finger_left")];
  finger_qpos_[1] = m_->jnt_qposadr[model.joint("finger_right")];
  const int home = model.key("home");
  for (int j = 0; j < 7; ++j) {
    const int id = model.joint("joint" + std::to_string(j + 1));
    arm_qpos_[j] = m_->jnt_qposadr[id];
    arm_dof_[j] = m_->jnt_dofadr[id];
    q_home_[j] = m_->key_qpos[home * m_->nq + arm_qpos_[j]];
  }
}

void Controller::reset(const Sim& sim) {
  const mjData* d = sim.data();
  for (int k = 0; k < 3; ++k) target_[k] = d->site_xpos[3 * site_ + k];
  std::copy(d->site_xmat + 9 * site_, d->site_xmat + 9 * site_ + 9, target_rot_);
  gripper_open_ = d->ctrl[7] > 0.5 * kGripperOpen;
}

double Controller::place(Sim& sim, const std::array<double, 3>& p, bool open) {
  constexpr int kIterations = 400;  // damped IK steps of at most kMaxJointStep each
  mjData* d = sim.data();
  reset(sim);
  target_ = p;
  const double* site = d->site_xpos + 3 * site_;
  auto error = [&] { return std::hypot(std::hypot(p[0] - site[0], p[1] - site[1]), p[2] - site[2]); };
  for (int it = 0; it < kIterations && error() > 1e-4; ++it) {
    update_ik(sim);  // writes the joint targets into ctrl: take them as the pose
    for (int j = 0; j < 7; ++j) d->qpos[arm_qpos_[j]] = d->ctrl[j];
    mj_forward(m_, d);
  }
  const double opening = open ? kGripperOpen : kGripperClosed;
  d->qpos[finger_qpos_[0]] = d->qpos[finger_qpos_[1]] = opening;
  d->ctrl[7] = opening;
  for (int j = 0; j < 7; ++j) d->ctrl[j] = d->qpos[arm_qpos_[j]];
  mju_zero(d->qvel, m_->nv);
  mj_forward(m_, d);
  reset(sim);
  return error();
}

ActionCheck Controller::check_action(const float* a, float* out) const {
  ActionCheck c;
  for (int k = 0; k < kActionDim; ++k)
    if (!std::isfinite(a[k])) c.refused = true;
  if (c.refused) {
    out[0] = out[1] = out[2] = 0.f;
    out[3] = gripper_open_ ? 1.f : -1.f;
    return c;
  }
  for (int k = 0; k < kActionDim; ++k) {
    out[k] = std::clamp(a[k], -1.f, 1.f);
    if (out[k] != a[k]) c.clipped = true;
  }
  return c;
}

bool Controller::apply(Sim& sim, const float* a, const std::function<void()>& between) {
  // The goal is relative to where the gripper is, not to the last goal: a target that ran
  // ahead of a lagging arm would wind up (as in robosuite's delta OSC).
  const double* site = sim.data()->site_xpos + 3 * site_;
  for (int k = 0; k < 3; ++k)
    target_[k] = std::clamp(site[k] + config_.max_delta * a[k], config_.workspace_min[k], config_.workspace_max[k]);
  gripper_open_ = a[3] > 0;
  sim.data()->ctrl[7] = gripper_open_ ? kGripperOpen : kGripperClosed;
  for (int done = 0; done < substeps_; done += config_.ik_every) {
    update_ik(sim);
    if (!sim.step(std::min(config_.ik_every, substeps_ - done))) return false;
    if (between) between();
  }
  return true;
}

void Controller::update_ik(Sim& sim) {
  mjData* d = sim.data();
  const int nv = m_->nv;
  // Gravity and Coriolis compensation, as the FR3's own controller does: the position servos
  // then track without sag (MuJoCo 2.2 has no gravcomp attribute).
  for (int j = 0; j < 7; ++j) d->qfrc_applied[arm_dof_[j]] = d->qfrc_bias[arm_dof_[j]];
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jp(3, nv), jr(3, nv);
  mj_jacSite(m_, d, jp.data(), jr.data(), site_);
  Eigen::Matrix<double, 6, 7> J;
  for (int j = 0; j < 7; ++j) {
    J.block<3, 1>(0, j) = jp.col(arm_dof_[j]);
    J.block<3, 1>(3, j) = jr.col(arm_dof_[j]);
  }
  Eigen::Matrix<double, 6, 1> e;
  for (int k = 0; k < 3; ++k) e[k] = target_[k] - d->site_xpos[3 * site_ + k];
  // Orientation error: half the sum of cross products of current and desired axes.
  const double* R = d->site_xmat + 9 * site_;
  Eigen::Vector3d er = Eigen::Vector3d::Zero();
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector3d rc(R[c], R[3 + c], R[6 + c]), rd(target_rot_[c], target_rot_[3 + c], target_rot_[6 + c]);
    er += 0.5 * rc.cross(rd);
  }
  e.tail<3>() = er;
  const double lambda2 = config_.ik_damping * config_.ik_damping;
  const Eigen::Matrix<double, 7, 6> Jpinv =
      J.transpose() * (J * J.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity()).inverse();
  Eigen::Matrix<double, 7, 1> q, home;
  for (int j = 0; j < 7; ++j) {
    q[j] = d->qpos[arm_qpos_[j]];
    home[j] = q_home_[j];
  }
  Eigen::Matrix<double, 7, 1> dq =
      Jpinv * e + (Eigen::Matrix<double, 7, 7>::Identity() - Jpinv * J) * (0.2 * (home - q));
  const double biggest = dq.cwiseAbs().maxCoeff();
  if (biggest > kMaxJointStep) dq *= kMaxJointStep / biggest;
  for (int j = 0; j < 7; ++j) {
    const int id = m_->dof_jntid[arm_dof_[j]];
    const double lo = m_->jnt_range[2 * id] + 0.01, hi = m_->jnt_range[2 * id + 1] - 0.01;
    d->ctrl[j] = std::clamp(q[j] + dq[j], lo, hi);
  }
}

}  // namespace lfh::sim
