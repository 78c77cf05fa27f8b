#include "learner/inbox.hpp"

#include <spdlog/spdlog.h>

#include "common/dds.hpp"
#include "common/error.hpp"
#include "learner/pack.hpp"

namespace lfh::learner {

using namespace std::chrono_literals;

Inbox::Inbox(Participant& p, const Config& c, const policy::Architecture& arch, EvalBook& eval)
    : groups_(p),
      hindsight_(p),
      full_(c),
      config_(c.learner),
      experiment_(c.experiment),
      mode_(relabel_mode_from_string(c.relabeler.mode)),
      arch_(arch),
      eval_(eval) {}

bool Inbox::refuse_foreign(const std::string& experiment, const char* what, const std::string& id) {
  if (experiment == experiment_) return false;
  ++foreign_;
  if (foreign_ == 1 || foreign_ % 100 == 0)
    spdlog::error(
        "{} {} belongs to experiment '{}', not '{}': skipped (a stray publisher on this partition?); {} so far", what,
        id, experiment, experiment_, foreign_);
  return true;
}

bool Inbox::refuse_malformed(const TrajectoryGroup& g) {
  try {
    check_group(g, arch_);
    return false;
  } catch (const Error& e) {
    ++malformed_;
    spdlog::error("{}: the group is skipped ({} skipped so far)", e.what(), malformed_);
    return true;
  }
}

bool Inbox::refuse_settings(const TrajectoryGroup& g) {
  std::string why;
  for (const Setting& s : g.settings) {
    std::string here;
    try {
      here = config_value(full_, s.key);
    } catch (const std::exception&) {
      here = "(no such setting here)";
    }
    if (here != s.value) {
      why = s.key + ": " + s.value + " in the group, " + here + " here";
      break;
    }
    // The group's own size against the K it claims.
    if ((s.key == "actor.k" || s.key == "robot.k") && std::to_string(g.trajectories.size()) != s.value) {
      why = s.key + " " + s.value + ", but the group holds " + std::to_string(g.trajectories.size()) + " rollouts";
      break;
    }
  }
  if (why.empty()) return false;
  ++refused_settings_;
  Refusal& r = refusals_[g.actor_id + "/" + g.incarnation];
  r.actor_id = g.actor_id;
  r.incarnation = g.incarnation;
  r.why = why;
  if (r.count++ % 100 == 0)
    spdlog::error(
        "{}'s groups are refused: they were rolled under other settings than this learner's ({}; group "
        "{}, {} refused from it so far): start it with this experiment's config",
        g.actor_id, why, g.group_id, r.count);
  return true;
}

void Inbox::poll(uint64_t version, std::chrono::milliseconds timeout) {
  for (auto& g : groups_.take(timeout, 8)) accept(std::move(g), version);
  for (auto& h : hindsight_.take(0ms, 64)) accept(std::move(h));
}

void Inbox::expire(uint64_t version) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->second.policy_version + config_.max_version_lag < version) {
      ++dropped_stale_;
      answers_.erase(it->first);
      answer_arrived_.erase(it->first);
      arrived_.erase(it->first);
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
  const auto horizon = static_cast<int64_t>(2 * config_.hindsight_timeout_s * 1e9);
  const int64_t now = dds_time();
  for (auto it = answer_arrived_.begin(); it != answer_arrived_.end();) {
    if (now - it->second > horizon && !pending_.count(it->first)) {
      answers_.erase(it->first);
      it = answer_arrived_.erase(it);
      ++answers_dropped_;
    } else {
      ++it;
    }
  }
}

std::vector<TrajectoryGroup> Inbox::take_groups(size_t b) {
  std::vector<TrajectoryGroup> out;
  taken_arrived_.clear();
  while (out.size() < b && !pending_.empty()) {
    const std::string& id = pending_.begin()->first;
    consumed_[id] = group_digest(pending_.begin()->second);
    if (auto it = arrived_.find(id); it != arrived_.end()) {
      taken_arrived_.insert(*it);
      arrived_.erase(it);
    }
    out.push_back(std::move(pending_.begin()->second));
    pending_.erase(pending_.begin());
  }
  return out;
}

bool Inbox::take_answer(const TrajectoryGroup& group, HindsightGroup& out) {
  auto it = answers_.find(group.group_id);
  if (it == answers_.end()) return false;
  out = std::move(it->second);
  answers_.erase(it);
  answer_arrived_.erase(group.group_id);
  // An answer says which rollouts it judged: one computed on another group of this id (a
  // second copy of an actor, a replayed recording) must not reward these.
  const uint64_t digest = group_digest(group);
  if (out.group_digest != 0 && out.group_digest != digest) {
    ++answers_mismatched_;
    spdlog::error(
        "the hindsight answer for group {} was computed on other rollouts (digest {:016x}, the group's "
        "{:016x}): refused, the group trains without one ({} refused so far)",
        group.group_id, out.group_digest, digest, answers_mismatched_);
    return false;
  }
  return true;
}

void Inbox::accept(TrajectoryGroup&& g, uint64_t version) {
  if (refuse_foreign(g.experiment, "group", g.group_id)) return;
  if (g.kind == GroupKind::Eval && eval_.enabled()) eval_.add(g);
  if (g.kind != GroupKind::Train) return;  // EVAL and DEMO groups are not training data
  if (refuse_malformed(g)) return;
  if (refuse_settings(g)) return;
  const uint64_t digest = group_digest(g);
  const auto consumed = consumed_.find(g.group_id);
  const auto pending = pending_.find(g.group_id);
  if (consumed != consumed_.end() || pending != pending_.end()) {
    const uint64_t first = consumed != consumed_.end() ? consumed->second : group_digest(pending->second);
    if (first == digest) {
      spdlog::warn("group {} arrived twice; the second copy is ignored", g.group_id);
    } else {
      ++collisions_;
      spdlog::error(
          "group {} from {} (instance {}) has the id of another group with other rollouts: refused (two "
          "copies of one actor id? lfh-status shows both; {} so far)",
          g.group_id, g.actor_id, g.incarnation, collisions_);
    }
    return;
  }
  if (g.policy_version > version) {
    ++refused_;
    spdlog::error(
        "group {} claims policy version {}, newer than the learner's {}: dropped (another learner on "
        "this experiment?)",
        g.group_id, g.policy_version, version);
    return;
  }
  if (g.policy_version + config_.max_version_lag < version) {
    ++dropped_stale_;
    return;
  }
  if (filter_ && !filter_(g)) return;
  arrived_[g.group_id] = dds_time();
  pending_.emplace(g.group_id, std::move(g));
}

void Inbox::accept(HindsightGroup&& h) {
  if (refuse_foreign(h.experiment, "hindsight answer for", h.group_id)) return;
  if (h.mode != mode_) {
    ++refused_;
    spdlog::error(
        "hindsight answer for {} was made in relabel mode '{}' but this learner runs '{}': ignored "
        "(the relabeler and the learner must share relabeler.mode)",
        h.group_id, to_string(h.mode), to_string(mode_));
    return;
  }
  answer_arrived_[h.group_id] = dds_time();
  answers_[h.group_id] = std::move(h);
}

int64_t Inbox::arrived_ns(const std::string& group_id) const {
  if (auto it = taken_arrived_.find(group_id); it != taken_arrived_.end()) return it->second;
  if (auto it = arrived_.find(group_id); it != arrived_.end()) return it->second;
  return 0;
}

std::map<std::string, size_t> Inbox::pending_by_actor() const {
  std::map<std::string, size_t> n;
  for (const auto& [id, g] : pending_) ++n[g.actor_id];
  return n;
}

}  // namespace lfh::learner
