// The FR3 through libfranka 0.13 (FCI). Two threads beside the actor's: the 1 kHz control loop
// during an episode (a Cartesian impedance controller holding the grip point at a target that
// moves toward the policy's command no faster than max_speed, orientation held at the episode's
// start), and the gripper's (libfranka's gripper calls block for the whole motion). A reflex or
// a lost connection ends the control loop with libfranka's message, which becomes the episode's
// termination and the arm's fault until recover() (automaticErrorRecovery, no motion). Only
// home() drives the arm home, in joint space, when the person asks; stop() from any thread
// brings that motion to rest in kStopS.
#include "actor/robot/franka_robot.hpp"

#include <franka/exception.h>
#include <franka/gripper.h>
#include <franka/model.h>
#include <franka/robot.h>
#include <spdlog/spdlog.h>

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include "common/error.hpp"

namespace lfh::robot {
namespace {

constexpr double kHomeTolerance = 0.01;  // rad per joint: "at home"
constexpr double kStopS = 0.3;           // a homing motion halted by stop() comes to rest in this long

// The FR3's joint limits (rad), from Franka's datasheet for the Research 3.
const JointLimits kFr3Limits = {{-2.7437, -1.7837, -2.9007, -3.0421, -2.8065, 0.5445, -3.0159},
                                {2.7437, 1.7837, 2.9007, -0.1518, 2.8065, 4.5169, 3.0159}};

class FrankaRobot : public Robot {
 public:
  explicit FrankaRobot(const FrankaOptions& o)
      : o_(o), robot_(connect(o)), model_(robot_.loadModel()), gripper_(o.host) {
    // Contact thresholds well above free motion and well below what hurts: a push on a cube
    // is allowed, a collision with the table or a person triggers the reflex.
    robot_.setCollisionBehavior({{20, 20, 18, 18, 16, 14, 12}}, {{20, 20, 18, 18, 16, 14, 12}},
                                {{20, 20, 18, 18, 16, 14, 12}}, {{20, 20, 18, 18, 16, 14, 12}},
                                {{20, 20, 20, 25, 25, 25}}, {{20, 20, 20, 25, 25, 25}}, {{20, 20, 20, 25, 25, 25}},
                                {{20, 20, 20, 25, 25, 25}});
    // The gripper homes (its fingers move) with the arm's first Move home, never at start.
    gripper_thread_ = std::thread([this] { gripper_loop(); });
  }

  ~FrankaRobot() override {
    stop_control();
    {
      std::lock_guard lock(gripper_mutex_);
      gripper_stopping_ = true;
    }
    gripper_cv_.notify_all();
    gripper_thread_.join();
  }

  std::string name() const override { return "franka"; }
  double control_hz() const override { return o_.control_hz; }
  JointLimits joint_limits() const override { return kFr3Limits; }

  RobotState state() override {
    std::lock_guard lock(state_mutex_);
    RobotState s;
    for (int k = 0; k < 3; ++k) s.ee_position[k] = last_.O_T_EE[12 + k] - o_.base_to_table[k];
    s.joints.assign(last_.q.begin(), last_.q.end());
    s.gripper_width = gripper_width_;
    s.moving_allowed = !halted_;
    return s;
  }

  std::string begin_episode() override {
    if (const std::string f = fault(); !f.empty()) return "the arm has a fault (" + f + "): recover first";
    if (!at_home()) return "the arm is not at its home pose: move it home first";
    stop_control();
    {
      std::lock_guard lock(gripper_mutex_);
      want_closed_ = false;
    }
    gripper_cv_.notify_all();
    halted_ = false;
    try {
      start_control();  // holds the current pose: no motion until the first command
    } catch (const franka::Exception& e) {
      return std::string("franka: cannot start the controller: ") + e.what();
    }
    next_tick_ = std::chrono::steady_clock::now();
    return "";
  }

  std::string command(const Command& c) override {
    if (const std::string f = fault(); !f.empty()) return f;
    if (halted_) return "halted";
    {
      std::lock_guard lock(state_mutex_);
      for (int k = 0; k < 3; ++k) goal_[k] += c.delta[k];
    }
    {
      std::lock_guard lock(gripper_mutex_);
      want_closed_ = c.close_gripper;
    }
    gripper_cv_.notify_all();
    next_tick_ += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / o_.control_hz));
    std::this_thread::sleep_until(next_tick_);
    return fault();
  }

  void hold() override {
    // The impedance controller keeps running, its target where the arm is now.
    std::lock_guard lock(state_mutex_);
    for (int k = 0; k < 3; ++k) goal_[k] = target_[k] = last_.O_T_EE[12 + k];
  }

