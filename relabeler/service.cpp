#include "relabeler/service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "common/dds.hpp"
#include "common/error.hpp"

namespace lfh::relabeler {
namespace {

// q-quantile of values sorted ascending (nearest rank below).
double percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  return sorted[static_cast<size_t>(
      std::min<double>(sorted.size() - 1, std::floor(q * static_cast<double>(sorted.size()))))];
}

}  // namespace

Service::Service(Backend& backend, Rules rules, int concurrency, int queue_limit, std::string relabeler_id,
                 Publish publish, size_t latency_window)
    : backend_(backend),
      rules_(std::move(rules)),
      queue_limit_(static_cast<size_t>(std::max(1, queue_limit))),
      id_(std::move(relabeler_id)),
      publish_(std::move(publish)),
      latency_window_(std::max<size_t>(1, latency_window)) {
  for (int i = 0; i < std::max(1, concurrency); ++i) workers_.emplace_back([this] { work(); });
}

Service::~Service() { stop(); }

void Service::submit(TrajectoryGroup g) {
  std::optional<TrajectoryGroup> dropped;
  {
    std::lock_guard lk(mu_);
    ++stats_.submitted;
    if (queue_.size() >= queue_limit_) {
      dropped = std::move(queue_.front().first);
      queue_.pop_front();
      ++stats_.dropped;
    }
    queue_.emplace_back(std::move(g), std::chrono::steady_clock::now());
  }
  cv_.notify_one();
  if (dropped) {
    spdlog::warn("relabel queue full ({} groups): group {} answered BACKEND_FAILED unrelabeled", queue_limit_,
                 dropped->group_id);
    answer(failed_answer(*dropped, rules_, backend_.name(), id_,
                         "dropped from the full relabel queue (" + std::to_string(queue_limit_) + " waiting)"),
           *dropped, 0.0);
  }
}

void Service::work() {
  for (;;) {
    TrajectoryGroup g;
    std::chrono::steady_clock::time_point queued;
    {
      std::unique_lock lk(mu_);
      cv_.wait(lk, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;  // waiting groups are answered by stop()
      g = std::move(queue_.front().first);
      queued = queue_.front().second;
      queue_.pop_front();
      ++in_flight_;
    }
    HindsightGroup h;
    try {
      h = relabel(g, backend_, rules_, id_);
    } catch (const std::exception& e) {
      // A backend error must not kill the service: the group is answered, the error logged.
      spdlog::error("relabeling group {} failed: {}", g.group_id, e.what());
      h = failed_answer(g, rules_, backend_.name(), id_, e.what());
    }
    if (h.status == HindsightStatus::BackendFailed && !h.error.empty())
      spdlog::warn("group {}: BACKEND_FAILED: {}", g.group_id, h.error);
    answer(std::move(h), g, std::chrono::duration<double>(std::chrono::steady_clock::now() - queued).count());
    {
      std::lock_guard lk(mu_);
      --in_flight_;
    }
    idle_.notify_all();
  }
}

void Service::answer(HindsightGroup h, const TrajectoryGroup& g, double latency_s) {
  h.latency_s = latency_s;
  h.created_ns = dds_time();
  try {
    publish_(h, g);
  } catch (const std::exception& e) {
    spdlog::error("publishing the answer for group {} failed: {}", h.group_id, e.what());
  }
  std::lock_guard lk(mu_);
  ++stats_.answered;
  ++stats_.outcomes[to_string(h.status)];
  stats_.queries += h.queries;
  if (h.status == HindsightStatus::NotSelected) return;
  if (latencies_.size() < latency_window_) {
    latencies_.push_back(latency_s);
  } else {
    latencies_[latency_next_] = latency_s;
    latency_next_ = (latency_next_ + 1) % latency_window_;
  }
}

void Service::drain() {
  std::unique_lock lk(mu_);
  idle_.wait(lk, [&] { return queue_.empty() && in_flight_ == 0; });
}

void Service::stop() {
  std::deque<std::pair<TrajectoryGroup, std::chrono::steady_clock::time_point>> left;
  {
    std::lock_guard lk(mu_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
    left.swap(queue_);
  }
  cv_.notify_all();
  for (auto& w : workers_) w.join();  // in-flight groups finish and are answered
  workers_.clear();
  for (auto& [g, t] : left)
    answer(failed_answer(g, rules_, backend_.name(), id_, "the relabeler stopped before relabeling it"), g, 0.0);
}

ServiceStats Service::stats() const {
  std::lock_guard lk(mu_);
  ServiceStats s = stats_;
  s.queue_depth = queue_.size();
  s.in_flight = in_flight_;
  std::vector<double> sorted = latencies_;
  std::sort(sorted.begin(), sorted.end());
  s.latency_p50 = percentile(sorted, 0.5);
  s.latency_p90 = percentile(sorted, 0.9);
  s.latency_p99 = percentile(sorted, 0.99);
  s.latency_samples = sorted.size();
  return s;
}

}  // namespace lfh::relabeler
