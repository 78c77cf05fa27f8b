#include "actor/policy_source.hpp"

#include <spdlog/spdlog.h>

#include "common/error.hpp"
#include "common/shutdown.hpp"

namespace lfh::actor {

using namespace std::chrono_literals;

PolicySource::PolicySource(Participant& p, Heartbeat& hb, PolicySourceOptions o, std::string experiment)
    : hb_(hb), experiment_(std::move(experiment)), o_(std::move(o)) {
  policy::Inference::check_device(o_.device);  // at start, not at the first weights
  if (!o_.checkpoint.empty()) {
    inference_ = policy::Inference::from_checkpoint(o_.checkpoint, o_.device);
    spdlog::info("running frozen checkpoint {} (policy version {})", o_.checkpoint, inference_->version());
  } else {
    reader_ = std::make_unique<Reader<PolicyWeights>>(p);
  }
}

bool PolicySource::ready() {
  if (!reader_) return true;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_log = t0;
  for (;;) {
    const bool have_budget = inference_ && used_ < o_.groups_per_version;
    // An evaluation finishes its version before it looks at newer weights.
    if (have_budget && o_.eval_every > 0) return true;
    for (auto& w : reader_->take(have_budget ? 0ms : 200ms, 8)) accept(w);
    if (inference_ && used_ < o_.groups_per_version) return true;
    if (shutdown::requested()) return false;
    if (o_.while_waiting) o_.while_waiting();  // e.g. the learner's verdict on this actor (it may throw)
    if (std::chrono::steady_clock::now() - last_log > 5s) {
      last_log = std::chrono::steady_clock::now();
      const double waited = std::chrono::duration<double>(last_log - t0).count();
      if (inference_)
        spdlog::info("rolled {} group(s) with policy version {}; waiting for the next version ({:.0f} s)", used_,
                     inference_->version(), waited);
      else
        spdlog::info("waiting for the first PolicyWeights (is lfh-learner running on this experiment?) ({:.0f} s)",
                     waited);
    }
  }
}

void PolicySource::take(std::chrono::milliseconds timeout) {
  if (reader_)
    for (auto& w : reader_->take(timeout, 8)) accept(w);
}

// Strangers on the partition: weights of another experiment, or older than the newest taken (a
// replayed recording keeps its samples' creation times), are refused and counted; a learner
// restart republishes with a newer creation time and is taken even at a lower version.
bool PolicySource::stranger(const PolicyWeights& w) {
  std::string why;
  if (w.experiment != experiment_)
    why = "of experiment '" + w.experiment + "', not '" + experiment_ + "'";
  else if (inference_ && w.created_ns < last_created_ns_)
    why = "created before the weights in use (version " + std::to_string(inference_->version()) + ")";
  if (why.empty()) return false;
  ++refused_;
  hb_.set_counter("weights_refused", static_cast<double>(refused_));
  if (refused_ == 1 || refused_ % 100 == 0)
    spdlog::error(
        "refused PolicyWeights version {} from {} {} (a stray publisher on this partition?); {} refused so far",
        w.version, w.learner_id, why, refused_);
  return true;
}

void PolicySource::accept(const PolicyWeights& w) {
  if (stranger(w)) return;
  try {
    if (!inference_) {
      inference_ = policy::Inference::from_weights(w, o_.device);
      spdlog::info("policy version {} received (architecture {})", w.version, w.architecture_hash);
    } else if (w.version != inference_->version()) {
      inference_->apply(w);
      spdlog::debug("policy version {} applied", w.version);
    } else if (w.created_ns != last_created_ns_) {
      // A restarted learner republishes its checkpoint's version: the groups rolled for the
      // first publication died with the old learner, so this version gets its groups again.
      inference_->apply(w);
      spdlog::info("policy version {} republished (learner restart): rolling its groups again", w.version);
    } else {
      return;
    }
    last_created_ns_ = w.created_ns;
    // Versions an evaluating actor does not evaluate get no budget: it waits for the next.
    used_ = o_.eval_every > 0 && w.version % static_cast<uint64_t>(o_.eval_every) != 0 ? o_.groups_per_version : 0;
    hb_.set_counter("policy_version", static_cast<double>(w.version));
  } catch (const Error& e) {
    spdlog::error("refused PolicyWeights: {}; keeping {}", e.what(),
                  inference_ ? "version " + std::to_string(inference_->version()) : "no weights");
    hb_.set_error(e.what());
  }
}

}  // namespace lfh::actor
