// The robot actor's web page (cpp-httplib): index.html and a small JSON API over the Desk.
//   GET  /                         the page (no secrets in it)
//   GET  /api/state                the Desk's state
//   GET  /api/view/<camera>.jpg    the newest frame; ?after=N waits (up to 2 s) for one newer than N
//   GET  /api/video/<i>.mp4        episode i's video (H.264)
//   POST /api/reset_done, /api/move_home (confirm=1), /api/recover (confirm=1),
//        /api/reward (episode, success=0|1|2: 2 unsure), /api/publish, /api/release, /api/estop,
//        /api/take_over (on=0|1), /api/intervene (dx, dy, dz in [-1, 1], grip=0|1)
// Every request under /api/ needs the page's token (header X-LFH-Token, or token=… in the query
// or the form) but the emergency stop: anyone who can reach the page may stop the arm, since a
// stop never makes it less safe and a person beside the arm must be able to press it from a
// page that lost its token (docs/LAB.md). A refused press answers 409 with the reason, a
// missing or wrong token 403. Served on its own threads; it never touches the robot except
// through Desk::press_estop's halt.
#pragma once

#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "actor/robot/desk.hpp"

namespace httplib {
class Server;
}

namespace lfh::robot {

// A fresh random token (32 hex digits) for a page.
std::string make_page_token();
// The address to bind for `bind`: an IPv4 address as it is, or the first IPv4 address of the
// network interface of that name ("eth1"). Throws lfh::Error naming it when there is none.
std::string resolve_bind(const std::string& bind);
// The URLs a person can open for a page bound to `address`: itself, or for 0.0.0.0 every
// interface's IPv4 address, loopback last.
std::vector<std::string> page_urls(const std::string& address, int port, const std::string& token);

class Page {
 public:
  // Binds at once; throws lfh::Error naming the address when it cannot.
  Page(Desk& desk, const std::string& bind, int port, std::string token);
  ~Page();
  int port() const { return port_; }
  const std::string& address() const { return address_; }

 private:
  Desk& desk_;
  std::string token_;
  std::unique_ptr<httplib::Server> server_;
  std::string address_;
  int port_;
  std::thread thread_;
};

}  // namespace lfh::robot
