// The relabeling service: groups are queued as they arrive and answered by worker threads
// (backend calls in flight up to `concurrency`). The queue is bounded: when it is full the
// oldest waiting group is answered BACKEND_FAILED (and counted), so a slow backend slows
// relabeling, never the actors or the learner. Every group submitted gets exactly one answer,
// also when the service stops.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "relabeler/backend.hpp"
#include "relabeler/rules.hpp"

namespace lfh::relabeler {

struct ServiceStats {
  uint64_t submitted = 0, answered = 0, dropped = 0, queries = 0;
  std::map<std::string, uint64_t> outcomes;  // by status name
  size_t queue_depth = 0, in_flight = 0;
  // Seconds, over the last `latency_samples` answered groups (at most the service's latency
  // window: a relabeler that runs for weeks keeps a bounded record, and the recent latencies).
  double latency_p50 = 0, latency_p90 = 0, latency_p99 = 0;
  size_t latency_samples = 0;
};

class Service {
 public:
  // Called from worker threads with the answer and the group it answers.
  using Publish = std::function<void(const HindsightGroup&, const TrajectoryGroup&)>;
  Service(Backend& backend, Rules rules, int concurrency, int queue_limit, std::string relabeler_id, Publish publish,
          size_t latency_window = 4096);
  ~Service();  // stop()
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  void submit(TrajectoryGroup g);
  // Waits for the groups being relabeled, answers the waiting ones BACKEND_FAILED, joins the workers.
  void stop();
  // Blocks until nothing is queued or in flight (tests, evaluate).
  void drain();
  ServiceStats stats() const;

 private:
  void work();
  void answer(HindsightGroup h, const TrajectoryGroup& g, double latency_s);

  Backend& backend_;
  Rules rules_;
  size_t queue_limit_;
  std::string id_;
  Publish publish_;
  mutable std::mutex mu_;
  std::condition_variable cv_, idle_;
  std::deque<std::pair<TrajectoryGroup, std::chrono::steady_clock::time_point>> queue_;
  size_t in_flight_ = 0;
  bool stopping_ = false;
  ServiceStats stats_;
  std::vector<double> latencies_;  // a ring of the last latency_window_ answers
  size_t latency_window_;
  size_t latency_next_ = 0;
  std::vector<std::thread> workers_;
};

}  // namespace lfh::relabeler
