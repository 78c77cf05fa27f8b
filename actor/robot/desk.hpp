// The person in the loop, as a state machine both front-ends drive (the web page, the
// terminal): the actor loop waits on it for the scene (Reset done, or a motion the person asks
// for), for each episode's reward and for the group's publication; the person presses buttons
// or keys. Rewards of the group's earlier episodes may be corrected until it is published.
//
// The arm moves only when the person says so (robot.hpp): Reset done starts an episode from
// the home pose, Move home and Recover are requests with their own confirmation, and all three
// are refused while the emergency stop is engaged. The emergency stop halts the arm at once
// (the `halt` callback, on the presser's thread) and stays engaged until released; releasing
// it moves nothing.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace lfh::robot {

enum class Phase { Idle, WaitingReset, Homing, Recovering, Running, WaitingReward, WaitingPublish };
const char* to_string(Phase p);

// What the person asked for while the actor waited for the scene.
enum class SceneRequest { ResetDone, MoveHome, Recover, Stop };

// A person's command while they drive the arm (an intervention): a translation in the policy's
// action units ([-1, 1] per axis, before the Safety layer) and the gripper, and its source.
struct HumanCommand {
  std::array<float, 3> delta{};
  bool close_gripper = false;
  std::string source;  // "page", "gamepad", "terminal"
};

// What the arm is, as the actor loop last saw it: Reset done needs it home and without a fault.
struct ArmStatus {
  bool at_home = false;
  std::string fault;  // "" : none
};

class Desk {
 public:
  explicit Desk(std::function<void()> halt);

  // --- the actor loop ---
  // A group begins (rewards: those already given, -1 where none, e.g. after a restart).
  void begin_group(const std::string& group_id, const std::string& instruction, std::vector<int> rewards);
  void set_arm(ArmStatus arm);
  // Waits, for `episode`, until the person presses Reset done or asks for a motion (Move home,
  // Recover); Stop on stop().
  SceneRequest wait_scene(int episode);
  // The motion the person asked for is under way (Homing or Recovering); the actor reports the
  // outcome with set_arm() and note() and waits for the scene again.
  void moving(Phase phase);
  void running(int episode, double episode_s);
  // The person pressed Success during the running episode: it ends now, judged a success.
  bool ended_early() const;
  // While the person drives the arm (they took over the running episode): their newest
  // command, or no motion when none came within kHumanHoldS (a page that lost its connection
  // leaves the arm still); nothing while the policy drives.
  std::optional<HumanCommand> intervention() const;
  static constexpr double kHumanHoldS = 0.3;
  // The episode's video is ready (path served by the page); then waits for its reward (given
  // already when it ended early).
  // The label: 0 failure, 1 success, 2 unsure.
  std::optional<int> wait_reward(int episode, const std::string& video_path);
  // Every reward given: waits for "publish" (corrections allowed); the final labels (0 failure,
  // 1 success, 2 unsure), or nullopt on stop().
  std::optional<std::vector<int>> wait_publish();
  void idle(const std::string& message);
  void note(const std::string& message);  // shown on the page and the terminal
  // A camera's newest frame (JPEG), numbered: the page shows each once.
  void set_view(const std::string& camera, std::vector<uint8_t> jpeg);
  bool estopped() const;
  void stop();  // shutdown: every wait returns

  // --- the person ---  Each returns "" or why the press does nothing now.
  std::string press_reset_done();
  // `confirmed`: the person confirmed that the area is clear (the page's second button, the
  // terminal's "h y").
  std::string press_move_home(bool confirmed);
  std::string press_recover(bool confirmed);
  // While the episode runs: Success ends it now. Afterwards: its reward (or a correction).
  std::string press_reward(int episode, bool success);
  // The person cannot tell: the episode's reward is 0.5 (once it is over; a correction too).
  std::string press_unsure(int episode);
  std::string press_publish();
  // Take over the running episode (on) or give it back to the policy (off); refused outside an
  // episode or while the emergency stop is engaged.
  std::string press_take_over(bool on);
  // The person's command while they drive (ignored otherwise).
  void human_command(HumanCommand c);
  void press_estop(const std::string& by);
  std::string press_release();

  // --- what the front-ends show ---
  nlohmann::json state() const;
  // The camera's newest frame and its number.
  std::optional<std::pair<uint64_t, std::vector<uint8_t>>> view(const std::string& camera) const;
  std::string video(int episode) const;  // "" when none
  // Called (outside the lock) whenever the state changes: the terminal prints it.
  void on_change(std::function<void(const nlohmann::json&)> f);

 private:
  void changed(std::unique_lock<std::mutex>& lock);
  std::string motion_refusal(const char* what) const;  // under the lock
  std::string prompt() const;                          // under the lock
  std::function<void()> halt_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  Phase phase_ = Phase::Idle;
  std::string group_id_, instruction_, message_;
  std::vector<int> rewards_;
  int episode_ = 0;
  std::optional<SceneRequest> request_;
  bool publish_ = false, estop_ = false, stopping_ = false, ended_early_ = false, intervening_ = false;
  HumanCommand human_;
  std::chrono::steady_clock::time_point human_at_;
  ArmStatus arm_;
  std::string estop_by_;
  double episode_s_ = 0;
  std::chrono::steady_clock::time_point episode_start_;
  std::map<int, std::string> videos_;
  std::map<std::string, std::pair<uint64_t, std::vector<uint8_t>>> views_;
  uint64_t frames_ = 0;
  std::vector<std::function<void(const nlohmann::json&)>> listeners_;
  uint64_t seq_ = 0;
};

}  // namespace lfh::robot
