// lfh-vlm-stub: an OpenAI-compatible chat-completions server with scripted answers, latency
// and faults, for the tests of the `openai` relabeler backend and for `lfh-bench relabeler`.
//
// Script (JSON): {"rules": [{"contains": "text in the request", "content": "...",
//   "reasoning_content" | "reasoning": "...", "status": 200, "raw": "a non-JSON body",
//   "delay_ms": 0, "times": 0, "pad_bytes": 0, "endless": false}]}. `pad_bytes` pads the answer's
// content with that many spaces (a huge reply); `endless` streams a reply that never ends (the
// client must cut it off). The first rule whose `contains` occurs in the request body and
// that has uses left (times 0 = unlimited) answers; `contains` is matched against the decoded
// text parts and image URLs of the messages. No match: HTTP 400 naming the problem.
#include <httplib.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <thread>

#include "common/error.hpp"
#include "common/process.hpp"
#include "common/shutdown.hpp"

namespace {

using namespace lfh;

struct Rule {
  std::string contains, content, reasoning_field, reasoning, raw;
  int status = 200, delay_ms = 0, times = 0, used = 0;
  int64_t pad_bytes = 0;
  bool endless = false;
};

std::vector<Rule> load_script(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("lfh-vlm-stub: cannot read script " + path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error("lfh-vlm-stub: " + path + ": " + e.what());
  }
  std::vector<Rule> rules;
  for (const auto& r : j.at("rules")) {
    Rule x;
    x.contains = r.value("contains", "");
    x.content = r.value("content", "");
    for (const char* f : {"reasoning_content", "reasoning"})
      if (r.contains(f)) {
        x.reasoning_field = f;
        x.reasoning = r[f].get<std::string>();
      }
    x.raw = r.value("raw", "");
    x.status = r.value("status", 200);
    x.delay_ms = r.value("delay_ms", 0);
    x.times = r.value("times", 0);
    x.pad_bytes = r.value("pad_bytes", int64_t{0});
    x.endless = r.value("endless", false);
    rules.push_back(x);
  }
  return rules;
}

// What rules match against: the messages' text parts and image URLs, decoded from the JSON
// (so a rule can quote the prompt as written); the raw body when it is not JSON.
std::string request_text(const std::string& body) {
  try {
    const auto j = nlohmann::json::parse(body);
    std::string out;
    for (const auto& m : j.at("messages")) {
      const auto& c = m.at("content");
      if (c.is_string())
        out += c.get<std::string>() + "\n";
      else
        for (const auto& part : c) {
          if (part.contains("text")) out += part["text"].get<std::string>() + "\n";
          for (const char* media : {"image_url", "video_url"})
            if (part.contains(media)) out += part[media].value("url", "") + "\n";
        }
    }
    return out;
  } catch (const nlohmann::json::exception&) {
    return body;
  }
}

int body(int argc, char** argv) {
  CLI::App app{"lfh-vlm-stub: scripted OpenAI-compatible chat-completions server"};
  ProcessOptions po;
  add_process_options(app, po);
  std::string script, log_path, host = "127.0.0.1";
  int port = 0, latency_ms = 0, threads = 64;
  app.add_option("--script", script, "JSON rules (see the header of tools/vlm_stub.cpp)")->required();
  app.add_option("--port", port, "TCP port (0: any free one, printed on stdout)");
  app.add_option("--host", host, "address to bind");
  app.add_option("--latency-ms", latency_ms, "added to every answer");
  app.add_option("--threads", threads, "requests served at once");
  app.add_option("--log", log_path, "append every request body as one JSON line");
  CLI11_PARSE(app, argc, argv);
  start_process("vlm-stub", po);
  auto rules = load_script(script);
  std::mutex mu;
  std::ofstream log;
  if (!log_path.empty()) log.open(log_path, std::ios::app);
  std::atomic<uint64_t> served{0};

  httplib::Server server;
  server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  server.Post("/v1/chat/completions", [&](const httplib::Request& req, httplib::Response& res) {
    Rule rule;
    bool found = false;
    const std::string haystack = request_text(req.body);
    {
      std::lock_guard lk(mu);
      if (log.is_open()) log << req.body << "\n" << std::flush;
      for (auto& r : rules)
        if ((r.times == 0 || r.used < r.times) && haystack.find(r.contains) != std::string::npos) {
          ++r.used;
          rule = r;
          found = true;
          break;
        }
    }
    if (latency_ms + rule.delay_ms > 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(latency_ms + rule.delay_ms));
    ++served;
    if (!found) {
      res.status = 400;
      res.set_content(R"({"error": "lfh-vlm-stub: no rule matches this request"})", "application/json");
      return;
    }
    res.status = rule.status;
    if (rule.endless) {  // a JSON reply that never ends, 64 KiB at a time, until the client hangs up
      res.set_chunked_content_provider("application/json", [](size_t offset, httplib::DataSink& sink) {
        static const std::string chunk(64 << 10, ' ');
        static const std::string head = R"({"choices": [{"message": {"content": ")";
        if (offset == 0) sink.write(head.data(), head.size());
        return sink.write(chunk.data(), chunk.size());
      });
      return;
    }
    if (!rule.raw.empty()) {
      res.set_content(rule.raw, "application/json");
      return;
    }
    nlohmann::json msg = {{"role", "assistant"},
                          {"content", rule.content + std::string(static_cast<size_t>(rule.pad_bytes), ' ')}};
    if (!rule.reasoning_field.empty()) msg[rule.reasoning_field] = rule.reasoning;
    const nlohmann::json out = {{"id", "stub-" + std::to_string(served.load())},
                                {"object", "chat.completion"},
                                {"choices", {{{"index", 0}, {"message", msg}, {"finish_reason", "stop"}}}}};
    res.set_content(out.dump(), "application/json");
  });
  if (port == 0)
    port = server.bind_to_any_port(host.c_str());
  else if (!server.bind_to_port(host.c_str(), port))
    throw Error("lfh-vlm-stub: cannot bind " + host + ":" + std::to_string(port));
  if (port <= 0) throw Error("lfh-vlm-stub: cannot bind a port on " + host);
  std::printf("listening on http://%s:%d/v1\n", host.c_str(), port);
  std::fflush(stdout);
  std::thread stopper([&] {
    while (!shutdown::requested()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    server.stop();
  });
  server.listen_after_bind();
  shutdown::request();
  stopper.join();
  spdlog::info("served {} requests", served.load());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-vlm-stub", body, argc, argv); }
