#include "actor/robot/desk.hpp"

namespace lfh::robot {

const char* to_string(Phase p) {
  switch (p) {
    case Phase::Idle:
      return "idle";
    case Phase::WaitingReset:
      return "waiting_reset";
    case Phase::Homing:
      return "homing";
    case Phase::Recovering:
      return "recovering";
    case Phase::Running:
      return "running";
    case Phase::WaitingReward:
      return "waiting_reward";
    case Phase::WaitingPublish:
      return "waiting_publish";
  }
  return "?";
}

Desk::Desk(std::function<void()> halt) : halt_(std::move(halt)) {}

void Desk::changed(std::unique_lock<std::mutex>& lock) {
  ++seq_;
  cv_.notify_all();
  auto listeners = listeners_;
  lock.unlock();
  const nlohmann::json s = state();
  for (auto& f : listeners) f(s);
  lock.lock();
}

void Desk::begin_group(const std::string& group_id, const std::string& instruction, std::vector<int> rewards) {
  std::unique_lock lock(mutex_);
  group_id_ = group_id;
  instruction_ = instruction;
  rewards_ = std::move(rewards);
  videos_.clear();
  publish_ = false;
  message_.clear();
  changed(lock);
}

void Desk::set_arm(ArmStatus arm) {
  std::unique_lock lock(mutex_);
  arm_ = std::move(arm);
  changed(lock);
}

SceneRequest Desk::wait_scene(int episode) {
  std::unique_lock lock(mutex_);
  phase_ = Phase::WaitingReset;
  episode_ = episode;
  request_.reset();
  changed(lock);
  cv_.wait(lock, [this] { return request_ || stopping_; });
  if (stopping_) return SceneRequest::Stop;
  const SceneRequest r = *request_;
  request_.reset();
  return r;
}

void Desk::moving(Phase phase) {
  std::unique_lock lock(mutex_);
  phase_ = phase;
  changed(lock);
}

void Desk::running(int episode, double episode_s) {
  std::unique_lock lock(mutex_);
  phase_ = Phase::Running;
  episode_ = episode;
  episode_s_ = episode_s;
  episode_start_ = std::chrono::steady_clock::now();
  ended_early_ = false;
  intervening_ = false;  // every episode starts with the policy driving
  message_.clear();
  changed(lock);
}

bool Desk::ended_early() const {
  std::lock_guard lock(mutex_);
  return ended_early_;
}

std::optional<HumanCommand> Desk::intervention() const {
  std::lock_guard lock(mutex_);
  if (!intervening_ || phase_ != Phase::Running) return std::nullopt;
  HumanCommand c = human_;
  if (std::chrono::duration<double>(std::chrono::steady_clock::now() - human_at_).count() > kHumanHoldS)
    c.delta = {0.f, 0.f, 0.f};  // no fresh command: hold still (the gripper as it was)
  return c;
}

std::string Desk::press_take_over(bool on) {
  std::unique_lock lock(mutex_);
  if (phase_ != Phase::Running)
    return "taking over is for a running episode (now " + std::string(to_string(phase_)) + ")";
  if (estop_) return "the emergency stop is engaged";
  if (intervening_ == on) return on ? "you already drive the arm" : "the policy already drives the arm";
  intervening_ = on;
  human_ = HumanCommand{};
  human_at_ = std::chrono::steady_clock::now();
  changed(lock);
  return "";
}

void Desk::human_command(HumanCommand c) {
  std::lock_guard lock(mutex_);
  if (!intervening_) return;
  human_ = std::move(c);
  human_at_ = std::chrono::steady_clock::now();
}

std::optional<int> Desk::wait_reward(int episode, const std::string& video_path) {
  std::unique_lock lock(mutex_);
  phase_ = Phase::WaitingReward;
  episode_ = episode;
  videos_[episode] = video_path;
  if (episode < static_cast<int>(rewards_.size()) && !ended_early_) rewards_[episode] = -1;
  changed(lock);
  cv_.wait(lock, [&] { return stopping_ || rewards_.at(episode) >= 0; });
  if (stopping_) return std::nullopt;
  return rewards_[episode];
}

std::optional<std::vector<int>> Desk::wait_publish() {
  std::unique_lock lock(mutex_);
  phase_ = Phase::WaitingPublish;
  publish_ = false;
  changed(lock);
  cv_.wait(lock, [this] { return publish_ || stopping_; });
  if (stopping_) return std::nullopt;
  phase_ = Phase::Idle;
  return rewards_;
}

void Desk::idle(const std::string& message) {
  std::unique_lock lock(mutex_);
  phase_ = Phase::Idle;
  message_ = message;
  changed(lock);
}

void Desk::note(const std::string& message) {
  std::unique_lock lock(mutex_);
  message_ = message;
  changed(lock);
}

void Desk::set_view(const std::string& camera, std::vector<uint8_t> jpeg) {
  std::lock_guard lock(mutex_);
  views_[camera] = {++frames_, std::move(jpeg)};  // frames are not state changes: no listener call
}

bool Desk::estopped() const {
  std::lock_guard lock(mutex_);
  return estop_;
}

void Desk::stop() {
  std::unique_lock lock(mutex_);
  stopping_ = true;
  changed(lock);
}

std::string Desk::motion_refusal(const char* what) const {
  if (estop_) return std::string("the emergency stop is engaged: release it first (") + what + " refused)";
  if (phase_ != Phase::WaitingReset)
    return std::string(what) + " only while the actor waits for the scene (now " + to_string(phase_) + ")";
  return "";
}

std::string Desk::press_reset_done() {
  std::unique_lock lock(mutex_);
  if (std::string no = motion_refusal("Reset done"); !no.empty()) return no;
  if (!arm_.fault.empty()) return "the arm reports a fault (" + arm_.fault + "): Recover first";
  if (!arm_.at_home) return "the arm is not at its home pose: Move home first (it moves only when you ask)";
  request_ = SceneRequest::ResetDone;
  changed(lock);
  return "";
}

std::string Desk::press_move_home(bool confirmed) {
  std::unique_lock lock(mutex_);
  if (std::string no = motion_refusal("Move home"); !no.empty()) return no;
  if (!arm_.fault.empty()) return "the arm reports a fault (" + arm_.fault + "): Recover first";
  if (arm_.at_home) return "the arm is already at its home pose";
  if (!confirmed) return "Move home needs your confirmation that the area around the arm is clear";
  request_ = SceneRequest::MoveHome;
  changed(lock);
  return "";
}

std::string Desk::press_recover(bool confirmed) {
  std::unique_lock lock(mutex_);
  if (std::string no = motion_refusal("Recover"); !no.empty()) return no;
  if (arm_.fault.empty()) return "the arm has no fault to recover from";
  if (!confirmed) return "Recover needs your confirmation that you checked the arm";
  request_ = SceneRequest::Recover;
  changed(lock);
  return "";
}

std::string Desk::press_reward(int episode, bool success) {
  std::unique_lock lock(mutex_);
  if (episode < 0 || episode >= static_cast<int>(rewards_.size()))
    return "no episode " + std::to_string(episode) + " in this group";
  if (phase_ == Phase::Running && episode == episode_) {
    if (!success) return "an episode can be ended early only as a success; Failure is judged when it is over";
    if (estop_) return "the emergency stop is engaged: the episode is aborted, not judged";
    ended_early_ = true;  // the episode loop ends it at its next period
    rewards_[episode] = 1;
    changed(lock);
    return "";
  }
  const bool current = phase_ == Phase::WaitingReward && episode == episode_;
  const bool correction = rewards_[episode] >= 0;  // given before, and the group not yet published
  if (!current && !correction) return "episode " + std::to_string(episode + 1) + " has no video to judge yet";
  rewards_[episode] = success ? 1 : 0;
  changed(lock);
  return "";
}

std::string Desk::press_unsure(int episode) {
  std::unique_lock lock(mutex_);
  if (episode < 0 || episode >= static_cast<int>(rewards_.size()))
    return "no episode " + std::to_string(episode) + " in this group";
  const bool current = phase_ == Phase::WaitingReward && episode == episode_;
  if (!current && rewards_[episode] < 0) return "episode " + std::to_string(episode + 1) + " has no video to judge yet";
  rewards_[episode] = 2;
  changed(lock);
  return "";
}

std::string Desk::press_publish() {
  std::unique_lock lock(mutex_);
  if (phase_ != Phase::WaitingPublish) return "the group is not complete yet";
  publish_ = true;
  changed(lock);
  return "";
}

void Desk::press_estop(const std::string& by) {
  halt_();  // first, outside any wait: the arm stops before anything else happens
  std::unique_lock lock(mutex_);
  estop_ = true;
  estop_by_ = by;
  changed(lock);
}

std::string Desk::press_release() {
  std::unique_lock lock(mutex_);
  if (!estop_) return "the emergency stop is not engaged";
  estop_ = false;  // nothing moves: the next motion is the person's Reset done or Move home
  changed(lock);
  return "";
}

std::string Desk::prompt() const {
  const std::string ep = "Episode " + std::to_string(episode_ + 1) + " of " + std::to_string(rewards_.size());
  if (estop_)
    return "EMERGENCY STOP engaged. The arm holds where it is. Release the stop when the area is safe; the arm "
           "will not move until you press Reset done or Move home.";
  switch (phase_) {
    case Phase::Idle:
      return message_.empty() ? "Waiting." : message_ + ".";
    case Phase::WaitingReset:
      if (!arm_.fault.empty())
        return "The arm reports a fault: " + arm_.fault + ". Check the arm and its surroundings, then press Recover.";
      if (!arm_.at_home)
        return ep + ": the arm is away from its home pose. When the area around it is clear, press Move home; then " +
               "arrange the scene and press Reset done.";
      return ep + ": arrange the scene for \"" + instruction_ + "\", step back, then press Reset done.";
    case Phase::Homing:
      return "The arm is moving to its home pose. EMERGENCY STOP halts it.";
    case Phase::Recovering:
      return "Clearing the arm's fault (the arm does not move).";
    case Phase::Running:
      if (intervening_)
        return ep +
               ": YOU drive the arm (arrows: forward/back/left/right, a / z: up / down, g: gripper); t gives "
               "it back to the policy. EMERGENCY STOP aborts it.";
      return ep + " is running: stay clear of the arm. Success ends it now, t takes it over; EMERGENCY STOP aborts it.";
    case Phase::WaitingReward:
      return ep + " is over: watch its video, then press Success or Failure (Unsure if you cannot tell).";
    case Phase::WaitingPublish:
      return "All " + std::to_string(rewards_.size()) +
             " episodes are judged. Correct a reward with its flip button if needed, then press Publish group.";
  }
  return "";
}

nlohmann::json Desk::state() const {
  std::lock_guard lock(mutex_);
  nlohmann::json videos = nlohmann::json::array();
  for (const auto& [i, path] : videos_) videos.push_back(i);
  nlohmann::json views = nlohmann::json::object();
  for (const auto& [name, frame] : views_) views[name] = frame.first;
  const double elapsed = phase_ == Phase::Running
                             ? std::chrono::duration<double>(std::chrono::steady_clock::now() - episode_start_).count()
                             : 0.0;
  return {{"phase", to_string(phase_)},
          {"prompt", prompt()},
          {"group_id", group_id_},
          {"instruction", instruction_},
          {"episode", episode_},
          {"k", rewards_.size()},
          {"rewards", rewards_},
          {"estop", estop_},
          {"estop_by", estop_by_},
          {"arm", {{"at_home", arm_.at_home}, {"fault", arm_.fault}}},
          {"intervening", intervening_},
          {"elapsed_s", elapsed},
          {"episode_s", episode_s_},
          {"message", message_},
          {"videos", videos},
          {"views", views},
          {"seq", seq_}};
}

std::optional<std::pair<uint64_t, std::vector<uint8_t>>> Desk::view(const std::string& camera) const {
  std::lock_guard lock(mutex_);
  const auto it = views_.find(camera);
  if (it == views_.end()) return std::nullopt;
  return it->second;
}

std::string Desk::video(int episode) const {
  std::lock_guard lock(mutex_);
  const auto it = videos_.find(episode);
  return it == videos_.end() ? "" : it->second;
}

void Desk::on_change(std::function<void(const nlohmann::json&)> f) {
  std::lock_guard lock(mutex_);
  listeners_.push_back(std::move(f));
}

}  // namespace lfh::robot
