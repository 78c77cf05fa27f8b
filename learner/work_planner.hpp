// The learner's side of actor.work: demand. Each step's B groups are B draws; the planner gives
// them to the training actors it hears (their heartbeats carry "work_demand"), publishes that as
// a WorkOrder, and moves the draws of an actor that stops or falls silent to the live ones. A
// group is wanted once, for a draw still open: a second copy of a draw (a silent actor that came
// back) or a draw of an older order is dropped and counted.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/peer_watch.hpp"
#include "common/topics.hpp"

namespace lfh::learner {

class WorkPlanner {
 public:
  // `max_lag`: learner.max_version_lag (with keep, open draws of steps more than that behind
  // the one opened are dropped: their groups would come too late to train).
  WorkPlanner(Participant& p, std::string experiment, std::string learner_id, int groups_per_step,
              double silent_s = 5.0, int max_lag = 0);
  // Opens step `step`'s B draws, to be rolled with weights of `min_version` or newer, spread
  // over the live training actors (heartbeats polled first: an update may have taken longer
  // than the silence limit), and publishes the order. With `ahead` A > 0 (a lag), the steps up
  // to step + A are out too, each opened once, beside the draws still open ((A + 1) x B in
  // flight); else the order holds the step's draws alone.
  void open(uint64_t step, uint64_t min_version, PeerWatch& peers, int ahead = 0);
  // The most draws out at once (dealt, not yet received) since the last call; then starts again.
  size_t take_peak_open() { return std::exchange(peak_open_, open_.size()); }
  // Reassigns the draws of actors that stopped or fell silent; gives everything to the actors
  // that joined when nobody held the open draws. Publishes when the order changed.
  void refresh(const PeerWatch& peers);
  // True (and the draw closed) for a group of an open draw; false (counted) otherwise.
  bool want(const TrajectoryGroup& g);
  uint64_t unwanted() const { return unwanted_; }
  uint64_t reassigned() const { return reassigned_; }  // draws taken from actors that left

 private:
  // The live training actors, by actor_id ("actor" + process id), sorted.
  std::vector<std::string> live_actors(const PeerWatch& peers) const;
  void publish();

  Writer<WorkOrder> writer_;
  int groups_per_step_;
  double silent_s_;
  int max_lag_;
  WorkOrder order_;
  std::set<uint64_t> open_;  // draws of the order not yet received
  uint64_t unwanted_ = 0, reassigned_ = 0;
  uint64_t dealt_ = 0;           // draws dealt so far: where the next deal starts (every actor in turn)
  uint64_t opened_through_ = 0;  // the newest step opened
  size_t peak_open_ = 0;
  bool said_too_many_ = false;  // more live actors than a step's draws, said once
};

}  // namespace lfh::learner
