// The exploration noise of an RL run, set when it starts from an SFT checkpoint: the paper's
// noise-level ablation. The log-std is part of the architecture (BC never trains it), so a
// different noise is a different architecture: a network rebuilt with it, every other parameter
// copied, its hash and checkpoints saying which noise the run had.
#pragma once

#include "policy/network.hpp"

namespace lfh::learner {

// A copy of `net` whose exploration std (per action component, in action units) is `std`.
// Throws lfh::Error when std is not positive and finite, or below the architecture's floor
// exp(log_std_min).
policy::PolicyNet with_exploration_std(policy::PolicyNet& net, double std);

// The exploration std `net` samples with (exp of its log-std, component 0; they are all equal
// unless learnt).
double exploration_std(const policy::PolicyNet& net);

// Whether two exploration stds are the same noise, to the precision a checkpoint keeps it (a
// float log-std): what a resume and the KL reference compare with.
bool same_exploration_std(double a, double b);

}  // namespace lfh::learner
