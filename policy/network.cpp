#include "policy/network.hpp"

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/error.hpp"
#include "common/messages.hpp"
#include "tasks/grammar.hpp"

namespace lfh::policy {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;

std::vector<std::string> split_words(const std::string& normalized) {
  std::vector<std::string> out;
  std::istringstream in(normalized);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

template <class T>
T field(const nlohmann::json& j, const char* key) {
  if (!j.contains(key)) throw Error(std::string("policy architecture: missing field '") + key + "'");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("policy architecture: field '") + key + "': " + e.what());
  }
}

}  // namespace

std::string Architecture::to_json() const {
  nlohmann::ordered_json j;
  j["image_size"] = image_size;
  j["stem_channels"] = stem_channels;
  j["film_blocks"] = film_blocks;
  j["word_dim"] = word_dim;
  j["lang_dim"] = lang_dim;
  j["hidden"] = hidden;
  j["max_words"] = max_words;
  j["encoder"] = encoder;
  j["proprio_dim"] = proprio_dim;
  j["action_dim"] = action_dim;
  j["log_std"] = log_std;
  j["log_std_min"] = log_std_min;
  j["learn_log_std"] = learn_log_std;
  j["vocabulary"] = vocabulary;
  return j.dump();
}

Architecture Architecture::from_json(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("policy architecture: not JSON: ") + e.what());
  }
  Architecture a;
  a.image_size = field<int>(j, "image_size");
  a.stem_channels = field<std::vector<int>>(j, "stem_channels");
  a.film_blocks = field<int>(j, "film_blocks");
  a.word_dim = field<int>(j, "word_dim");
  a.lang_dim = field<int>(j, "lang_dim");
  a.hidden = field<int>(j, "hidden");
  a.max_words = field<int>(j, "max_words");
  // Architectures written before the ordered encoder have no "encoder" field: they are bags.
  a.encoder = j.contains("encoder") ? field<std::string>(j, "encoder") : "bag";
  a.proprio_dim = field<int>(j, "proprio_dim");
  a.action_dim = field<int>(j, "action_dim");
  a.log_std = field<double>(j, "log_std");
  a.log_std_min = field<double>(j, "log_std_min");
  a.learn_log_std = field<bool>(j, "learn_log_std");
  a.vocabulary = field<std::vector<std::string>>(j, "vocabulary");
  a.validate();
  return a;
}

std::string Architecture::hash() const { return fnv1a64_hex(to_json()); }

int64_t Architecture::features_dim() const {
  int64_t side = image_size;
  for (size_t k = 0; k < stem_channels.size(); ++k) side /= 2;
  return side * side * stem_channels.back();
}

void Architecture::validate() const {
  auto bad = [](const std::string& what) { throw Error("policy architecture: " + what); };
  if (stem_channels.empty()) bad("stem_channels is empty");
  for (int c : stem_channels)
    if (c < 1) bad("stem_channels has a non-positive entry");
  const int div = 1 << stem_channels.size();
  if (image_size < div || image_size % div != 0)
    bad("image_size " + std::to_string(image_size) + " is not a multiple of " + std::to_string(div) +
        " (one halving per stem convolution)");
  if (film_blocks < 1) bad("film_blocks must be >= 1 (language enters through FiLM)");
  if (word_dim < 1 || lang_dim < 1 || hidden < 1) bad("word_dim, lang_dim and hidden must be >= 1");
  if (max_words < 1) bad("max_words must be >= 1");
  if (encoder != "gru" && encoder != "bag") bad("encoder '" + encoder + "' is not gru or bag");
  if (proprio_dim != 4) bad("proprio_dim must be 4 (grip x, y, z, opening), not " + std::to_string(proprio_dim));
  if (action_dim < 1) bad("action_dim must be >= 1");
  if (!(log_std >= log_std_min))
    bad("log_std " + std::to_string(log_std) + " is below its floor log_std_min " + std::to_string(log_std_min));
  if (vocabulary.empty()) bad("vocabulary is empty");
  if (!std::is_sorted(vocabulary.begin(), vocabulary.end()) ||
      std::adjacent_find(vocabulary.begin(), vocabulary.end()) != vocabulary.end())
    bad("vocabulary must be sorted and without duplicates");
}

