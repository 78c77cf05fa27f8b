// The Status heartbeat every lfh process publishes, about once a second, from its first day.
#pragma once

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "common/topics.hpp"

namespace lfh {

class Heartbeat {
 public:
  Heartbeat(Participant& p, std::string experiment, std::string role, std::string process_id,
            std::chrono::milliseconds period = std::chrono::milliseconds(1000));
  // Publishes a last Status (STOPPED, unless FAILED was set) and stops the thread.
  ~Heartbeat();
  Heartbeat(const Heartbeat&) = delete;
  Heartbeat& operator=(const Heartbeat&) = delete;

  void set_state(ProcessState s);
  void set_counter(const std::string& name, double value);
  void set_error(const std::string& message);  // last_error; does not change the state

 private:
  void run();
  Status snapshot();

  Writer<Status> writer_;
  Status status_;
  std::chrono::milliseconds period_;
  std::map<std::string, double> counters_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace lfh