  void stop() override {
    // A software stop: the controller holds where the arm is now, a homing motion comes to
    // rest. The lab's hardware stop (the FR3's external activation device) stays the one that
    // cuts power.
    halted_ = true;
    hold();
  }

  std::string fault() override {
    std::lock_guard lock(state_mutex_);
    return fault_;
  }

  std::string recover() override {
    stop_control();
    try {
      robot_.automaticErrorRecovery();  // clears the reflex; the brakes stay, nothing moves
    } catch (const franka::Exception& e) {
      return std::string("franka: automaticErrorRecovery failed: ") + e.what();
    }
    std::lock_guard lock(state_mutex_);
    fault_.clear();
    last_ = robot_.readOnce();
    return "";
  }

  std::string home(const std::function<void()>& tick) override {
    if (const std::string f = fault(); !f.empty()) return "the arm has a fault (" + f + "): recover first";
    stop_control();
    halted_ = false;  // the person asked for this motion
    try {
      move_home(tick);
    } catch (const franka::Exception& e) {
      std::lock_guard lock(state_mutex_);
      fault_ = std::string("franka: ") + e.what();  // a reflex while homing: recovered like one in an episode
      spdlog::error("{}", fault_);
      return fault_;
    }
    {
      std::lock_guard lock(state_mutex_);
      last_ = robot_.readOnce();
    }
    if (halted_) return "halted";
    if (!gripper_homed_) {
      std::lock_guard call(gripper_call_mutex_);
      try {
        if (!gripper_.homing()) return "franka " + o_.host + ": the gripper did not home";
      } catch (const franka::Exception& e) {
        return "franka " + o_.host + ": the gripper did not home: " + e.what();
      }
      gripper_homed_ = true;
    }
    return "";
  }

  bool at_home() override {
    std::lock_guard lock(state_mutex_);
    if (control_thread_.joinable() == false) last_ = robot_.readOnce();
    for (int j = 0; j < 7; ++j)
      if (std::abs(last_.q[j] - o_.home[j]) > kHomeTolerance) return false;
    return true;
  }

 private:
  static franka::Robot connect(const FrankaOptions& o) {
    try {
      return franka::Robot(o.host, franka::RealtimeConfig::kEnforce);
    } catch (const franka::Exception& e) {
      throw Error("franka " + o.host + ": cannot connect (FCI enabled in Desk? the realtime kernel?): " + e.what());
    }
  }

  // Joint-space motion to `home` along a cosine profile no faster than ~0.5 rad/s per joint.
  // The profile's clock slows to rest within kStopS once halted_ is set (a stop() from any
  // thread), so a stop never asks the arm for a jump in velocity. `tick` every control period.
  void move_home(const std::function<void()>& tick) {
    const franka::RobotState s0 = robot_.readOnce();
    double longest = 0;
    for (int j = 0; j < 7; ++j) longest = std::max(longest, std::abs(o_.home[j] - s0.q[j]));
    const double T = std::max(1.0, longest / 0.5 * 1.57);
    const double tick_every = 1.0 / o_.control_hz;
    double t = 0, rate = 1, since_tick = 0;
    robot_.control([&](const franka::RobotState&, franka::Duration dt) -> franka::JointPositions {
      const double step = dt.toSec();
      if (halted_) rate = std::max(0.0, rate - step / kStopS);
      t += rate * step;
      since_tick += step;
      if (since_tick >= tick_every) {
        since_tick = 0;
        tick();
      }
      const double a = t >= T ? 1.0 : 0.5 * (1 - std::cos(M_PI * t / T));
      std::array<double, 7> q;
      for (int j = 0; j < 7; ++j) q[j] = s0.q[j] + a * (o_.home[j] - s0.q[j]);
      franka::JointPositions out(q);
      return t >= T || (halted_ && rate == 0) ? franka::MotionFinished(out) : out;
    });
  }

  void start_control() {
    const franka::RobotState s = robot_.readOnce();
    {
      std::lock_guard lock(state_mutex_);
      last_ = s;
      for (int k = 0; k < 3; ++k) goal_[k] = target_[k] = s.O_T_EE[12 + k];
    }
    Eigen::Affine3d t0(Eigen::Matrix4d::Map(s.O_T_EE.data()));
    orientation_ = Eigen::Quaterniond(t0.rotation());
    control_stopping_ = false;
    control_thread_ = std::thread([this] { control_loop(); });
  }

  void stop_control() {
    control_stopping_ = true;
    if (control_thread_.joinable()) control_thread_.join();
  }

