#include "relabeler/openai.hpp"

#include <curl/curl.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "common/data_files.hpp"
#include "common/video.hpp"
#include "common/error.hpp"
#include "common/file_io.hpp"
#include "relabeler/rules.hpp"
#include "relabeler/vlm_answer.hpp"
#include "tasks/grammar.hpp"

namespace lfh::relabeler {
namespace {

std::string fill(std::string t, const std::map<std::string, std::string>& v) {
  for (const auto& [k, s] : v)
    for (size_t p = t.find("{" + k + "}"); p != std::string::npos; p = t.find("{" + k + "}", p + s.size()))
      t.replace(p, k.size() + 2, s);
  return t;
}

std::string object_list(const TrajectoryGroup& g) {
  std::string s;
  for (const auto& o : g.scene_objects) s += (s.empty() ? "" : ", ") + o;
  for (const auto& f : g.fixture_joints) s += (s.empty() ? "" : ", ") + f;
  return s;
}

std::string key_of(const std::string& body) { return fnv1a64_hex(body); }

// A reply read into memory up to a limit: a server that sends more (a runaway stream, a hostile
// peer) is cut off there instead of growing the relabeler without bound.
struct Reply {
  std::string* body;
  size_t limit;
  bool over = false;
};

size_t collect(char* p, size_t size, size_t n, void* out) {
  auto* r = static_cast<Reply*>(out);
  if (r->body->size() + size * n > r->limit) {
    r->over = true;
    return 0;  // curl ends the transfer with CURLE_WRITE_ERROR
  }
  r->body->append(p, size * n);
  return size * n;
}

struct CurlInit {
  CurlInit() { curl_global_init(CURL_GLOBAL_DEFAULT); }
};

}  // namespace

std::string base64(const uint8_t* d, size_t n) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  for (size_t i = 0; i < n; i += 3) {
    const uint32_t v = (uint32_t(d[i]) << 16) | (i + 1 < n ? uint32_t(d[i + 1]) << 8 : 0) | (i + 2 < n ? d[i + 2] : 0);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += i + 1 < n ? t[(v >> 6) & 63] : '=';
    out += i + 2 < n ? t[v & 63] : '=';
  }
  return out;
}

std::string prompt_sections(std::string t, const std::map<std::string, bool>& keep, const std::string& file) {
  for (const auto& [name, on] : keep)
    for (size_t open = t.find("{?" + name + "}"); open != std::string::npos; open = t.find("{?" + name + "}", open)) {
      const std::string close_tag = "{/" + name + "}";
      const size_t close = t.find(close_tag, open);
      if (close == std::string::npos) throw Error("openai backend: " + file + ": {?" + name + "} is never closed");
      if (on) {
        t.erase(close, close_tag.size());
        t.erase(open, name.size() + 3);
      } else {
        t.erase(open, close + close_tag.size() - open);
      }
    }
  return t;
}

OpenAiBackend::OpenAiBackend(OpenAiConfig c, PromptParts parts) : config_(std::move(c)) {
  static CurlInit init;
  const std::string dir = data_dir(DataKind::Prompts);
  const std::string propose = config_.propose_prompt.empty() ? dir + "/propose.txt" : config_.propose_prompt;
  const std::string score = config_.score_prompt.empty() ? dir + "/score.txt" : config_.score_prompt;
  const std::map<std::string, bool> keep{
      {"objects", parts.objects}, {"nothing", parts.nothing}, {"unsure", parts.unsure}};
  propose_template_ = prompt_sections(read_file(propose, "openai backend: prompt file"), keep, propose);
  score_template_ = prompt_sections(read_file(score, "openai backend: prompt file"), keep, score);
  if (const char* k = std::getenv(config_.api_key_env.c_str())) api_key_ = k;
  if (config_.cassette == "replay") {
    std::ifstream in(config_.cassette_path);
    if (!in) throw Error("openai backend: cannot read cassette " + config_.cassette_path);
    int line_no = 0;
    for (std::string line; std::getline(in, line);) {
      ++line_no;
      if (line.empty()) continue;
      try {
        const auto j = nlohmann::json::parse(line);
        cassette_[j.at("key").get<std::string>()] = j.at("response").get<std::string>();
      } catch (const nlohmann::json::exception& e) {
        throw Error("cassette " + config_.cassette_path + ":" + std::to_string(line_no) + ": " + e.what());
      }
    }
    spdlog::info("openai backend: replaying {} answers from {}", cassette_.size(), config_.cassette_path);
  }
}

