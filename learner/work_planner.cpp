#include "learner/work_planner.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "common/dds.hpp"
#include "common/work.hpp"

namespace lfh::learner {

WorkPlanner::WorkPlanner(Participant& p, std::string experiment, std::string learner_id, int groups_per_step,
                         double silent_s, int max_lag)
    : writer_(p), groups_per_step_(groups_per_step), silent_s_(silent_s), max_lag_(max_lag) {
  order_.experiment = std::move(experiment);
  order_.learner_id = std::move(learner_id);
  order_.learner_started_ns = dds_time();
}

std::vector<std::string> WorkPlanner::live_actors(const PeerWatch& peers) const {
  std::vector<std::string> out;
  for (const auto& s : peers.others("actor", silent_s_))
    for (const auto& c : s.counters)
      if (c.name == "work_demand" && c.value > 0) out.push_back("actor" + s.process_id);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void WorkPlanner::open(uint64_t step, uint64_t min_version, PeerWatch& peers, int ahead) {
  // With a lag the steps up to `ahead` later are out too, each opened once, beside what is
  // still open; without, the order is the one step's.
  const uint64_t first = ahead > 0 ? std::max(step, opened_through_ + 1) : step;
  const uint64_t last = step + static_cast<uint64_t>(std::max(ahead, 0));
  if (first > last) return;
  opened_through_ = std::max(opened_through_, last);
  peers.poll();
  order_.step = last;
  // (an actor starts a draw only with weights this new: the kept draws' older bound is met too)
  order_.min_version = min_version;
  if (ahead > 0) {  // the order keeps what is still open, and nothing already received or too old
    for (auto it = open_.begin(); it != open_.end();)
      it = *it / work::kDrawsPerStep + static_cast<uint64_t>(max_lag_) < last ? open_.erase(it) : std::next(it);
    for (auto& item : order_.items)
      item.draws.erase(
          std::remove_if(item.draws.begin(), item.draws.end(), [&](uint64_t d) { return !open_.count(d); }),
          item.draws.end());
  } else {
    order_.items.clear();
    open_.clear();
  }
  std::vector<uint64_t> draws;
  for (uint64_t s = first; s <= last; ++s)
    for (int i = 0; i < groups_per_step_; ++i) draws.push_back(work::first_draw(s) + static_cast<uint64_t>(i));
  open_.insert(draws.begin(), draws.end());
  peak_open_ = std::max(peak_open_, open_.size());
  const auto actors = live_actors(peers);
  // Each deal starts where the last one ended: with more actors than draws every actor gets its
  // turn (a deal from the first each time would leave the same ones idle for good).
  work::assign(order_.items, draws, actors, actors.empty() ? 0 : dealt_ % actors.size());
  if (!actors.empty()) dealt_ += draws.size();
  if (actors.size() > open_.size() && !said_too_many_) {
    said_too_many_ = true;
    spdlog::info(
        "step {}: {} actors on demand for {} draws open: {} of them wait at a time (they take turns); "
        "learner.groups_per_step and learner.max_version_lag set the draws in flight",
        step, actors.size(), open_.size(), actors.size() - open_.size());
  }
  if (actors.empty())
    spdlog::info("step {}: no actor on actor.work: demand heard yet; its {} draws go to the first ones heard", step,
                 draws.size());
  publish();
}

void WorkPlanner::refresh(const PeerWatch& peers) {
  const auto live = live_actors(peers);
  std::vector<uint64_t> orphaned;
  size_t left = 0;  // draws of actors that left
  for (auto it = order_.items.begin(); it != order_.items.end();) {
    std::vector<uint64_t> still;
    for (uint64_t d : it->draws)
      if (open_.count(d)) still.push_back(d);
    if (std::binary_search(live.begin(), live.end(), it->actor_id)) {
      ++it;
      continue;
    }
    if (!still.empty())
      spdlog::warn("step {}: {} stopped or fell silent with {} draw(s) open; they go to {}", order_.step, it->actor_id,
                   still.size(),
                   live.empty() ? "the next actor heard" : std::to_string(live.size()) + " live actor(s)");
    orphaned.insert(orphaned.end(), still.begin(), still.end());
    left += still.size();
    it = order_.items.erase(it);
  }
  // Draws nobody holds (none was heard when the step opened, or all holders left).
  std::set<uint64_t> held_draws;
  for (const auto& item : order_.items) held_draws.insert(item.draws.begin(), item.draws.end());
  for (uint64_t d : open_)
    if (!held_draws.count(d) && std::find(orphaned.begin(), orphaned.end(), d) == orphaned.end()) orphaned.push_back(d);
  reassigned_ += left;
  if (orphaned.empty() || live.empty()) return;
  std::sort(orphaned.begin(), orphaned.end());
  work::assign(order_.items, orphaned, live, dealt_ % live.size());
  dealt_ += orphaned.size();
  publish();
}

bool WorkPlanner::want(const TrajectoryGroup& g) {
  const auto d = work::draw_of(g.group_id);
  if (d && open_.erase(*d)) return true;
  ++unwanted_;
  if (unwanted_ == 1 || unwanted_ % 100 == 0)
    spdlog::warn(
        "group {} from {} is not for an open draw of step {} ({}): dropped; {} so far", g.group_id, g.actor_id,
        order_.step,
        d ? "a draw already received or of an older order" : "no draw in its id: is that actor on actor.work: static?",
        unwanted_);
  return false;
}

void WorkPlanner::publish() {
  order_.created_ns = dds_time();
  writer_.write(order_);
}

}  // namespace lfh::learner