Tokenizer::Tokenizer(const Architecture& arch) : words_(arch.vocabulary), max_words_(arch.max_words) {}

std::vector<int64_t> Tokenizer::encode(const std::string& instruction) const {
  const auto w = split_words(tasks::normalize(instruction));
  if (w.empty()) throw Error("tokenizer: instruction '" + instruction + "' has no words");
  if (static_cast<int>(w.size()) > max_words_)
    throw Error("tokenizer: instruction '" + instruction + "' has " + std::to_string(w.size()) +
                " words; the policy takes at most " + std::to_string(max_words_));
  std::vector<int64_t> ids(max_words_, 0);
  for (size_t k = 0; k < w.size(); ++k) {
    const auto it = std::lower_bound(words_.begin(), words_.end(), w[k]);
    ids[k] = (it != words_.end() && *it == w[k]) ? 2 + (it - words_.begin()) : 1;
  }
  return ids;
}

torch::Tensor Tokenizer::encode_batch(const std::vector<std::string>& instructions) const {
  auto out = torch::zeros({static_cast<int64_t>(instructions.size()), max_words_}, torch::kInt64);
  auto acc = out.accessor<int64_t, 2>();
  for (size_t b = 0; b < instructions.size(); ++b) {
    const auto ids = encode(instructions[b]);
    for (int k = 0; k < max_words_; ++k) acc[b][k] = ids[k];
  }
  return out;
}

int Tokenizer::unknown_words(const std::string& instruction) const {
  int n = 0;
  for (int64_t id : encode(instruction)) n += id == 1;
  return n;
}

PolicyNetImpl::PolicyNetImpl(const Architecture& arch) : arch_(arch) {
  arch_.validate();
  namespace nn = torch::nn;
  int in = 3;
  for (int c : arch_.stem_channels) {
    stem_convs_->push_back(nn::Conv2d(nn::Conv2dOptions(in, c, 4).stride(2).padding(1)));
    in = c;
  }
  register_module("stem", stem_convs_);
  for (int b = 0; b < arch_.film_blocks; ++b) {
    film_convs_->push_back(nn::Conv2d(nn::Conv2dOptions(in, in, 3).padding(1)));
    film_params_->push_back(nn::Linear(arch_.lang_dim, 2 * in));
  }
  register_module("film_convs", film_convs_);
  register_module("film_params", film_params_);
  const int64_t vocab = 2 + static_cast<int64_t>(arch_.vocabulary.size());
  words_ = register_module("words", nn::Embedding(nn::EmbeddingOptions(vocab, arch_.word_dim).padding_idx(0)));
  if (arch_.encoder == "gru") {
    gru_ = register_module("gru", nn::GRU(nn::GRUOptions(arch_.word_dim, arch_.lang_dim).batch_first(true)));
    lang_fc_ = register_module("lang_fc", nn::Linear(arch_.lang_dim, arch_.lang_dim));
  } else {
    positions_ = register_parameter("positions", 0.1 * torch::randn({arch_.max_words, arch_.word_dim}));
    lang_fc_ = register_module("lang_fc", nn::Linear(arch_.word_dim, arch_.lang_dim));
  }
  visual_fc_ = register_module("visual_fc", nn::Linear(arch_.features_dim(), arch_.hidden));
  // The ordered encoder's code also enters the action MLP directly, not only through FiLM: two
  // goals in one scene can need different actions from the same visual features.
  fuse_fc_ = register_module("fuse_fc", nn::Linear(arch_.hidden + arch_.proprio_dim + lang_to_head(), arch_.hidden));
  mean_fc_ = register_module("mean_fc", nn::Linear(arch_.hidden, arch_.action_dim));
  // Start every FiLM at identity (gamma = 1 + 0, beta = 0): SFT begins from plain vision.
  for (const auto& m : *film_params_) {
    auto* lin = m->as<nn::Linear>();
    torch::NoGradGuard ng;
    lin->weight.mul_(0.1);
    lin->bias.zero_();
  }
  log_std_ = register_parameter("log_std", torch::full({arch_.action_dim}, arch_.log_std), arch_.learn_log_std);
  // Proprio to roughly unit scale: positions within +-0.35 m, opening within 0.08 m.
  proprio_scale_ = register_buffer("proprio_scale", torch::tensor({3.0f, 3.0f, 3.0f, 12.0f}));
}