std::string OpenAiBackend::chat_body(const std::string& prompt,
                                     const std::vector<std::pair<const char*, std::string>>& media) const {
  nlohmann::ordered_json content = nlohmann::json::array();
  content.push_back({{"type", "text"}, {"text", prompt}});
  for (const auto& [type, url] : media) content.push_back({{"type", type}, {type, {{"url", url}}}});
  nlohmann::ordered_json j;
  j["model"] = config_.model;
  j["messages"] = nlohmann::json::array({{{"role", "user"}, {"content", content}}});
  j["temperature"] = config_.temperature;
  j["max_tokens"] = config_.max_tokens;
  return j.dump();
}

std::string OpenAiBackend::request_body(const std::string& prompt, const std::vector<const Image*>& frames) const {
  std::vector<std::pair<const char*, std::string>> media;
  for (const Image* f : frames)
    media.emplace_back("image_url", "data:image/jpeg;base64," + base64(f->data.data(), f->data.size()));
  return chat_body(prompt, media);
}

HttpResult OpenAiBackend::post(const std::string& body) const {
  HttpResult r;
  CURL* c = curl_easy_init();
  if (!c) {
    r.error = "curl_easy_init failed";
    return r;
  }
  curl_slist* headers = curl_slist_append(nullptr, "Content-Type: application/json");
  headers = curl_slist_append(headers, "Expect:");  // no 100-continue round trip before each body
  if (!api_key_.empty()) headers = curl_slist_append(headers, ("Authorization: Bearer " + api_key_).c_str());
  const std::string url = config_.base_url + "/chat/completions";
  curl_easy_setopt(c, CURLOPT_URL, url.c_str());
  curl_easy_setopt(c, CURLOPT_HTTPHEADER, headers);
  curl_easy_setopt(c, CURLOPT_POSTFIELDS, body.c_str());
  curl_easy_setopt(c, CURLOPT_POSTFIELDSIZE, static_cast<long>(body.size()));
  Reply reply{&r.body, static_cast<size_t>(config_.max_reply_bytes)};
  curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, collect);
  curl_easy_setopt(c, CURLOPT_WRITEDATA, &reply);
  curl_easy_setopt(c, CURLOPT_TIMEOUT_MS, static_cast<long>(config_.timeout_s * 1000));
  curl_easy_setopt(c, CURLOPT_NOSIGNAL, 1L);  // worker threads: no SIGALRM for timeouts
  const CURLcode rc = curl_easy_perform(c);
  if (reply.over) {
    r.too_large = true;
    r.body.clear();
    r.body.shrink_to_fit();
    r.error = url + " sent more than relabeler.openai.max_reply_bytes (" + std::to_string(config_.max_reply_bytes) +
              " bytes): cut off";
  } else if (rc == CURLE_OK) {
    curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, &r.status);
  } else {
    r.error = curl_easy_strerror(rc);
  }
  curl_slist_free_all(headers);
  curl_easy_cleanup(c);
  return r;
}

