#include "learner/batch.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <cstring>

#include "common/error.hpp"
#include "learner/loss.hpp"
#include "learner/pack.hpp"

namespace lfh::learner {
namespace {

std::vector<float> rewards_of(const TrajectoryGroup& g) {
  std::vector<float> r;
  for (const auto& t : g.trajectories) r.push_back(t.reward);
  return r;
}

}  // namespace

int StepBatch::groups_kept() const {
  return static_cast<int>(
      std::count_if(groups.begin(), groups.end(), [](const GroupUse& u) { return u.grpo || u.hindsight; }));
}

double StepBatch::uninformative_share() const {
  if (groups.empty()) return 1.0;
  const auto mixed = std::count_if(groups.begin(), groups.end(), [](const GroupUse& u) { return u.mixed; });
  return 1.0 - static_cast<double>(mixed) / static_cast<double>(groups.size());
}

StepBatch build_batch(const std::vector<TrajectoryGroup>& given, const std::map<std::string, HindsightGroup>& hindsight,
                      const policy::Tokenizer& tokenizer, const policy::Architecture& arch, bool every_group) {
  // Determinism: the batch follows group_id order, whatever order the groups arrived in.
  std::vector<const TrajectoryGroup*> groups;
  for (const auto& g : given) groups.push_back(&g);
  std::sort(groups.begin(), groups.end(), [](const auto* a, const auto* b) { return a->group_id < b->group_id; });
  StepBatch b;
  struct Plan {
    std::vector<float> adv, hadv;
    std::vector<int64_t> tokens, htokens;
  };
  std::vector<Plan> plans(groups.size());
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const TrajectoryGroup& g = *groups[gi];
    GroupUse u;
    u.group_id = g.group_id;
    const auto r = rewards_of(g);
    for (float x : r) u.mean_reward += x / std::max<size_t>(1, r.size());
    u.mixed = has_variance(r);
    u.grpo = every_group ? !r.empty() : u.mixed;
    if (u.grpo) {
      plans[gi].adv = every_group ? std::vector<float>(r.size(), 0.f) : group_advantages(r);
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
    // (Each step is checked as it is packed below.)
    if (u.grpo || u.hindsight)
      for (const auto& t : g.trajectories) b.rows += static_cast<int64_t>(t.steps.size());
    b.groups.push_back(std::move(u));
  }

  const int64_t n = b.rows, L = arch.max_words;
  StepTensors rows = StepTensors::allocate(n, arch);
  b.row_group = torch::empty({n}, torch::kInt64);
  b.orig_tokens = torch::zeros({n, L}, torch::kInt64);
  b.hind_tokens = torch::zeros({n, L}, torch::kInt64);
  b.orig_adv = torch::zeros({n});
  b.hind_adv = torch::zeros({n});
  b.orig_mask = torch::zeros({n}, torch::kBool);
  b.reward = torch::zeros({n});
  b.hind_mask = torch::zeros({n}, torch::kBool);
  int64_t row = 0;
  int64_t* row_group = b.row_group.data_ptr<int64_t>();
  int64_t* otok = b.orig_tokens.data_ptr<int64_t>();
  int64_t* htok = b.hind_tokens.data_ptr<int64_t>();
  float* oadv = b.orig_adv.data_ptr<float>();
  float* hadv = b.hind_adv.data_ptr<float>();
  bool* omask = b.orig_mask.data_ptr<bool>();
  bool* hmask = b.hind_mask.data_ptr<bool>();
  float* reward = b.reward.data_ptr<float>();
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const GroupUse& u = b.groups[gi];
    if (!u.grpo && !u.hindsight) continue;
    const Plan& p = plans[gi];
    const TrajectoryGroup& g = *groups[gi];
    for (size_t i = 0; i < g.trajectories.size(); ++i) {
      b.trajectory_begin.push_back(row);
      for (size_t si = 0; si < g.trajectories[i].steps.size(); ++si) {
        rows.put(row, g.trajectories[i].steps[si], arch, step_where(g, i, si));
        row_group[row] = static_cast<int64_t>(gi);
        reward[row] = g.trajectories[i].reward;
        // A step a person drove (an intervention) is not the policy's sample: its ratio to
        // pi_old means nothing, so it enters neither term (its reward still counts for the
        // trajectory, and its observation stays in the row for the critic).
        const bool human = g.trajectories[i].steps[si].human;
        if (human) ++b.human_steps;
        if (u.grpo && !human) {
          omask[row] = true;
          oadv[row] = p.adv[i];
          std::copy(p.tokens.begin(), p.tokens.end(), otok + row * L);
          ++b.orig_samples;
        }
        if (u.hindsight && !human) {
          hmask[row] = true;
          hadv[row] = p.hadv[i];
          std::copy(p.htokens.begin(), p.htokens.end(), htok + row * L);
          ++b.hind_samples;
        }
        ++row;
      }
    }
  }
  b.trajectory_begin.push_back(n);
  b.frames = rows.frames;
  b.proprio = rows.proprio;
  b.actions = rows.actions;
  b.old_logprob = rows.logprob;
  return b;
}

StepBatch StepBatch::to(const torch::Device& device) const {
  StepBatch b = *this;
  if (device == frames.device()) return b;
  for (torch::Tensor* t : {&b.frames, &b.proprio, &b.actions, &b.old_logprob, &b.row_group, &b.orig_tokens, &b.orig_adv,
                           &b.orig_mask, &b.hind_tokens, &b.hind_adv, &b.hind_mask, &b.reward})
    if (t->defined()) *t = t->to(device);
  return b;
}

}  // namespace lfh::learner
