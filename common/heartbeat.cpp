#include "common/heartbeat.hpp"

#include <dds/dds.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

namespace lfh {

Heartbeat::Heartbeat(Participant& p, std::string experiment, std::string role, std::string process_id,
                     std::chrono::milliseconds period)
    : writer_(p), period_(period) {
  status_.experiment = std::move(experiment);
  status_.role = std::move(role);
  status_.process_id = std::move(process_id);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  status_.host = host;
  status_.pid = static_cast<int32_t>(getpid());
  status_.incarnation = process_incarnation();
  status_.started_ns = process_started_ns();
  thread_ = std::thread([this] { run(); });
}

Heartbeat::~Heartbeat() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    if (status_.state != ProcessState::Failed) status_.state = ProcessState::Stopped;
  }
  wake_.notify_all();
  thread_.join();
  try {
    writer_.write(snapshot());
  } catch (const std::exception& e) {
    spdlog::warn("last heartbeat not sent: {}", e.what());
  }
}

void Heartbeat::set_state(ProcessState s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status_.state = s;
  }
  wake_.notify_all();  // a state change is published at once
}

void Heartbeat::set_counter(const std::string& name, double value) {
  std::lock_guard<std::mutex> lock(mutex_);
  counters_[name] = value;
}

void Heartbeat::set_error(const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  status_.last_error = message;
}

Status Heartbeat::snapshot() {
  std::lock_guard<std::mutex> lock(mutex_);
  status_.seq++;
  status_.time_ns = dds_time();
  status_.counters.clear();
  for (const auto& [k, v] : counters_) status_.counters.push_back({k, v});
  return status_;
}

void Heartbeat::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    lock.unlock();
    try {
      writer_.write(snapshot());
    } catch (const std::exception& e) {
      spdlog::warn("heartbeat: {}", e.what());
    }
    lock.lock();
    wake_.wait_for(lock, period_);
  }
}

}  // namespace lfh
