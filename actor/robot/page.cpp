#include "actor/robot/page.hpp"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <filesystem>

#include "common/error.hpp"
#include "common/file_io.hpp"

namespace lfh::robot {
namespace {

// A press's result: 200, or 409 with why it did nothing.
void answer(httplib::Response& res, const std::string& refused) {
  res.status = refused.empty() ? 200 : 409;
  res.set_content(refused.empty() ? "ok" : refused, "text/plain");
}

bool int_param(const httplib::Request& req, const char* name, int& out) {
  if (!req.has_param(name)) return false;
  try {
    out = std::stoi(req.get_param_value(name));
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

Page::Page(Desk& desk, const std::string& bind, int port) : desk_(desk), server_(std::make_unique<httplib::Server>()) {
  const std::string html = read_file(std::string(LFH_ROBOT_PAGE_DIR) + "/index.html", "robot page");
  httplib::Server& s = *server_;
  s.Get("/", [html](const httplib::Request&, httplib::Response& res) { res.set_content(html, "text/html"); });
  s.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(desk_.state().dump(), "application/json");
  });
  s.Get(R"(/api/view/(\w+)\.jpg)", [this](const httplib::Request& req, httplib::Response& res) {
    const auto jpg = desk_.view(req.matches[1]);
    if (!jpg) {
      res.status = 404;
      res.set_content("no frame from camera '" + std::string(req.matches[1]) + "' yet", "text/plain");
      return;
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(std::string(jpg->begin(), jpg->end()), "image/jpeg");
  });
  s.Get(R"(/api/video/(\d+)\.mp4)", [this](const httplib::Request& req, httplib::Response& res) {
    const std::string path = desk_.video(std::stoi(req.matches[1]));
    if (path.empty() || !std::filesystem::is_regular_file(path)) {
      res.status = 404;
      res.set_content("no video of episode " + std::string(req.matches[1]), "text/plain");
      return;
    }
    res.set_content(read_file(path, "robot page"), "video/mp4");
  });
  s.Post("/api/reset_done",
         [this](const httplib::Request&, httplib::Response& res) { answer(res, desk_.press_reset_done()); });
  s.Post("/api/reward", [this](const httplib::Request& req, httplib::Response& res) {
    int episode = 0, success = 0;
    if (!int_param(req, "episode", episode) || !int_param(req, "success", success) || (success != 0 && success != 1)) {
      res.status = 400;
      res.set_content("a reward needs episode=<index> and success=0|1", "text/plain");
      return;
    }
    answer(res, desk_.press_reward(episode, success == 1));
  });
  s.Post("/api/publish",
         [this](const httplib::Request&, httplib::Response& res) { answer(res, desk_.press_publish()); });
  s.Post("/api/estop", [this](const httplib::Request& req, httplib::Response& res) {
    desk_.press_estop("page, " + req.remote_addr);
    answer(res, "");
  });
  s.Post("/api/release",
         [this](const httplib::Request&, httplib::Response& res) { answer(res, desk_.press_release()); });
  port_ = port == 0 ? s.bind_to_any_port(bind) : (s.bind_to_port(bind, port) ? port : -1);
  if (port_ < 0)
    throw Error("robot page: cannot listen on " + bind + ":" + std::to_string(port) +
                " (in use? robot.page_port sets another; 0 takes any free one)");
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  spdlog::info("robot page: http://{}:{}/", bind, port_);
}

Page::~Page() {
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace lfh::robot