torch::Tensor PolicyNetImpl::stem(const torch::Tensor& frames) {
  auto x = frames.permute({0, 3, 1, 2}).to(torch::kFloat32).div(255.0).sub(0.5);
  for (const auto& m : *stem_convs_) x = torch::relu(m->as<torch::nn::Conv2d>()->forward(x));
  return x;
}

torch::Tensor PolicyNetImpl::encode_instruction(const torch::Tensor& tokens) {
  const auto mask = tokens.ne(0).to(torch::kFloat32).unsqueeze(-1);  // [B, L, 1]
  if (arch_.encoder == "bag") {
    const auto e = (words_->forward(tokens) + positions_.unsqueeze(0)) * mask;
    const auto pooled = e.sum(1) / mask.sum(1).clamp_min(1.0);
    return torch::relu(lang_fc_->forward(pooled));
  }
  // Words are packed at the front and padding follows, so the GRU's output at the last word has
  // read exactly the instruction, in order; the padding after it cannot reach it.
  const auto out = std::get<0>(gru_->forward(words_->forward(tokens)));            // [B, L, lang]
  const auto last = (mask.squeeze(-1).sum(1).to(torch::kInt64) - 1).clamp_min(0);  // [B]
  const auto idx = last.view({-1, 1, 1}).expand({-1, 1, out.size(2)});
  return torch::relu(lang_fc_->forward(out.gather(1, idx).squeeze(1)));
}

torch::Tensor PolicyNetImpl::head(const torch::Tensor& features, const torch::Tensor& lang,
                                  const torch::Tensor& proprio) {
  return action_mean(trunk(features, lang, proprio));
}

torch::Tensor PolicyNetImpl::trunk(const torch::Tensor& features, const torch::Tensor& lang,
                                   const torch::Tensor& proprio) {
  auto x = features;
  for (size_t b = 0; b < film_convs_->size(); ++b) {
    const auto gb = film_params_[b]->as<torch::nn::Linear>()->forward(lang).chunk(2, 1);
    const auto gamma = (1.0 + gb[0]).unsqueeze(-1).unsqueeze(-1);
    const auto beta = gb[1].unsqueeze(-1).unsqueeze(-1);
    x = x + torch::relu(gamma * film_convs_[b]->as<torch::nn::Conv2d>()->forward(x) + beta);
  }
  const auto v = torch::relu(visual_fc_->forward(x.flatten(1)));
  const auto in = arch_.encoder == "gru" ? torch::cat({v, proprio * proprio_scale_, lang}, 1)
                                         : torch::cat({v, proprio * proprio_scale_}, 1);
  return torch::relu(fuse_fc_->forward(in));
}

torch::Tensor PolicyNetImpl::action_mean(const torch::Tensor& trunk) { return mean_fc_->forward(trunk); }

torch::Tensor PolicyNetImpl::mean(const torch::Tensor& frames, const torch::Tensor& tokens,
                                  const torch::Tensor& proprio) {
  return head(stem(frames), encode_instruction(tokens), proprio);
}

torch::Tensor PolicyNetImpl::log_std() const { return log_std_.clamp_min(arch_.log_std_min); }

torch::Tensor PolicyNetImpl::log_prob(const torch::Tensor& mean, const torch::Tensor& actions) const {
  const auto ls = log_std();
  const auto z = (actions - mean) * torch::exp(-ls);
  return (-0.5 * z * z - ls - 0.5 * kLog2Pi).sum(-1);
}

void quiet_action_head(PolicyNet& net, double scale) {
  torch::NoGradGuard no_grad;
  for (auto& p : net->named_parameters())
    if (p.key() == "mean_fc.weight")
      p.value().mul_(scale);
    else if (p.key() == "mean_fc.bias")
      p.value().zero_();
}

int64_t parameter_count(const torch::nn::Module& m) {
  int64_t n = 0;
  for (const auto& p : m.parameters()) n += p.numel();
  return n;
}

}  // namespace lfh::policy
