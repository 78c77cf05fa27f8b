#include "actor/robot/desk.hpp"

namespace lfh::robot {

const char* to_string(Phase p) {
  switch (p) {
    case Phase::Idle:
      return "idle";
    case Phase::WaitingReset:
      return "waiting_reset";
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

bool Desk::wait_reset_done(int episode) {
  std::unique_lock lock(mutex_);
  phase_ = Phase::WaitingReset;
  episode_ = episode;
  reset_done_ = false;
  changed(lock);
  cv_.wait(lock, [this] { return reset_done_ || stopping_; });
  return !stopping_;
}

void Desk::running(int episode) {
  std::unique_lock lock(mutex_);
  phase_ = Phase::Running;
  episode_ = episode;
  changed(lock);
}

std::optional<bool> Desk::wait_reward(int episode, const std::string& video_path) {
  std::unique_lock lock(mutex_);
  phase_ = Phase::WaitingReward;
  episode_ = episode;
  videos_[episode] = video_path;
  if (episode < static_cast<int>(rewards_.size())) rewards_[episode] = -1;
  changed(lock);
  cv_.wait(lock, [&] { return stopping_ || rewards_.at(episode) >= 0; });
  if (stopping_) return std::nullopt;
  return rewards_[episode] == 1;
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
  views_[camera] = std::move(jpeg);  // frames are not state changes: no listener call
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

std::string Desk::press_reset_done() {
  std::unique_lock lock(mutex_);
  if (estop_) return "the emergency stop is engaged: release it first";
  if (phase_ != Phase::WaitingReset) return std::string("nothing to reset now (") + to_string(phase_) + ")";
  reset_done_ = true;
  changed(lock);
  return "";
}

std::string Desk::press_reward(int episode, bool success) {
  std::unique_lock lock(mutex_);
  if (episode < 0 || episode >= static_cast<int>(rewards_.size()))
    return "no episode " + std::to_string(episode) + " in this group";
  const bool current = phase_ == Phase::WaitingReward && episode == episode_;
  const bool correction = rewards_[episode] >= 0;  // given before, and the group not yet published
  if (!current && !correction) return "episode " + std::to_string(episode) + " has no video to judge yet";
  rewards_[episode] = success ? 1 : 0;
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
  estop_ = false;
  changed(lock);
  return "";
}

nlohmann::json Desk::state() const {
  std::lock_guard lock(mutex_);
  nlohmann::json videos = nlohmann::json::array();
  for (const auto& [i, path] : videos_) videos.push_back(i);
  return {{"phase", to_string(phase_)},
          {"group_id", group_id_},
          {"instruction", instruction_},
          {"episode", episode_},
          {"k", rewards_.size()},
          {"rewards", rewards_},
          {"estop", estop_},
          {"estop_by", estop_by_},
          {"message", message_},
          {"videos", videos},
          {"seq", seq_}};
}

std::optional<std::vector<uint8_t>> Desk::view(const std::string& camera) const {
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
