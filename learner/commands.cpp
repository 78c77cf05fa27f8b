#include "learner/commands.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "common/error.hpp"
#include "common/read_recording.hpp"
#include "learner/batch.hpp"
#include "learner/sft.hpp"
#include "learner/update.hpp"
#include "policy/checkpoint.hpp"
#include "policy/device.hpp"

namespace lfh::learner {
namespace {

std::vector<TrajectoryGroup> load_demos(const std::string& path) {
  ReadFilter f;
  f.kind = GroupKind::Demo;
  f.hindsight = false;
  Recorded r = read_recording(path, f);
  if (r.problem) spdlog::warn("{}: {}; using the {} demonstration groups before it", path, *r.problem, r.groups.size());
  if (r.groups.empty()) throw Error(path + ": no DEMO TrajectoryGroups (record `lfh-actor --demos` with lfh-record)");
  for (const auto& g : r.groups)
    if (g.scene_objects != r.groups[0].scene_objects || g.fixture_joints != r.groups[0].fixture_joints)
      throw Error(path + ": group " + g.group_id + " comes from another scene than group " + r.groups[0].group_id);
  return std::move(r.groups);
}

// A new network of the configured policy for a scene, seeded: the start of SFT and of RL from scratch.
policy::PolicyNet fresh_policy(const Config& config, const TrajectoryGroup& scene, uint64_t seed) {
  torch::manual_seed(static_cast<int64_t>(seed));
  return policy::PolicyNet(architecture_for(config.policy, scene.scene_objects, scene.fixture_joints));
}

// Saves a network that has no optimizer state yet, as a checkpoint of `kind` ("sft", "init").
std::string save_initial(const std::string& dir, const char* kind, policy::PolicyNet& net) {
  policy::CheckpointMeta m;
  m.kind = kind;
  m.architecture = net->architecture().to_json();
  return policy::save_checkpoint(dir, m, net, nullptr);
}

}  // namespace

int sft_command(const Config& config, const std::string& demos_path, std::string out, uint64_t seed) {
  const torch::Device device = policy::device_for("learner.device", config.learner.device);
  const auto demos = load_demos(demos_path);
  policy::PolicyNet net = fresh_policy(config, demos[0], seed);
  net->to(device);
  const policy::Architecture& arch = net->architecture();
  spdlog::info("sft: {} demonstration groups from {}; policy of {} parameters ({} words, architecture {})",
               demos.size(), demos_path, policy::parameter_count(*net), arch.vocabulary.size(), arch.hash());
  if (out.empty()) out = "runs/" + config.experiment + "/sft";
  std::filesystem::create_directories(out);
  std::ofstream curve(out + "/sft_metrics.jsonl");
  const auto res = run_sft(net, demos, config.learner.sft, seed, [&](const SftProgress& p) {
    spdlog::info("sft epoch {}/{} | train {:.4f} | val {:.4f} | {:.0f} s", p.epoch, p.epochs, p.train_loss, p.val_loss,
                 p.seconds);
    curve << nlohmann::json{{"epoch", p.epoch},
                            {"train_loss", p.train_loss},
                            {"val_loss", p.val_loss},
                            {"seconds", p.seconds}}
                 .dump()
          << "\n";
    curve.flush();
  });
  if (res.interrupted) {
    // Half a behaviour cloning is not an initial policy: nothing is written.
    spdlog::warn("sft: interrupted after {} of {} epochs; no checkpoint written", res.epochs.size(),
                 config.learner.sft.epochs);
    return 130;
  }
  net->to(torch::kCPU);  // checkpoints hold CPU tensors, whatever trained them
  const std::string where = save_initial(out, "sft", net);
  spdlog::info("sft: {} train / {} validation samples ({} unsuccessful demonstrations left out); checkpoint {}",
               res.train_samples, res.val_samples, res.failed_trajectories, where);
  return 0;
}

// A checkpoint of an untrained network for RL from scratch, its vocabulary taken from the
// scene of a recording (any groups recorded in that scene).
int init_command(const Config& config, const std::string& scene_recording, std::string out, uint64_t seed) {
  ReadFilter f;
  f.hindsight = false;
  const Recorded r = read_recording(scene_recording, f);
  if (r.groups.empty()) throw Error(scene_recording + ": no TrajectoryGroup to take the scene's names from");
  policy::PolicyNet net = fresh_policy(config, r.groups[0], seed);
  policy::quiet_action_head(net);
  if (out.empty()) out = "runs/" + config.experiment + "/init";
  const std::string where = save_initial(out, "init", net);
  spdlog::info("init: untrained policy of {} parameters (architecture {}, seed {}): {}", policy::parameter_count(*net),
               net->architecture().hash(), seed, where);
  return 0;
}

int loss_command(const Config& config, const std::string& batch_path, const std::string& ckpt, bool json) {
  policy::CheckpointMeta meta;
  policy::PolicyNet net = policy::load_policy(ckpt, &meta);
  ReadFilter f;
  f.kind = GroupKind::Train;
  Recorded r = read_recording(batch_path, f);
  if (r.problem) spdlog::warn("{}: {}; using the messages before it", batch_path, *r.problem);
  if (r.groups.empty()) throw Error(batch_path + ": no TRAIN TrajectoryGroups: no loss to report");
  std::map<std::string, HindsightGroup> answers;
  if (uses_hindsight(config.learner))
    for (auto& h : r.hindsight) answers[h.group_id] = h;
  const policy::Tokenizer tok(net->architecture());
  const StepBatch b = build_batch(r.groups, answers, tok, net->architecture());
  UpdateOptions o = update_options(config.learner, config.learner.hindsight_cap, config.learner.hindsight_lambda);
  o.kl_beta = 0;  // no reference policy here: the KL term is not part of this report
  const LossReport rep = loss_report(net, b, o, nullptr);
  if (json) {
    nlohmann::ordered_json j;
    j["groups"] = b.groups.size();
    j["loss"] = rep.loss;
    j["loss_grpo"] = rep.loss_grpo;
    j["loss_hindsight"] = rep.loss_hindsight;
    j["loss_hindsight_capped"] = rep.loss_hindsight_capped;
    j["lambda"] = o.lambda;
    j["cap"] = o.cap;
    j["clip"] = {o.clip.eps_low, o.clip.eps_high};
    j["clip_frac_grpo"] = rep.clip_frac_grpo;
    j["clip_frac_hindsight"] = rep.clip_frac_hindsight;
    auto& samples = j["samples"] = nlohmann::json::array();
    for (const auto& s : rep.samples)
      samples.push_back({{"group_id", b.groups[b.row_group[s.row].item<int64_t>()].group_id},
                         {"hindsight", s.hindsight},
                         {"advantage", s.advantage},
                         {"new_logprob", s.new_logprob},
                         {"old_logprob", s.old_logprob},
                         {"ratio", s.ratio},
                         {"clipped", s.clipped}});
    std::cout << j.dump() << "\n";
  } else {
    std::printf("groups %zu (grpo %lld samples, hindsight %lld samples)\n", b.groups.size(),
                static_cast<long long>(b.orig_samples), static_cast<long long>(b.hind_samples));
    std::printf(
        "loss_grpo              %.8f\nloss_hindsight         %.8f\nloss_hindsight_capped  %.8f  (lambda %g, cap %g)\n"
        "loss                   %.8f\nclip_frac_grpo         %.6f\nclip_frac_hindsight    %.6f\n",
        rep.loss_grpo, rep.loss_hindsight, rep.loss_hindsight_capped, o.lambda, o.cap, rep.loss, rep.clip_frac_grpo,
        rep.clip_frac_hindsight);
  }
  return 0;
}

void set_torch_threads_from_env() {
  const char* n = std::getenv("LFH_TORCH_THREADS");
  torch::set_num_threads(std::max(1, std::atoi(n ? n : "2")));
}

}  // namespace lfh::learner
