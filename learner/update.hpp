// The RL update of one learner step: epochs over the step's rows, shuffled with the learner's
// seeded RNG, cut into global batches (one optimizer step each) and micro batches (one
// forward/backward each, gradients accumulated). Per micro batch:
//
//   L_m = L_GRPO,m + lambda * min(L_H,m, c) + beta * KL_m
//
// each term a token-mean over that micro batch's samples of its kind; the stem runs once per
// row, the head once for g and once for g'. PPO (options.ppo) takes the original term with GAE
// advantages from its critic instead of the group's, and adds value_coef * the value loss.
#pragma once

#include <torch/nn/module.h>
#include <torch/optim/optimizer.h>

#include <cmath>
#include <random>
#include <vector>

#include "common/config.hpp"
#include "learner/batch.hpp"
#include "learner/loss.hpp"
#include "learner/value.hpp"
#include "policy/network.hpp"

namespace lfh::learner {

struct UpdateOptions {
  int epochs = 2;
  int micro_batch = 256;    // samples
  int global_batch = 1024;  // samples
  ClipConfig clip;
  double lambda = 1.0;
  double cap = 1e9;
  double kl_beta = 0;
  bool kl_hindsight = false;  // the KL term over hindsight samples too (under g')
  double grad_clip = 1.0;     // 0: off
  bool decoupled = false;     // learner.hindsight_ratio = decoupled (LearnerConfig says how)
  double weight_cap = 1.0;    // caps the decoupled off-policy weight
  bool ppo = false;           // the critic's advantages: uses_critic (ppo, lfh-ppo; PpoConfig says how)
  double gamma = 0.99, gae_lambda = 0.95, value_coef = 0.5;
};

struct UpdateStats {
  int optimizer_steps = 0;
  int micro_batches = 0;
  double loss_grpo = 0, loss_hindsight = 0, loss_hindsight_capped = 0, kl = 0, loss = 0;  // means over micro batches
  double clip_frac_grpo = 0, clip_frac_hindsight = 0, dual_clip_frac = 0;                 // over samples
  double cap_bind_frac = 0;                                                               // micro batches where L_H > c
  double ratio_grpo_max_dev_first = 0;  // max |r - 1| of original samples in the first micro batch
  double ratio_hindsight_q10 = 0, ratio_hindsight_q50 = 0, ratio_hindsight_q90 = 0;
  // Decoupled only: the off-policy weight pi_old(a|o,g') / pi_old(a|o,g) before its cap, and
  // the share of hindsight samples the cap bound.
  double weight_hindsight_q10 = 0, weight_hindsight_q50 = 0, weight_hindsight_q90 = 0;
  double weight_cap_frac = 0;
  double grad_norm = 0;                                // mean pre-clip norm over optimizer steps
  double grad_norm_grpo = 0, grad_norm_hindsight = 0;  // of each term alone, first micro batch
  double grad_cosine = NAN;              // cos(grad L_GRPO, grad lambda min(L_H, c)) there; NaN without both
  std::vector<double> hindsight_losses;  // uncapped, per micro batch with hindsight samples
  // PPO only: the value loss (mean over micro batches) and how much of the returns' variance
  // the critic explained before the update, 1 - Var(return - V) / Var(return).
  double loss_value = 0, value_explained_variance = 0;
};

// The update's options from the learner config, with hindsight cap `cap` and weight `lambda`
// (the configured ones, or the auto values in force).
UpdateOptions update_options(const LearnerConfig& config, double cap, double lambda);

// `reference` may be null (kl_beta must then be 0); `value` is PPO's critic (null otherwise),
// its parameters in `optimizer` beside the policy's.
UpdateStats update(policy::PolicyNet& net, torch::optim::Optimizer& optimizer, const StepBatch& batch,
                   const UpdateOptions& options, std::mt19937_64& rng, policy::PolicyNet* reference,
                   ValueHead* value = nullptr);

// One sample's view for `lfh-learner loss --json`.
struct SampleTerm {
  int64_t row = 0;
  bool hindsight = false;
  double advantage = 0, new_logprob = 0, old_logprob = 0, ratio = 0;
  bool clipped = false;
};
struct LossReport {
  double loss_grpo = 0, loss_hindsight = 0, loss_hindsight_capped = 0, kl = 0, loss = 0;
  double clip_frac_grpo = 0, clip_frac_hindsight = 0;
  std::vector<SampleTerm> samples;
};
// Every loss term of the batch taken as one micro batch, without touching the network. Not for
// PPO (throws lfh::Error: the report has no value term).
LossReport loss_report(policy::PolicyNet& net, const StepBatch& batch, const UpdateOptions& options,
                       policy::PolicyNet* reference);

}  // namespace lfh::learner
