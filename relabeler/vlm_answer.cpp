#include "relabeler/vlm_answer.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <sstream>

#include "common/error.hpp"
#include "tasks/grammar.hpp"

namespace lfh::relabeler {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n\"'");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n\"'.");
  return s.substr(b, e - b + 1);
}

std::string clip(const std::string& s, size_t n = 300) { return s.size() <= n ? s : s.substr(0, n) + "..."; }

}  // namespace

ChatReply parse_chat_response(const std::string& body) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(body);
  } catch (const nlohmann::json::exception& e) {
    throw Error("VLM response is not JSON (" + std::string(e.what()) + "): " + clip(body));
  }
  if (!j.contains("choices") || !j["choices"].is_array() || j["choices"].empty())
    throw Error("VLM response has no choices: " + clip(body));
  const auto& msg = j["choices"][0].value("message", nlohmann::json::object());
  ChatReply r;
  if (msg.contains("content") && msg["content"].is_string()) r.content = msg["content"].get<std::string>();
  for (const char* k : {"reasoning_content", "reasoning"})
    if (r.reasoning.empty() && msg.contains(k) && msg[k].is_string()) r.reasoning = msg[k].get<std::string>();
  if (const auto p = r.content.find("</think>"); p != std::string::npos) {
    std::string before = r.content.substr(0, p);
    if (const auto q = before.find("<think>"); q != std::string::npos) before = before.substr(q + 7);
    if (r.reasoning.empty()) r.reasoning = trim(before);
    r.content = r.content.substr(p + 8);
  }
  return r;
}

std::optional<std::string> extract_tag(const std::string& text, const std::string& tag, std::string* error) {
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  std::vector<std::string> found;
  for (size_t p = text.find(open); p != std::string::npos; p = text.find(open, p + 1)) {
    const auto e = text.find(close, p + open.size());
    if (e == std::string::npos) break;
    found.push_back(text.substr(p + open.size(), e - p - open.size()));
  }
  if (found.size() == 1) return found[0];
  if (error)
    *error = found.empty() ? "no " + open + "..." + close + " in the answer: " + clip(text)
                           : std::to_string(found.size()) + " " + open + " tags in the answer: " + clip(text);
  return std::nullopt;
}

Proposal parse_proposal(const ChatReply& reply, const std::vector<std::string>& vocabulary, int max_words) {
  Proposal p;
  p.reasoning = reply.reasoning;
  std::string err;
  const auto tag = extract_tag(reply.content, "final", &err);
  if (!tag) {
    p.kind = Proposal::Kind::Failed;
    p.error = err;
    return p;
  }
  const std::string text = trim(*tag);
  if (tasks::normalize(text) == "nothing") {
    p.kind = Proposal::Kind::Nothing;
    return p;
  }
  const std::string norm = tasks::normalize(text);
  std::istringstream in(norm);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  const auto fail = [&](const std::string& why) {
    p.kind = Proposal::Kind::Failed;
    p.error = why + " (answer: " + clip(reply.content) + ")";
    return p;
  };
  if (words.empty()) return fail("empty instruction in <final>");
  if (static_cast<int>(words.size()) > max_words)
    return fail("instruction of " + std::to_string(words.size()) + " words, the limit is " + std::to_string(max_words));
  if (!vocabulary.empty())
    for (const auto& w : words)
      if (!std::binary_search(vocabulary.begin(), vocabulary.end(), w))
        return fail("word '" + w + "' is not in the scene's vocabulary");
  p.kind = Proposal::Kind::Instruction;
  p.instruction = text;
  return p;
}

std::optional<float> parse_verdict(const ChatReply& reply, std::string* error) {
  const auto tag = extract_tag(reply.content, "answer", error);
  if (!tag) return std::nullopt;
  const std::string v = tasks::normalize(*tag);
  if (v == "yes") return 1.f;
  if (v == "no") return 0.f;
  if (v == "unsure") return 0.5f;
  if (error) *error = "answer '" + trim(*tag) + "' is not yes, no or unsure";
  return std::nullopt;
}

}  // namespace lfh::relabeler
