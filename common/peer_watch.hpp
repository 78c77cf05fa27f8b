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
  // Every process heard, by "role/process_id/incarnation": its last heartbeat. A process
  // started again replaces its stopped or silent earlier incarnation; two live copies of one
  // id are both here.
  const std::map<std::string, Status>& seen() const { return seen_; }
  // Live processes sharing a role and id (two copies of one command, or a stale one): pairs of
  // (the one started first, the later one).
  std::vector<std::pair<Status, Status>> duplicates(double silent_s) const;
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
  std::map<std::string, Status> seen_;  // role/process_id/incarnation -> its last heartbeat
  std::string host_;                    // this process's, as its own heartbeat names it
  int pid_;
};

// Listens for `wait` for another live process of this role and id that started before this
// one: a second copy of a command (the same --id twice), whose groups and heartbeats would be
// taken for this one's. Throws lfh::Error naming it. A process started again after the one
// before it died is not refused: the dead one sends no heartbeat after this one started.
void refuse_second_copy(Participant& p, const std::string& role, const std::string& process_id,
                        std::chrono::milliseconds wait = std::chrono::milliseconds(1500));

}  // namespace lfh
