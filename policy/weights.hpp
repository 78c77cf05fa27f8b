// PolicyWeights samples <-> a policy network: what the learner publishes and what an actor
// accepts. An actor refuses a sample whose checksum does not match its bytes, or whose
// architecture hash is not the one of the network it runs, and keeps the weights it had.
#pragma once

#include <memory>
#include <string>

#include "common/messages.hpp"
#include "policy/network.hpp"

namespace lfh::policy {

PolicyWeights make_weights(PolicyNet& net, uint64_t version, const std::string& experiment,
                           const std::string& learner_id);

// Builds a network of the sample's architecture (for a process that has none yet). Throws
// lfh::Error when the checksum or the architecture text is bad.
PolicyNet network_from_weights(const PolicyWeights& w);

// Copies the sample's parameters into `net`. Throws lfh::Error (net unchanged) on a checksum
// mismatch, an architecture hash other than net's, or a malformed parameter block.
void apply_weights(const PolicyWeights& w, PolicyNet& net);

}  // namespace lfh::policy
