#include "common/config_check.hpp"

#include <arpa/inet.h>
#include <netdb.h>

#include <filesystem>
#include <regex>

#include "common/config_node.hpp"
#include "common/data_files.hpp"
#include "common/dds.hpp"

namespace lfh {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void refuse(const Config& c, const std::string& key, const std::string& why) {
  throw config::ConfigError(c.source + ": '" + key + "' " + why);
}

void need_file(const Config& c, const std::string& key, const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!fs::exists(path, ec)) refuse(c, key, "is '" + path + "', which does not exist (" + what + ")");
}

// A peer or host named rather than given as an address must resolve, or Cyclone says so only on
// its own stderr and the process waits for peers it can never reach.
void resolvable(const Config& c, const std::string& key, const std::vector<std::string>& names) {
  for (const auto& n : names) {
    in_addr a4{};
    in6_addr a6{};
    if (inet_pton(AF_INET, n.c_str(), &a4) == 1 || inet_pton(AF_INET6, n.c_str(), &a6) == 1) continue;
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    addrinfo* res = nullptr;
    const int rc = getaddrinfo(n.c_str(), nullptr, &hints, &res);
    if (res) freeaddrinfo(res);
    if (rc != 0) refuse(c, key, "names '" + n + "', which does not resolve (" + gai_strerror(rc) + ")");
  }
}

// The first IPv4 address a host name resolves to ("" when it does not).
std::string address_of(const std::string& name) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* res = nullptr;
  std::string out;
  if (getaddrinfo(name.c_str(), nullptr, &hints, &res) == 0 && res) {
    char text[INET_ADDRSTRLEN];
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr, text, sizeof text);
    out = text;
  }
  if (res) freeaddrinfo(res);
  return out;
}

void transport(const Config& c, const std::string& role) {
  const TransportConfig& t = c.transport;
  resolvable(c, "transport.peers", t.peers);
  resolvable(c, "transport.hosts", t.hosts);
  // A host named where its name resolves to loopback (Debian's "127.0.1.1 <hostname>" line)
  // beside hosts that are not: the others could never reach it.
  std::vector<std::pair<std::string, std::string>> looped;
  bool other = false;
  for (const auto& h : t.hosts) {
    const std::string a = address_of(h);
    if (a.rfind("127.", 0) == 0)
      looped.emplace_back(h, a);
    else if (!a.empty())
      other = true;
  }
  if (!looped.empty() && other)
    refuse(c, "transport.hosts",
           "names '" + looped.front().first + "', which resolves to " + looped.front().second +
               " (loopback) beside hosts that do not: give its address on the cluster's network");
  if (!t.cyclone_config.empty() && t.cyclone_config != "env")
    need_file(c, "transport.cyclone_config", t.cyclone_config, "a Cyclone XML file, \"env\" or \"\"");
  if (t.security.enabled()) {
    SecurityConfig s = t.security;
    if (s.identity.empty()) s.identity = security_identity_for(role);
    try {
      check_security_files(s);
    } catch (const Error& e) {
      throw config::ConfigError(c.source + ": " + e.what() + " (identity '" + s.identity + "')");
    }
  }
}

void suite(const Config& c) {
  if (const std::string why = suite_missing(c.actor.suite); !why.empty())
    refuse(c, "actor.suite", "is '" + c.actor.suite + "': " + why);
}

void learner(const Config& c) {
  const LearnerConfig& l = c.learner;
  if (l.micro_batch > l.global_batch)
    refuse(c, "learner.micro_batch",
           "(" + std::to_string(l.micro_batch) + ") is above 'learner.global_batch' (" +
               std::to_string(l.global_batch) + "): an optimizer step would take less than one micro batch");
  if (c.actor.k < 2)
    refuse(c, "actor.k",
           "is " + std::to_string(c.actor.k) +
               ": the learner trains groups of K >= 2 rollouts (GRPO learns from the spread in a group)");
}

void relabeler(const Config& c) {
  const RelabelerConfig& r = c.relabeler;
  if (r.backend != "openai") return;
  const OpenAiConfig& a = r.openai;
  static const std::regex url(R"(^https?://[^/\s:]+(:[0-9]+)?(/\S*)?$)");
  if (!std::regex_match(a.base_url, url))
    refuse(c, "relabeler.openai.base_url", "is '" + a.base_url + "': expected http(s)://host[:port][/path]");
  for (const auto& [key, path] : {std::pair{"relabeler.openai.propose_prompt", a.propose_prompt},
                                  {"relabeler.openai.score_prompt", a.score_prompt}})
    if (!path.empty()) need_file(c, key, path, "a prompt template");
  if (a.cassette == "replay") need_file(c, "relabeler.openai.cassette_path", a.cassette_path, "the cassette to replay");
}

void robot(const Config& c) {
  const RobotConfig& r = c.robot;
  if (!r.page_token_file.empty()) need_file(c, "robot.page_token_file", r.page_token_file, "the page's token");
  if (!r.teleop_device.empty()) need_file(c, "robot.teleop_device", r.teleop_device, "an evdev device");
  for (const auto& [key, source] :
       {std::pair{"robot.cameras.third_person", r.cameras.third_person}, {"robot.cameras.wrist", r.cameras.wrist}}) {
    const bool file_like = source.find('/') != std::string::npos && source.find("://") == std::string::npos;
    if (file_like) need_file(c, key, source, "a camera device or video file");
    if (source == "sim" && r.backend != "sim")
      refuse(c, key, "is 'sim', the simulated camera: the " + r.backend + " backend needs a device, URL or file");
  }
  if (r.k < 2) refuse(c, "robot.k", "is " + std::to_string(r.k) + ": a group needs K >= 2 episodes");
}

}  // namespace

void check_for_role(const Config& c, const std::string& role) {
  transport(c, role);
  if (role == "learner") {
    learner(c);
    suite(c);
  } else if (role == "actor") {
    suite(c);
  } else if (role == "relabeler") {
    relabeler(c);
  } else if (role == "robot") {
    suite(c);
    robot(c);
  }
}

void check_for_roles(const Config& c, const std::vector<std::string>& roles) {
  for (const auto& r : roles) check_for_role(c, r);
}

std::string suite_missing(const std::string& name_or_path) {
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return "";
  const std::string dir = data_dir(DataKind::Tasks) + "/suites";
  if (fs::is_regular_file(dir + "/" + name_or_path + ".yaml", ec)) return "";
  return "neither a suite of " + dir + " nor a file";
}

}  // namespace lfh
