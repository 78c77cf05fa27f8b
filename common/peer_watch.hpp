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
  // Takes the heartbeats that arrived (never blocks).
  void poll();
  // The processes of one role, e.g. "actor0 running (0.4 s ago), actor1 SILENT 23 s (last
  // running)"; `silent_s` is the age past which a process is called silent (a STOPPED one is
  // "stopped"). "none heard" when none of that role has been heard.
  std::string describe(const std::string& role, double silent_s) const;
  // How many processes of `role` were heard within `silent_s` and are not stopped.
  int alive(const std::string& role, double silent_s) const;
  // The live processes of `role` other than this process (told apart by host and pid).
  std::vector<Status> others(const std::string& role, double silent_s) const;

 private:
  Reader<Status> reader_;
  std::map<std::string, Status> seen_;  // role/process_id -> its last heartbeat
};

}  // namespace lfh
