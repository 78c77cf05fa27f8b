// The `sim` robot: the MuJoCo tabletop behind the Robot interface, paced to the wall clock at
// the control rate, with simulated wrist and third-person cameras. It models the real arm's
// motion rules (robot.hpp) so tests can assert them: commands move it only inside an episode,
// stop() holds it until begin_episode() or home(), a fault (inject_fault, the tests' reflex)
// holds it until recover(), and moves() counts every control period in which it was moved.
// The person "arranges the scene" by begin_episode(): the objects go to the group's initial
// state, the arm must already be home. Homing is kinematic (the arm's joints interpolated to
// where a reset leaves them, nothing pushed; a suite that places the gripper elsewhere has the
// scene's arrangement place the arm too). Nothing privileged leaves it through the Robot or View
// interfaces; only verdict() (the goal judged when the episode's time is up) exists, for a
// rehearsal's scripted person and tests, never for a group.
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>

#include "actor/env.hpp"
#include "actor/rollout.hpp"
#include "actor/robot/camera.hpp"
#include "actor/robot/robot.hpp"

namespace lfh::robot {

struct SimRobotOptions {
  double speed = 1.0;      // wall-clock pacing: 1 real time, 2 twice as fast, 0 unpaced
  int episode_steps = 80;  // control periods per episode (the goal is judged after the last)
};

class SimRobot : public Robot {
 public:
  SimRobot(const actor::Tabletop& scene, actor::EnvSpec spec, const tasks::Suite& suite, tasks::Task task,
           SimRobotOptions options);
  ~SimRobot() override;

  std::string name() const override { return "sim"; }
  double control_hz() const override { return spec_.controller.control_hz; }
  JointLimits joint_limits() const override { return limits_; }
  RobotState state() override;
  std::string begin_episode() override;
  std::string command(const Command& c) override;
  void hold() override { in_episode_ = false; }
  void stop() override { halted_ = true; }
  std::string fault() override;
  std::string recover() override;
  std::string home(const std::function<void()>& tick) override;
  bool at_home() override;

  // The initial state of the suite the next begin_episode() sets up (the lab's "arrange the scene").
  void set_initial_state(int index) { next_init_ = index; }
  int initial_states() const { return suite_.initial_states; }
  // A reflex, as the FR3 reports one: the arm halts, command() and home() return `why` until
  // recover(). Any thread.
  void inject_fault(const std::string& why);
  // Control periods in which the arm was moved (by command() or home()), since construction.
  uint64_t moves() const { return moves_; }
  // Whether the episode's goal held when its time was up; false before that.
  bool verdict() const { return verdict_; }
  // The scene's privileged state now (robot.sim_privileged: the rehearsal's oracle relabeler).
  PrivilegedState privileged() { return actor::privileged_state(*env_, obs_.world); }
  // A simulated camera: "third_person" (the policy's view, agentview) or "wrist". Rendered on
  // the caller's thread, which must be the one that made the robot (OSMesa).
  std::unique_ptr<View> view(const std::string& camera);
  // The same camera for one other thread (the page's live views): its own scene copy and
  // renderer, made on that thread, showing the arm as the last control period left it.
  std::unique_ptr<View> live_view(const std::string& camera);
  cv::Mat render(int camera_id, int size);
  const actor::Env& env() const { return *env_; }

 private:
  friend class LiveSimView;
  void publish_pose();  // the scene as the live views show it
  void pace();
  std::vector<double> arm_joints() const;

  actor::EnvSpec spec_;
  tasks::Suite suite_;
  tasks::Task task_;
  SimRobotOptions options_;
  std::shared_ptr<const sim::Model> model_;
  std::unique_ptr<actor::Env> env_;
  std::map<int, std::unique_ptr<sim::Renderer>> renderers_;  // by size
  JointLimits limits_;
  std::vector<int> arm_qpos_, arm_dof_;
  std::vector<double> home_;  // the arm's joints where a reset leaves them
  actor::Observation obs_;
  std::atomic<bool> halted_{false};
  std::atomic<uint64_t> moves_{0};
  mutable std::mutex fault_mutex_;
  std::string fault_;
  bool in_episode_ = false, over_ = false, verdict_ = false;
  int next_init_ = 0;
  std::chrono::steady_clock::time_point tick_;
  mutable std::mutex shown_mutex_;
  std::vector<double> shown_qpos_;
};

}  // namespace lfh::robot
