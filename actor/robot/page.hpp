// The robot actor's web page (cpp-httplib): index.html and a small JSON API over the Desk.
//   GET  /                       the page          GET /api/state     the Desk's state
//   GET  /api/view/<camera>.jpg  the newest frame  GET /api/video/<i>.mp4  episode i's video
//   POST /api/reset_done, /api/reward (episode, success), /api/publish, /api/estop, /api/release
// A refused press answers 409 with the reason. Served on its own threads; it never touches the
// robot except through Desk::press_estop's halt.
#pragma once

#include <memory>
#include <string>
#include <thread>

#include "actor/robot/desk.hpp"

namespace httplib {
class Server;
}

namespace lfh::robot {

class Page {
 public:
  // Binds at once; throws lfh::Error naming the address when it cannot.
  Page(Desk& desk, const std::string& bind, int port);
  ~Page();
  int port() const { return port_; }

 private:
  Desk& desk_;
  std::unique_ptr<httplib::Server> server_;
  int port_;
  std::thread thread_;
};

}  // namespace lfh::robot
