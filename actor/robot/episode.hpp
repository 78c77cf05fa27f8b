// One lab episode: the policy at the control rate on a Robot, every command through the
// Safety layer, the watchdog armed, the policy camera read for the policy frame, the relabeler
// frames and the person's video. Ends when its time is up, when the person ends it early as a
// success, on a fault or safety stop (a normal end: the person judges it), or aborted
// (emergency stop, watchdog: never trained on).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "actor/robot/camera.hpp"
#include "actor/robot/desk.hpp"
#include "actor/robot/safety.hpp"
#include "common/messages.hpp"
#include "policy/inference.hpp"

namespace lfh::robot {

struct EpisodeSpec {
  int steps = 300;         // control periods (episode_s x control rate)
  int image_size = 64;     // policy frame
  int relabel_size = 128;  // relabeler frames (JPEG)
  int relabel_every = 5;   // control periods between relabeler frames; the last always added
  int view_size = 256;     // the person's video
  std::string policy_camera = "third_person";
  uint64_t noise_seed = 0;
  bool explore = true;
  // Empty on a robot. The sim backend's rehearsal (robot.sim_privileged) fills each step's and
  // the final state, so the oracle relabeler can stand in for the lab's VLM.
  std::function<PrivilegedState()> privileged;
};

struct EpisodeResult {
  Trajectory trajectory;     // reward unset: the person's
  std::vector<Image> video;  // raw RGB view_size frames of the policy camera, one per period
  bool aborted = false;
  std::string why;       // termination or the abort's reason
  int safety_clips = 0;  // periods the Safety layer changed the command
  int human_steps = 0;   // periods the person drove (Step::human)
};

// Runs on an arm the caller started (Robot::begin_episode); `eye` is spec.policy_camera.
// Leaves the arm held (Robot::hold) however the episode ends.
EpisodeResult run_episode(Robot& robot, View& eye, policy::Inference& policy, const std::string& instruction,
                          const EpisodeSpec& spec, const SafetyLimits& limits, Watchdog& watchdog, Desk& desk,
                          const std::function<bool()>& stop_requested);

// What the desk shows of the arm: at home, its fault.
ArmStatus arm_status(Robot& arm);

// Waits for the person's Reset done for `episode`, carrying out on this thread the motions
// they ask for meanwhile (Move home, Recover: the watchdog armed while homing, a stop or a
// reflex leaving the arm where it stopped); returns with the arm at home in the arranged
// scene, its episode begun. False when the desk stops.
bool prepare_scene(Robot& arm, Desk& desk, Watchdog& watchdog, int episode);

}  // namespace lfh::robot
