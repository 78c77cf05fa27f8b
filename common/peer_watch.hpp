// What a process knows of the other processes of its experiment from their Status heartbeats:
// who was heard, in which state, and how long ago. The learner names the silent actors in its
// wait message with it.
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "common/topics.hpp"

namespace lfh {

class PeerWatch {
 public:
  explicit PeerWatch(Participant& p);
  // Takes the heartbeats that arrive within `wait` (0: those already here, never blocks).
  void poll(std::chrono::milliseconds wait = std::chrono::milliseconds(0));
  // Every process heard, by "role/process_id": its last heartbeat.
  const std::map<std::string, Status>& seen() const { return seen_; }
  // The processes of one role, e.g. "actor0 running (0.4 s ago), actor1 SILENT 23 s (last
  // running)"; `silent_s` is the age past which a process is called silent (a STOPPED one is
  // "stopped"). "none heard" when none of that role has been heard.
  std::string describe(const std::string& role, double silent_s) const;
  // The first process (any role) silent for more than `silent_s` without a STOPPED heartbeat
  // (stopped, hung, or killed without a word), or null.
  const Status* first_silent(double silent_s) const;
  // The live processes of `role` other than this process (told apart by host and pid).
  std::vector<Status> others(const std::string& role, double silent_s) const;

 private:
  Reader<Status> reader_;
  std::map<std::string, Status> seen_;  // role/process_id -> its last heartbeat
  std::string host_;                    // this process's, as its own heartbeat names it
  int pid_;
};

}  // namespace lfh
