#include "actor/robot/episode.hpp"

#include <spdlog/spdlog.h>

#include <random>

#include "common/error.hpp"

namespace lfh::robot {
namespace {

Image raw_image(const cv::Mat& bgr) {
  return {static_cast<uint16_t>(bgr.cols), static_cast<uint16_t>(bgr.rows), 3, ImageEncoding::RawRgb8, rgb_bytes(bgr)};
}

Image jpeg_image(const cv::Mat& bgr) {
  return {static_cast<uint16_t>(bgr.cols), static_cast<uint16_t>(bgr.rows), 3, ImageEncoding::Jpeg,
          jpeg_bytes(bgr, 90)};
}

}  // namespace

EpisodeResult run_episode(Robot& robot, View& eye_view, policy::Inference& policy, const std::string& instruction,
                          const EpisodeSpec& spec, const SafetyLimits& limits, Watchdog& watchdog, Desk& desk,
                          const std::function<bool()>& stop_requested) {
  View* eye = &eye_view;
  EpisodeResult r;
  Trajectory& t = r.trajectory;
  std::mt19937_64 rng(spec.noise_seed);
  std::normal_distribution<float> normal(0.f, 1.f);
  const JointLimits joints = robot.joint_limits();
  bool closed = false;
  watchdog.arm();
  for (int step = 0; step < spec.steps; ++step) {
    if (desk.estopped() || stop_requested()) {
      r.aborted = true;
      r.why = desk.estopped() ? "emergency stop" : "the actor was stopped";
      break;
    }
    if (watchdog.tripped()) break;  // aborted below
    if (desk.ended_early()) {
      robot.hold();
      r.why = "ended early: a success (the person)";
      break;
    }
    const RobotState state = robot.state();
    const cv::Mat frame = eye->square(spec.image_size);
    r.video.push_back(raw_image(eye->square(spec.view_size)));  // the person's video (live views: LiveViews)
    if (spec.relabel_every > 0 && step % spec.relabel_every == 0) {
      t.relabel_frames.push_back(jpeg_image(eye->square(spec.relabel_size)));
      t.relabel_frame_steps.push_back(static_cast<uint32_t>(step));
    }
    Step s;
    s.frame = raw_image(frame);
    s.proprio = {static_cast<float>(state.ee_position[0]), static_cast<float>(state.ee_position[1]),
                 static_cast<float>(state.ee_position[2]), static_cast<float>(state.gripper_width)};
    std::vector<float> noise;
    if (spec.explore)
      for (int k = 0; k < policy.action_dim(); ++k) noise.push_back(normal(rng));
    std::vector<float> action, logprob;
    const std::array<float, 4> proprio = {s.proprio[0], s.proprio[1], s.proprio[2], s.proprio[3]};
    policy.act({s.frame.data.data()}, {proprio}, instruction, noise, action, logprob);
    s.action = action;
    s.logprob = logprob.at(0);
    if (const std::optional<HumanCommand> h = desk.intervention()) {
      // The person drives: their command is the step's action (through the same Safety layer),
      // marked human, with the policy's log-density of it (the learner keeps it out of the ratio).
      std::vector<float> mean, mean_lp;
      policy.act({s.frame.data.data()}, {proprio}, instruction, {}, mean, mean_lp);
      const std::vector<float> sd = policy.stddev();
      action = {h->delta[0], h->delta[1], h->delta[2], h->close_gripper ? -1.f : 1.f};
      double lp = mean_lp.at(0);
      for (size_t k = 0; k < action.size() && k < mean.size(); ++k) {
        const double z = (action[k] - mean[k]) / sd.at(k);
        lp -= 0.5 * z * z;
      }
      s.action = action;
      s.logprob = static_cast<float>(lp);
      s.human = true;
      ++r.human_steps;
    }
    if (spec.privileged) s.state = spec.privileged();
    const SafeCommand safe = make_safe(action.data(), state, closed, limits, joints);
    r.safety_clips += safe.clipped_box || safe.clipped_step || safe.refused;
    t.steps.push_back(std::move(s));
    if (!safe.joint_violation.empty()) {
      robot.stop();
      r.why = "safety: " + safe.joint_violation;
      break;
    }
    closed = safe.command.close_gripper;
    const std::string fault = robot.command(safe.command);
    watchdog.feed();
    if (!fault.empty()) {
      // A stop pressed during the period halts the arm before the loop sees the desk.
      r.aborted = desk.estopped();
      r.why = r.aborted ? "emergency stop" : fault;
      break;
    }
  }
  watchdog.disarm();
  robot.hold();  // over, however it ended: the arm stays where it is until the person acts
  if (watchdog.tripped() && !r.aborted) {
    r.aborted = true;
    r.why = "watchdog: no command for " + std::to_string(limits.watchdog_s) + " s";
  }
  if (r.why.empty()) r.why = "timeout";
  if (!r.aborted && spec.relabel_every > 0) {  // the last frame: how the episode ended
    t.relabel_frames.push_back(jpeg_image(eye->square(spec.relabel_size)));
    t.relabel_frame_steps.push_back(static_cast<uint32_t>(t.steps.size()));
  }
  t.termination = r.why;
  if (spec.privileged) t.final_state = spec.privileged();
  return r;
}

ArmStatus arm_status(Robot& arm) { return {arm.at_home(), arm.fault()}; }

bool prepare_scene(Robot& arm, Desk& desk, Watchdog& watchdog, int episode) {
  for (;;) {
    desk.set_arm(arm_status(arm));
    switch (desk.wait_scene(episode)) {
      case SceneRequest::Stop:
        return false;
      case SceneRequest::ResetDone: {
        const std::string why = arm.begin_episode();
        if (why.empty()) return true;
        desk.note("Reset done refused: " + why);  // the desk checked before; the arm has the last word
        spdlog::warn("Reset done refused by the arm: {}", why);
        break;
      }
      case SceneRequest::MoveHome: {
        desk.moving(Phase::Homing);
        spdlog::info("moving the arm home (the person confirmed the area is clear)");
        watchdog.arm();
        const std::string why = arm.home([&] { watchdog.feed(); });
        watchdog.disarm();
        // Stopped short like an episode: the arm holds where it is, the person decides again.
        const std::string stopped = desk.estopped()      ? "emergency stop"
                                    : watchdog.tripped() ? "watchdog: the homing stalled"
                                                         : why;
        desk.note(why.empty() ? "the arm is home" : "moving home stopped (" + stopped + ")");
        if (why.empty())
          spdlog::info("the arm is home");
        else
          spdlog::warn("moving home stopped: {}", stopped);
        break;
      }
      case SceneRequest::Recover: {
        desk.moving(Phase::Recovering);
        const std::string why = arm.recover();
        desk.note(why.empty() ? "the arm's fault is cleared (it did not move)" : "recover failed: " + why);
        spdlog::info("recover: {}", why.empty() ? "the fault is cleared" : why);
        break;
      }
    }
  }
}

}  // namespace lfh::robot