  void control_loop() {
    const double kt = o_.translational_stiffness, kr = o_.rotational_stiffness;
    Eigen::Matrix<double, 6, 6> K = Eigen::Matrix<double, 6, 6>::Zero(), D = K;
    K.topLeftCorner(3, 3) = kt * Eigen::Matrix3d::Identity();
    K.bottomRightCorner(3, 3) = kr * Eigen::Matrix3d::Identity();
    D.topLeftCorner(3, 3) = 2 * std::sqrt(kt) * Eigen::Matrix3d::Identity();  // critically damped
    D.bottomRightCorner(3, 3) = 2 * std::sqrt(kr) * Eigen::Matrix3d::Identity();
    try {
      robot_.control([&](const franka::RobotState& s, franka::Duration dt) -> franka::Torques {
        Eigen::Vector3d target;
        {
          std::lock_guard lock(state_mutex_);
          last_ = s;
          // The target walks toward the policy's goal at no more than max_speed.
          const double step = o_.max_speed * dt.toSec();
          for (int k = 0; k < 3; ++k) target_[k] += std::clamp(goal_[k] - target_[k], -step, step);
          target = Eigen::Vector3d(target_[0], target_[1], target_[2]);
        }
        const std::array<double, 42> jac = model_.zeroJacobian(franka::Frame::kEndEffector, s);
        const std::array<double, 7> cor = model_.coriolis(s);
        Eigen::Map<const Eigen::Matrix<double, 6, 7>> J(jac.data());
        Eigen::Map<const Eigen::Matrix<double, 7, 1>> dq(s.dq.data()), coriolis(cor.data());
        const Eigen::Affine3d T(Eigen::Matrix4d::Map(s.O_T_EE.data()));
        Eigen::Quaterniond q(T.rotation());
        Eigen::Matrix<double, 6, 1> error;
        error.head(3) = T.translation() - target;
        if (orientation_.coeffs().dot(q.coeffs()) < 0) q.coeffs() = -q.coeffs();
        const Eigen::Quaterniond e = q.inverse() * orientation_;
        error.tail(3) << e.x(), e.y(), e.z();
        error.tail(3) = -T.rotation() * error.tail(3);
        const Eigen::Matrix<double, 7, 1> tau = J.transpose() * (-K * error - D * (J * dq)) + coriolis;
        std::array<double, 7> out;
        Eigen::Map<Eigen::Matrix<double, 7, 1>>(out.data()) = tau;
        franka::Torques torques(out);
        return control_stopping_ ? franka::MotionFinished(torques) : torques;
      });
    } catch (const franka::Exception& e) {
      std::lock_guard lock(state_mutex_);
      fault_ = std::string("franka: ") + e.what();  // a reflex names its error flags here
      spdlog::error("{}", fault_);
    }
  }

  void gripper_loop() {
    bool closed = false;
    std::unique_lock lock(gripper_mutex_);
    while (!gripper_stopping_) {
      gripper_cv_.wait_for(lock, std::chrono::milliseconds(100));
      if (gripper_stopping_) break;
      const bool want = want_closed_;
      lock.unlock();
      try {
        std::lock_guard call(gripper_call_mutex_);  // one gripper call at a time (home() homes it)
        if (want != closed) {
          // Closed: grasp whatever is between the fingers (any width up to fully open);
          // gripper calls block until the motion ends.
          if (want)
            gripper_.grasp(0.0, o_.gripper_speed, o_.grasp_force, o_.gripper_open, o_.gripper_open);
          else
            gripper_.move(o_.gripper_open, o_.gripper_speed);
          closed = want;
        }
        const double w = gripper_.readOnce().width;
        std::lock_guard s(state_mutex_);
        gripper_width_ = w;
      } catch (const franka::Exception& e) {
        spdlog::warn("franka gripper: {}", e.what());
        closed = want;  // a grasp that found nothing is not retried every period
      }
      lock.lock();
    }
  }

  FrankaOptions o_;
  franka::Robot robot_;
  franka::Model model_;
  franka::Gripper gripper_;
  std::mutex state_mutex_;
  franka::RobotState last_{};
  std::array<double, 3> goal_{}, target_{};  // base frame
  Eigen::Quaterniond orientation_;
  double gripper_width_ = 0;
  std::string fault_;
  std::atomic<bool> halted_{false}, control_stopping_{false};
  std::thread control_thread_;
  std::chrono::steady_clock::time_point next_tick_;
  std::mutex gripper_mutex_, gripper_call_mutex_;
  bool gripper_homed_ = false;
  std::condition_variable gripper_cv_;
  bool want_closed_ = false, gripper_stopping_ = false;
  std::thread gripper_thread_;
};

}  // namespace

bool have_franka() { return true; }

std::unique_ptr<Robot> make_franka_robot(const FrankaOptions& o) {
  try {
    return std::make_unique<FrankaRobot>(o);
  } catch (const franka::Exception& e) {
    throw Error("franka " + o.host + ": " + e.what());
  }
}

}  // namespace lfh::robot
