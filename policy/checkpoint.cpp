#include "policy/checkpoint.hpp"

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>

#include "common/error.hpp"
#include "common/file_io.hpp"
#include "policy/weights_codec.hpp"

namespace fs = std::filesystem;

namespace lfh::policy {
namespace {

std::string read_bytes(const fs::path& p) { return read_file(p.string(), "checkpoint"); }

std::span<const uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

void write_file(const fs::path& p, const void* data, size_t size) {
  lfh::write_file(p.string(), data, size, "checkpoint");
}

// A filesystem step of the checkpoint's, its failure named with the path and the reason.
template <class F>
void fs_step(const char* what, const fs::path& p, F f) {
  std::error_code ec;
  f(ec);
  if (ec) throw Error(std::string("checkpoint: cannot ") + what + " " + p.string() + ": " + ec.message());
}

}  // namespace

std::string save_checkpoint(const std::string& dir, const CheckpointMeta& meta, PolicyNet& net,
                            torch::optim::Optimizer* optimizer, const torch::nn::Module* value_head) {
  char name[32];
  std::snprintf(name, sizeof name, "step_%06lld", static_cast<long long>(meta.step));
  const fs::path final_dir = fs::path(dir) / name;
  const fs::path tmp = fs::path(dir) / (std::string(".") + name + ".tmp");
  fs_step("create", dir, [&](std::error_code& ec) { fs::create_directories(dir, ec); });
  fs_step("remove", tmp, [&](std::error_code& ec) { fs::remove_all(tmp, ec); });
  fs_step("create", tmp, [&](std::error_code& ec) { fs::create_directories(tmp, ec); });
  nlohmann::ordered_json j;
  j["kind"] = meta.kind;
  j["version"] = meta.version;
  j["step"] = meta.step;
  j["architecture"] = meta.architecture;
  j["config_hash"] = meta.config_hash;
  j["rng_state"] = meta.rng_state;
  j["rollouts"] = meta.rollouts;
  j["cap"] = meta.cap;
  j["cap_fixed"] = meta.cap_fixed;
  j["early_hindsight_losses"] = meta.early_hindsight_losses;
  j["lambda"] = meta.lambda;
  j["lambda_fixed"] = meta.lambda_fixed;
  j["early_grad_ratios"] = meta.early_grad_ratios;
  if (!meta.run_id.empty()) j["run_id"] = meta.run_id;
  const std::string text = j.dump(2) + "\n";
  // A write that fails (a full disk) leaves the earlier checkpoints as they were and no half
  // one: the scratch folder goes, the error names the file and the reason.
  struct Scratch {
    const fs::path& p;
    bool done = false;
    ~Scratch() {
      std::error_code ec;
      if (!done) fs::remove_all(p, ec);
    }
  } scratch{tmp};
  const auto params = encode_parameters(*net);
  write_file(tmp / "policy.lfhw", params.data(), params.size());
  if (optimizer) {
    try {
      torch::save(*optimizer, (tmp / "optimizer.pt").string());
    } catch (const c10::Error& e) {  // torch says only that the write failed; errno says why
      throw Error("checkpoint: cannot write " + (tmp / "optimizer.pt").string() + ": " + std::strerror(errno) +
                  " (torch: " + e.what_without_backtrace() + ")");
    }
  }
  if (value_head) {
    const auto value = encode_parameters(*value_head);
    write_file(tmp / "value.lfhw", value.data(), value.size());
  }
  write_file(tmp / "meta.json", text.data(), text.size());  // last: its presence marks a whole checkpoint
  fs_step("remove", final_dir, [&](std::error_code& ec) { fs::remove_all(final_dir, ec); });
  fs_step("rename the finished checkpoint to", final_dir, [&](std::error_code& ec) { fs::rename(tmp, final_dir, ec); });
  scratch.done = true;
  return final_dir.string();
}

std::optional<std::string> newest_checkpoint(const std::string& dir) {
  if (!fs::is_directory(dir)) return std::nullopt;
  std::optional<std::string> best;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("step_", 0) != 0 || !fs::exists(e.path() / "meta.json")) continue;
    if (!best || n > fs::path(*best).filename().string()) best = e.path().string();
  }
  return best;
}

std::string resolve_checkpoint(const std::string& path) {
  if (fs::exists(fs::path(path) / "meta.json")) return path;
  if (auto n = newest_checkpoint(path)) return *n;
  throw Error("checkpoint '" + path +
              "': neither a checkpoint (no meta.json) nor a directory holding step_* checkpoints");
}

CheckpointMeta read_checkpoint_meta(const std::string& path) {
  const auto bytes = read_bytes(fs::path(path) / "meta.json");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(bytes.begin(), bytes.end());
    CheckpointMeta m;
    m.kind = j.value("kind", "rl");
    m.version = j.at("version").get<uint64_t>();
    m.step = j.at("step").get<int64_t>();
    m.architecture = j.at("architecture").get<std::string>();
    m.config_hash = j.at("config_hash").get<std::string>();
    m.rng_state = j.at("rng_state").get<std::string>();
    m.rollouts = j.at("rollouts").get<int64_t>();
    m.cap = j.at("cap").get<double>();
    m.cap_fixed = j.at("cap_fixed").get<bool>();
    m.early_hindsight_losses = j.at("early_hindsight_losses").get<std::vector<double>>();
    m.lambda = j.value("lambda", -1.0);  // absent before auto_lambda existed
    m.lambda_fixed = j.value("lambda_fixed", true);
    m.early_grad_ratios = j.value("early_grad_ratios", std::vector<double>{});
    m.run_id = j.value("run_id", "");
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw Error("checkpoint " + path + ": meta.json: " + e.what());
  }
}

CheckpointMeta load_checkpoint(const std::string& path, PolicyNet& net, torch::optim::Optimizer* optimizer,
                               const std::string& config_hash, torch::nn::Module* value_head) {
  CheckpointMeta m = read_checkpoint_meta(path);
  const std::string theirs = Architecture::from_json(m.architecture).hash();
  const std::string mine = net->architecture().hash();
  if (theirs != mine)
    throw Error("checkpoint " + path + ": architecture " + theirs + " differs from the configured network's " + mine +
                " (another network shape or vocabulary)");
  if (!config_hash.empty() && m.config_hash != config_hash)
    throw Error("checkpoint " + path + ": written with learner config " + m.config_hash + ", this run has " +
                config_hash + " (algorithm or update settings changed; start a new experiment or restore the config)");
  decode_parameters(as_bytes(read_bytes(fs::path(path) / "policy.lfhw")), *net);
  if (optimizer) {
    if (!fs::exists(fs::path(path) / "optimizer.pt"))
      throw Error("checkpoint " + path + ": has no optimizer state (an SFT checkpoint cannot be resumed as RL)");
    torch::load(*optimizer, (fs::path(path) / "optimizer.pt").string());
  }
  if (value_head) {
    if (!fs::exists(fs::path(path) / "value.lfhw"))
      throw Error("checkpoint " + path + ": has no value head (value.lfhw): it was not written by a PPO run");
    decode_parameters(as_bytes(read_bytes(fs::path(path) / "value.lfhw")), *value_head);
  }
  return m;
}

PolicyNet load_policy(const std::string& path, CheckpointMeta* meta) {
  const std::string p = resolve_checkpoint(path);
  const CheckpointMeta m = read_checkpoint_meta(p);
  PolicyNet net(Architecture::from_json(m.architecture));
  decode_parameters(as_bytes(read_bytes(fs::path(p) / "policy.lfhw")), *net);
  if (meta) *meta = m;
  return net;
}

}  // namespace lfh::policy
