// Reading a VLM's chat-completions answer: the reasoning (from `reasoning_content`,
// `reasoning`, or text before `</think>`), the tagged answer, and the rules that turn a broken
// answer into a named failure instead of a silent reward.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "relabeler/backend.hpp"

namespace lfh::relabeler {

struct ChatReply {
  std::string content;    // the answer text (after any </think>)
  std::string reasoning;  // the model's thinking, if it returned any
};

// Throws lfh::Error naming what is missing when the body is not a chat-completions response.
ChatReply parse_chat_response(const std::string& body);

// The text inside exactly one <tag>...</tag>; nullopt with `error` set for none or several.
std::optional<std::string> extract_tag(const std::string& text, const std::string& tag, std::string* error);

// A proposal from the content: <final>Nothing</final> -> Nothing; an instruction must be
// non-empty, at most `max_words` words and (when `vocabulary` is non-empty) use only its words.
Proposal parse_proposal(const ChatReply& reply, const std::vector<std::string>& vocabulary, int max_words);

// yes -> 1, unsure -> 0.5, no -> 0; nullopt with `error` set otherwise.
std::optional<float> parse_verdict(const ChatReply& reply, std::string* error);

}  // namespace lfh::relabeler
