#include "learner/batch.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <cstring>

#include "common/error.hpp"
#include "learner/loss.hpp"

namespace lfh::learner {
namespace {

std::vector<float> rewards_of(const TrajectoryGroup& g) {
  std::vector<float> r;
  for (const auto& t : g.trajectories) r.push_back(t.reward);
  return r;
}

void check_step(const TrajectoryGroup& g, size_t i, size_t s, const Step& step, const policy::Architecture& arch) {
  const auto where = [&] { return "group " + g.group_id + " trajectory " + std::to_string(i) + " step " + std::to_string(s); };
  if (step.frame.encoding != ImageEncoding::RawRgb8 || step.frame.channels != 3 ||
      step.frame.width != arch.image_size || step.frame.height != arch.image_size ||
      step.frame.data.size() != size_t(arch.image_size) * arch.image_size * 3)
    throw Error(where() + ": the policy frame is not raw RGB " + std::to_string(arch.image_size) + "x" +
                std::to_string(arch.image_size) + " (got " + std::to_string(step.frame.width) + "x" +
                std::to_string(step.frame.height) + "x" + std::to_string(step.frame.channels) + ", encoding " +
                std::to_string(int(step.frame.encoding)) + ")");
  if (step.action.size() != size_t(arch.action_dim))
    throw Error(where() + ": action has " + std::to_string(step.action.size()) + " components, the policy " +
                std::to_string(arch.action_dim));
  if (step.proprio.size() != size_t(arch.proprio_dim))
    throw Error(where() + ": proprio has " + std::to_string(step.proprio.size()) + " components, the policy " +
                std::to_string(arch.proprio_dim));
}

}  // namespace

int StepBatch::groups_kept() const {
  return static_cast<int>(std::count_if(groups.begin(), groups.end(), [](const GroupUse& u) { return u.grpo || u.hindsight; }));
}

StepBatch build_batch(std::vector<TrajectoryGroup> groups, const std::map<std::string, HindsightGroup>& hindsight,
                      const policy::Tokenizer& tokenizer, const policy::Architecture& arch) {
  std::sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.group_id < b.group_id; });
  StepBatch b;
  struct Plan {
    std::vector<float> adv, hadv;
    std::vector<int64_t> tokens, htokens;
  };
  std::vector<Plan> plans(groups.size());
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const auto& g = groups[gi];
    GroupUse u;
    u.group_id = g.group_id;
    const auto r = rewards_of(g);
    for (float x : r) u.mean_reward += x / std::max<size_t>(1, r.size());
    u.grpo = has_variance(r);
    if (u.grpo) {
      plans[gi].adv = group_advantages(r);
      plans[gi].tokens = tokenizer.encode(g.instruction);
    }
    if (auto it = hindsight.find(g.group_id); it != hindsight.end()) {
      const HindsightGroup& h = it->second;
      u.status = h.status;
      if (h.status == HindsightStatus::Relabeled) {
        if (h.rewards.size() != g.trajectories.size()) {
          u.skipped = "hindsight rewards have " + std::to_string(h.rewards.size()) + " entries for " +
                      std::to_string(g.trajectories.size()) + " trajectories";
        } else if (!has_variance(h.rewards)) {
          u.skipped = "no variance in the hindsight rewards";
        } else {
          try {
            plans[gi].htokens = tokenizer.encode(h.instruction);
            plans[gi].hadv = group_advantages(h.rewards);
            u.hindsight = true;
          } catch (const Error& e) {
            u.skipped = e.what();
          }
        }
      }
    }
    if (u.grpo || u.hindsight)
      for (size_t i = 0; i < g.trajectories.size(); ++i) {
        const auto& steps = g.trajectories[i].steps;
        for (size_t s = 0; s < steps.size(); ++s) check_step(g, i, s, steps[s], arch);
        b.rows += static_cast<int64_t>(steps.size());
      }
    b.groups.push_back(std::move(u));
  }

  const int64_t n = b.rows, side = arch.image_size, L = arch.max_words, A = arch.action_dim;
  b.frames = torch::empty({n, side, side, 3}, torch::kUInt8);
  b.proprio = torch::empty({n, arch.proprio_dim});
  b.actions = torch::empty({n, A});
  b.old_logprob = torch::empty({n});
  b.row_group = torch::empty({n}, torch::kInt64);
  b.orig_tokens = torch::zeros({n, L}, torch::kInt64);
  b.hind_tokens = torch::zeros({n, L}, torch::kInt64);
  b.orig_adv = torch::zeros({n});
  b.hind_adv = torch::zeros({n});
  b.orig_mask = torch::zeros({n}, torch::kBool);
  b.hind_mask = torch::zeros({n}, torch::kBool);
  int64_t row = 0;
  const size_t frame_bytes = size_t(side) * side * 3;
  uint8_t* frames = b.frames.data_ptr<uint8_t>();
  float* proprio = b.proprio.data_ptr<float>();
  float* actions = b.actions.data_ptr<float>();
  float* old_lp = b.old_logprob.data_ptr<float>();
  int64_t* row_group = b.row_group.data_ptr<int64_t>();
  int64_t* otok = b.orig_tokens.data_ptr<int64_t>();
  int64_t* htok = b.hind_tokens.data_ptr<int64_t>();
  float* oadv = b.orig_adv.data_ptr<float>();
  float* hadv = b.hind_adv.data_ptr<float>();
  bool* omask = b.orig_mask.data_ptr<bool>();
  bool* hmask = b.hind_mask.data_ptr<bool>();
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const GroupUse& u = b.groups[gi];
    if (!u.grpo && !u.hindsight) continue;
    const Plan& p = plans[gi];
    for (size_t i = 0; i < groups[gi].trajectories.size(); ++i)
      for (const Step& s : groups[gi].trajectories[i].steps) {
        std::memcpy(frames + row * frame_bytes, s.frame.data.data(), frame_bytes);
        std::copy(s.proprio.begin(), s.proprio.end(), proprio + row * arch.proprio_dim);
        std::copy(s.action.begin(), s.action.end(), actions + row * A);
        old_lp[row] = s.logprob;
        row_group[row] = static_cast<int64_t>(gi);
        if (u.grpo) {
          omask[row] = true;
          oadv[row] = p.adv[i];
          std::copy(p.tokens.begin(), p.tokens.end(), otok + row * L);
          ++b.orig_samples;
        }
        if (u.hindsight) {
          hmask[row] = true;
          hadv[row] = p.hadv[i];
          std::copy(p.htokens.begin(), p.htokens.end(), htok + row * L);
          ++b.hind_samples;
        }
        ++row;
      }
  }
  return b;
}

}  // namespace lfh::learner
