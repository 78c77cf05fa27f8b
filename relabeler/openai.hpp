// The `openai` backend: any OpenAI-compatible chat-completions server serving a VLM (vLLM,
// SGLang, llama.cpp's server). Frames go as base64 JPEG image parts; prompts are template
// files ({instruction}, {objects}, {hindsight}) (or, with media: video, the anchor's frames as
// one mp4 part; scoring always sends the first and the last frame); requests have a timeout and are retried with
// back-off on 429, 5xx and connection errors. A cassette records every request's key and its
// response, or replays them without a server, so a relabeling run can be reproduced.
#pragma once

#include <map>
#include <mutex>
#include <string>

#include "common/config.hpp"
#include "relabeler/backend.hpp"

namespace lfh::relabeler {

struct HttpResult {
  long status = 0;  // 0: no HTTP answer (connection error, timeout)
  std::string body;
  std::string error;       // curl's message when status is 0
  bool too_large = false;  // the reply passed relabeler.openai.max_reply_bytes: cut off, never retried
};

// A prompt template with each marked section "{?name}...{/name}" kept (markers removed) or cut
// as `keep` says; throws lfh::Error naming `file` for a section opened and never closed.
std::string prompt_sections(std::string text, const std::map<std::string, bool>& keep, const std::string& file);

class OpenAiBackend : public Backend {
 public:
  // Throws lfh::Error for an unreadable prompt file or a cassette that cannot be opened.
  explicit OpenAiBackend(OpenAiConfig config, PromptParts parts = {});
  std::string name() const override { return "openai:" + config_.model; }
  Proposal propose(const TrajectoryGroup& group, int anchor) override;
  Scores score(const TrajectoryGroup& group, const std::string& instruction) override;
  Proposal rephrase(const TrajectoryGroup& group) override;

  // The request body for a prompt and JPEG frames (exposed for tests).
  std::string request_body(const std::string& prompt, const std::vector<const Image*>& frames) const;
  // The same with every frame in one mp4 video part (media: video).
  std::string video_request_body(const std::string& prompt, const std::vector<Image>& frames) const;

 private:
  // A one-message chat request: the prompt, then one part per (type, data URL).
  std::string chat_body(const std::string& prompt, const std::vector<std::pair<const char*, std::string>>& media) const;
  // The content of the answer, or an error text (after the retries).
  bool chat(const std::string& body, std::string* response, std::string* error);
  HttpResult post(const std::string& body) const;

  OpenAiConfig config_;
  std::string propose_template_, score_template_;
  std::string api_key_;
  std::mutex cassette_mu_;
  std::map<std::string, std::string> cassette_;  // key -> response body
};

std::string base64(const uint8_t* data, size_t size);

}  // namespace lfh::relabeler
