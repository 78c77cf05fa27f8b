#include "actor/work_queue.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "common/work.hpp"

namespace lfh::actor {

WorkQueue::WorkQueue(Participant& p, std::string experiment, std::string actor_id)
    : reader_(p), experiment_(std::move(experiment)), actor_id_(std::move(actor_id)) {}

void WorkQueue::poll(std::chrono::milliseconds timeout) {
  for (auto& o : reader_.take(timeout, 8)) accept(std::move(o));
}

void WorkQueue::accept(WorkOrder&& o) {
  std::string why;
  if (o.experiment != experiment_)
    why = "of experiment '" + o.experiment + "', not '" + experiment_ + "'";
  else if (have_ && o.created_ns < order_.created_ns)
    why = "created before the order in hand (step " + std::to_string(order_.step) + ")";
  if (!why.empty()) {
    ++refused_;
    if (refused_ == 1 || refused_ % 100 == 0)
      spdlog::error("refused a WorkOrder for step {} from {} {}; {} refused so far", o.step, o.learner_id, why,
                    refused_);
    return;
  }
  if (have_ && o.learner_started_ns != order_.learner_started_ns) {
    spdlog::info("work order from a restarted learner ({}): its draws are rolled afresh", o.learner_id);
    done_.clear();
  }
  if (have_ && o.step == order_.step && o.learner_started_ns == order_.learner_started_ns) {
    // A draw given back to this actor (it was silent, the draw went elsewhere, then returned)
    // is rolled again: the learner has not received it.
    const auto before = work::draws_for(order_, actor_id_);
    for (uint64_t d : work::draws_for(o, actor_id_))
      if (std::find(before.begin(), before.end(), d) == before.end()) done_.erase(d);
  }
  if (!have_ || o.step != order_.step) {
    // Draws of finished steps are never ordered again by this learner: forget them.
    const uint64_t first = work::first_draw(o.step);
    done_.erase(done_.begin(), done_.lower_bound(first > work::kDrawsPerStep ? first - work::kDrawsPerStep : 0));
  }
  order_ = std::move(o);
  have_ = true;
}

std::optional<Job> WorkQueue::next() const {
  if (!have_) return std::nullopt;
  for (uint64_t d : work::draws_for(order_, actor_id_))
    if (!done_.count(d)) return Job{d, order_.step, order_.min_version, order_.learner_started_ns};
  return std::nullopt;
}

}  // namespace lfh::actor
