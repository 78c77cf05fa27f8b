#include "policy/weights.hpp"

#include <torch/torch.h>

#include "common/error.hpp"
#include "policy/weights_codec.hpp"

namespace lfh::policy {
namespace {

void check_checksum(const PolicyWeights& w) {
  const uint64_t sum = fnv1a64(w.parameters.data(), w.parameters.size());
  if (sum != w.checksum)
    throw Error("policy weights version " + std::to_string(w.version) + " from " + w.learner_id +
                ": checksum mismatch (sample says " + std::to_string(w.checksum) + ", bytes give " +
                std::to_string(sum) + ")");
}

}  // namespace

PolicyWeights make_weights(PolicyNet& net, uint64_t version, const std::string& experiment,
                           const std::string& learner_id) {
  PolicyWeights w;
  w.experiment = experiment;
  w.version = version;
  w.architecture = net->architecture().to_json();
  w.architecture_hash = net->architecture().hash();
  w.parameters = encode_parameters(*net);
  w.checksum = fnv1a64(w.parameters.data(), w.parameters.size());
  w.learner_id = learner_id;
  return w;
}

PolicyNet network_from_weights(const PolicyWeights& w) {
  check_checksum(w);
  const Architecture arch = Architecture::from_json(w.architecture);
  if (arch.hash() != w.architecture_hash)
    throw Error("policy weights version " + std::to_string(w.version) + ": architecture hash " + w.architecture_hash +
                " does not match its architecture text (" + arch.hash() + ")");
  PolicyNet net(arch);
  decode_parameters(w.parameters, *net);
  return net;
}

void apply_weights(const PolicyWeights& w, PolicyNet& net) {
  check_checksum(w);
  const std::string mine = net->architecture().hash();
  if (w.architecture_hash != mine)
    throw Error("policy weights version " + std::to_string(w.version) + " from " + w.learner_id + ": architecture " +
                w.architecture_hash + " differs from this network's " + mine +
                " (another network shape or vocabulary)");
  decode_parameters(w.parameters, *net);
}

}  // namespace lfh::policy