bool OpenAiBackend::chat(const std::string& body, std::string* response, std::string* error) {
  const std::string key = key_of(body);
  if (config_.cassette == "replay") {
    std::lock_guard lk(cassette_mu_);
    const auto it = cassette_.find(key);
    if (it == cassette_.end()) {
      *error = "request " + key + " is not in the cassette " + config_.cassette_path;
      return false;
    }
    *response = it->second;
    return true;
  }
  double wait = config_.backoff_s;
  for (int attempt = 0;; ++attempt) {
    const HttpResult r = post(body);
    if (r.status == 200) {
      *response = r.body;
      if (config_.cassette == "record") {
        std::lock_guard lk(cassette_mu_);
        std::ofstream out(config_.cassette_path, std::ios::app);
        out << nlohmann::json{{"key", key}, {"response", r.body}}.dump() << "\n";
      }
      return true;
    }
    if (r.too_large) {  // the same server would send the same again
      *error = r.error;
      return false;
    }
    const bool retry = r.status == 0 || r.status == 429 || r.status >= 500;
    const std::string what =
        r.status == 0 ? r.error : "HTTP " + std::to_string(r.status) + ": " + r.body.substr(0, 200);
    if (!retry || attempt >= config_.retries) {
      *error = config_.base_url + ": " + what + (attempt ? " (after " + std::to_string(attempt) + " retries)" : "");
      return false;
    }
    spdlog::warn("openai backend: {} (retry {} of {} in {:.1f} s)", what, attempt + 1, config_.retries, wait);
    std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    wait *= 2;
  }
}

std::string OpenAiBackend::video_request_body(const std::string& prompt, const std::vector<Image>& frames) const {
  const auto mp4 = video::encode_mp4(frames, config_.video_fps, std::filesystem::temp_directory_path().string());
  return chat_body(prompt, {{"video_url", "data:video/mp4;base64," + base64(mp4.data(), mp4.size())}});
}

Proposal OpenAiBackend::propose(const TrajectoryGroup& g, int anchor) {
  const auto& frames = g.trajectories.at(anchor).relabel_frames;
  std::vector<const Image*> pick;
  const size_t n = frames.size(), m = std::min<size_t>(n, static_cast<size_t>(config_.max_frames));
  for (size_t i = 0; i < m; ++i) pick.push_back(&frames[m == 1 ? 0 : i * (n - 1) / (m - 1)]);
  const std::string prompt = fill(
      propose_template_,
      {{"instruction", g.instruction}, {"objects", object_list(g)}, {"max_words", std::to_string(config_.max_words)}});
  Proposal p;
  std::string body, err, request;
  try {
    request = config_.media == "video" ? video_request_body(prompt, frames) : request_body(prompt, pick);
  } catch (const Error& e) {
    p.kind = Proposal::Kind::Failed;
    p.error = e.what();
    return p;
  }
  if (!chat(request, &body, &err)) {
    p.kind = Proposal::Kind::Failed;
    p.error = err;
    return p;
  }
  try {
    const auto vocab =
        config_.check_words ? tasks::vocabulary({g.scene_objects, g.fixture_joints}) : std::vector<std::string>{};
    p = parse_proposal(parse_chat_response(body), vocab, config_.max_words);
  } catch (const Error& e) {
    p.kind = Proposal::Kind::Failed;
    p.error = e.what();
  }
  return p;
}

Scores OpenAiBackend::score(const TrajectoryGroup& g, const std::string& instruction) {
  Scores s;
  for (size_t i = 0; i < g.trajectories.size(); ++i) {
    const auto& f = g.trajectories[i].relabel_frames;
    if (f.empty()) {
      s.failed = true;
      s.error = "trajectory " + std::to_string(i) + " has no relabeler frames";
      return s;
    }
    const std::string prompt = fill(score_template_, {{"hindsight", instruction}, {"objects", object_list(g)}});
    std::string body, err;
    ++s.queries;
    if (!chat(request_body(prompt, {&f.front(), &f.back()}), &body, &err)) {
      s.failed = true;
      s.error = "scoring trajectory " + std::to_string(i) + ": " + err;
      return s;
    }
    try {
      const ChatReply reply = parse_chat_response(body);
      const auto v = parse_verdict(reply, &err);
      if (!v) {
        s.failed = true;
        s.error = "scoring trajectory " + std::to_string(i) + ": " + err;
        return s;
      }
      s.rewards.push_back(*v);
    } catch (const Error& e) {
      s.failed = true;
      s.error = "scoring trajectory " + std::to_string(i) + ": " + e.what();
      return s;
    }
  }
  return s;
}

Proposal OpenAiBackend::rephrase(const TrajectoryGroup& g) { return grammar_rephrase(g); }

}  // namespace lfh::relabeler
