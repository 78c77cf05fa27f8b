// The robot actor's memory of the group in progress, on disk as soon as each part exists: an
// episode's steps and frames when it ends, its reward when the person gives it. A crashed or
// stopped actor restarted on the same run folder resumes the group where it was (the same
// group id, the episodes already rolled, the rewards already given); nothing a person did is
// lost. Layout under `dir`:
//   pending/group.json              the group's identity (id, instruction, version, K)
//   pending/ep<i>/steps.bin         policy frames (raw RGB), proprio, actions, log-probs
//   pending/ep<i>/relabel_<j>.jpg   relabeler frames;  ep<i>/episode.json  written last
//   pending/ep<i>/video.mp4         what the person watches;  ep<i>/reward.json  their answer
//   published/<group id>/           a group once published;  aborted/  episodes never trained on
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/messages.hpp"

namespace lfh::robot {

struct PendingGroup {
  std::string group_id;
  std::string task_id;
  std::string instruction;
  uint64_t policy_version = 0;
  int k = 0;
  uint64_t initial_state = 0;
};

class EpisodeStore {
 public:
  explicit EpisodeStore(std::string dir);

  // The group in progress, if one was begun and not published.
  std::optional<PendingGroup> pending() const;
  void begin(const PendingGroup& g);
  // Episodes 0.. that are complete on disk (the next one to roll is their count).
  int episodes() const;
  void save_episode(int i, const Trajectory& t);
  Trajectory load_episode(int i) const;  // throws lfh::Error naming the file for a damaged one
  std::string video_path(int i) const;
  // A file of episode i's folder (the sim backend's verdict for a rehearsal's scripted person).
  std::string episode_file(int i, const std::string& name) const;
  // An episode the person stopped (emergency stop, a fault): moved to aborted/, never trained.
  void abort_episode(int i, const Trajectory& t, const std::string& why);
  // The person's label of episode i: 0 failure, 1 success, 2 unsure (its reward 0.5, as the
  // relabeler's unsure). reward.json keeps the label and whether it is a success.
  void save_label(int i, int label);
  void save_reward(int i, bool success) { save_label(i, success ? 1 : 0); }
  std::optional<int> label(int i) const;
  std::optional<bool> reward(int i) const {
    const auto l = label(i);
    return l ? std::optional<bool>(*l == 1) : std::nullopt;
  }
  // Moves the pending group to published/<group id>.
  void published();
  const std::string& dir() const { return dir_; }

 private:
  std::string episode_dir(int i) const;
  std::string dir_;
};

}  // namespace lfh::robot
