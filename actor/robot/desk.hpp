// The person in the loop, as a state machine both front-ends drive (the web page, the
// terminal): the actor loop waits on it for "reset done", for each episode's reward and for
// the group's publication; the person presses buttons or keys. Rewards of the group's earlier
// episodes may be corrected until it is published. The emergency stop halts the arm at once
// (the `halt` callback, called on the presser's thread) and stays engaged until released.
#pragma once

#include <nlohmann/json.hpp>

#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace lfh::robot {

enum class Phase { Idle, WaitingReset, Running, WaitingReward, WaitingPublish };
const char* to_string(Phase p);

class Desk {
 public:
  explicit Desk(std::function<void()> halt);

  // --- the actor loop ---
  // A group begins (rewards: those already given, -1 where none, e.g. after a restart).
  void begin_group(const std::string& group_id, const std::string& instruction, std::vector<int> rewards);
  // Waits for "reset done" for `episode`; false on `stop()`.
  bool wait_reset_done(int episode);
  void running(int episode);
  // The episode's video is ready (path served by the page); then waits for its reward.
  std::optional<bool> wait_reward(int episode, const std::string& video_path);
  // Every reward given: waits for "publish" (corrections allowed); the final rewards, or
  // nullopt on stop().
  std::optional<std::vector<int>> wait_publish();
  void idle(const std::string& message);
  void note(const std::string& message);  // shown on the page and the terminal
  void set_view(const std::string& camera, std::vector<uint8_t> jpeg);
  bool estopped() const;
  void stop();  // shutdown: every wait returns

  // --- the person ---  Each returns "" or why the press does nothing now.
  std::string press_reset_done();
  std::string press_reward(int episode, bool success);
  std::string press_publish();
  void press_estop(const std::string& by);
  std::string press_release();

  // --- what the front-ends show ---
  nlohmann::json state() const;
  std::optional<std::vector<uint8_t>> view(const std::string& camera) const;
  std::string video(int episode) const;  // "" when none
  // Called (outside the lock) whenever the state changes: the terminal prints it.
  void on_change(std::function<void(const nlohmann::json&)> f);

 private:
  void changed(std::unique_lock<std::mutex>& lock);
  std::function<void()> halt_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  Phase phase_ = Phase::Idle;
  std::string group_id_, instruction_, message_;
  std::vector<int> rewards_;
  int episode_ = 0;
  bool reset_done_ = false, publish_ = false, estop_ = false, stopping_ = false;
  std::string estop_by_;
  std::map<int, std::string> videos_;
  std::map<std::string, std::vector<uint8_t>> views_;
  std::vector<std::function<void(const nlohmann::json&)>> listeners_;
  uint64_t seq_ = 0;
};

}  // namespace lfh::robot
