// The policy network as a BatchPolicy: one batched forward for the envs still running, the
// action sampled as mean + std * noise with noise from a generator seeded per group (so the
// same seed and weights give the same rollouts), and the log-prob of exactly that action.
#pragma once

#include <cstdint>
#include <string>

#include "actor/rollout.hpp"
#include "policy/inference.hpp"

namespace lfh::actor {

// `explore` false: the mean action (evaluation), log-prob still of that action. The policy is
// evaluated at the given instruction (the group's g); `inference` must outlive the rollout.
BatchPolicy network_policy(policy::Inference& inference, std::string instruction, uint64_t noise_seed, bool explore);

}  // namespace lfh::actor
