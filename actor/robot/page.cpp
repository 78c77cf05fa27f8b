#include "actor/robot/page.hpp"

#include <arpa/inet.h>
#include <httplib.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "common/data_files.hpp"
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

bool confirmed(const httplib::Request& req) {
  return req.has_param("confirm") && req.get_param_value("confirm") == "1";
}

// Compares in time independent of where the strings differ.
bool same_token(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

// Every IPv4 address of the host's interfaces, by interface name.
std::vector<std::pair<std::string, std::string>> interface_addresses() {
  std::vector<std::pair<std::string, std::string>> out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  for (ifaddrs* i = list; i; i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN];
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(i->ifa_addr)->sin_addr, text, sizeof text);
    out.emplace_back(i->ifa_name, text);
  }
  freeifaddrs(list);
  return out;
}

}  // namespace

std::string make_page_token() {
  std::random_device rd;
  std::string t;
  for (int i = 0; i < 4; ++i) {
    char part[9];
    std::snprintf(part, sizeof part, "%08x", rd());
    t += part;
  }
  return t;
}

std::string resolve_bind(const std::string& bind) {
  in_addr a{};
  if (inet_pton(AF_INET, bind.c_str(), &a) == 1) return bind;
  std::string names;
  for (const auto& [name, address] : interface_addresses()) {
    if (name == bind) return address;
    names += (names.empty() ? "" : ", ") + name;
  }
  throw Error("robot.page_bind '" + bind + "' is neither an IPv4 address nor an interface with one (here: " + names +
              ")");
}

std::vector<std::string> page_urls(const std::string& address, int port, const std::string& token) {
  const std::string tail = ":" + std::to_string(port) + "/?token=" + token;
  if (address != "0.0.0.0") return {"http://" + address + tail};
  std::vector<std::string> urls, loopback;
  for (const auto& [name, a] : interface_addresses())
    (a.rfind("127.", 0) == 0 ? loopback : urls).push_back("http://" + a + tail);
  urls.insert(urls.end(), loopback.begin(), loopback.end());
  return urls;
}

Page::Page(Desk& desk, const std::string& bind, int port, std::string token)
    : desk_(desk),
      token_(std::move(token)),
      server_(std::make_unique<httplib::Server>()),
      address_(resolve_bind(bind)) {
  if (token_.size() < 16) throw Error("robot page: the token must have at least 16 characters");
  const std::string html = read_file(data_dir(DataKind::Page) + "/index.html", "robot page");
  httplib::Server& s = *server_;
  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (req.path.rfind("/api/", 0) != 0 || req.path == "/api/estop") return httplib::Server::HandlerResponse::Unhandled;
    std::string given = req.get_header_value("X-LFH-Token");
    if (given.empty() && req.has_param("token")) given = req.get_param_value("token");
    if (same_token(given, token_)) return httplib::Server::HandlerResponse::Unhandled;
    res.status = 403;
    res.set_content(given.empty() ? "this page needs its token: open the URL the robot actor printed (…/?token=…)"
                                  : "wrong token: open the URL the robot actor printed at its start",
                    "text/plain");
    return httplib::Server::HandlerResponse::Handled;
  });
  s.Get("/", [html](const httplib::Request&, httplib::Response& res) { res.set_content(html, "text/html"); });
  s.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(desk_.state().dump(), "application/json");
  });
  s.Get(R"(/api/view/(\w+)\.jpg)", [this](const httplib::Request& req, httplib::Response& res) {
    const std::string camera = req.matches[1];
    uint64_t after = 0;
    if (req.has_param("after")) after = std::strtoull(req.get_param_value("after").c_str(), nullptr, 10);
    auto frame = desk_.view(camera);
    // A long poll: the next frame as soon as it exists, so the page follows the camera's rate.
    for (int i = 0; i < 200 && frame && frame->first <= after; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      frame = desk_.view(camera);
    }
    if (!frame) {
      res.status = 404;
      res.set_content("no frame from camera '" + camera + "' yet", "text/plain");
      return;
    }
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Frame", std::to_string(frame->first));
    res.set_content(std::string(frame->second.begin(), frame->second.end()), "image/jpeg");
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
  s.Post("/api/move_home", [this](const httplib::Request& req, httplib::Response& res) {
    answer(res, desk_.press_move_home(confirmed(req)));
  });
  s.Post("/api/recover", [this](const httplib::Request& req, httplib::Response& res) {
    answer(res, desk_.press_recover(confirmed(req)));
  });
  s.Post("/api/reward", [this](const httplib::Request& req, httplib::Response& res) {
    int episode = 0, success = 0;
    if (!int_param(req, "episode", episode) || !int_param(req, "success", success) || success < 0 || success > 2) {
      res.status = 400;
      res.set_content("a reward needs episode=<index> and success=0|1|2 (2: unsure)", "text/plain");
      return;
    }
    answer(res, success == 2 ? desk_.press_unsure(episode) : desk_.press_reward(episode, success == 1));
  });
  s.Post("/api/take_over", [this](const httplib::Request& req, httplib::Response& res) {
    int on = 0;
    if (!int_param(req, "on", on) || (on != 0 && on != 1)) {
      res.status = 400;
      res.set_content("take_over needs on=0|1", "text/plain");
      return;
    }
    answer(res, desk_.press_take_over(on == 1));
  });
  s.Post("/api/intervene", [this](const httplib::Request& req, httplib::Response& res) {
    HumanCommand c;
    c.source = "page";
    try {
      const char* axes[3] = {"dx", "dy", "dz"};
      for (int k = 0; k < 3; ++k) {
        const float v = std::stof(req.get_param_value(axes[k]));
        if (!std::isfinite(v)) throw std::invalid_argument("not finite");
        c.delta[k] = std::clamp(v, -1.f, 1.f);
      }
      c.close_gripper = req.get_param_value("grip") == "1";
    } catch (const std::exception&) {
      res.status = 400;
      res.set_content("intervene needs dx, dy, dz in [-1, 1] and grip=0|1", "text/plain");
      return;
    }
    desk_.human_command(c);
    answer(res, "");
  });
  s.Post("/api/publish",
         [this](const httplib::Request&, httplib::Response& res) { answer(res, desk_.press_publish()); });
  s.Post("/api/estop", [this](const httplib::Request& req, httplib::Response& res) {
    desk_.press_estop("page, " + req.remote_addr);
    answer(res, "");
  });
  s.Post("/api/release",
         [this](const httplib::Request&, httplib::Response& res) { answer(res, desk_.press_release()); });
  port_ = port == 0 ? s.bind_to_any_port(address_) : (s.bind_to_port(address_, port) ? port : -1);
  if (port_ < 0)
    throw Error("robot page: cannot listen on " + address_ + ":" + std::to_string(port) +
                " (in use? robot.page_port sets another; 0 takes any free one)");
  thread_ = std::thread([this] { server_->listen_after_bind(); });
}

Page::~Page() {
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace lfh::robot
