#include "learner/train.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/dds.hpp"
#include "common/error.hpp"
#include "common/heartbeat.hpp"
#include "common/shutdown.hpp"
#include "common/topics.hpp"
#include "learner/batch.hpp"
#include "learner/checkpoint.hpp"
#include "learner/exploration.hpp"
#include "learner/update.hpp"
#include "policy/weights.hpp"

namespace lfh::learner {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// EVAL groups of the versions the learner has asked to be evaluated, tallied per version and
// written as one JSON line each once all of a version's episodes are in.
class EvalBook {
 public:
  EvalBook(const TrainOptions& o, const std::string& path) : every_(o.eval_every), episodes_(o.eval_episodes) {
    if (every_ <= 0) return;
    out_.open(path, std::ios::app);
    if (!out_) throw Error("learner: cannot open evaluation file " + path);
  }
  bool enabled() const { return every_ > 0; }
  // Rollouts collected when `version` was published: the x axis of its evaluation.
  void published(uint64_t version, int64_t rollouts) {
    if (enabled() && version % static_cast<uint64_t>(every_) == 0) rollouts_at_[version] = rollouts;
  }
  void add(const TrajectoryGroup& g) {
    auto at = rollouts_at_.find(g.policy_version);
    if (at == rollouts_at_.end()) {
      spdlog::warn("EVAL group {} of policy version {}: not a version this learner evaluates (every {}); ignored",
                   g.group_id, g.policy_version, every_);
      return;
    }
    Tally& per_task = tally_[g.policy_version];
    for (const auto& tr : g.trajectories) {
      ++per_task[g.task_id].first;
      per_task[g.task_id].second += tr.success;
    }
    const auto [episodes, successes] = totals(per_task);
    if (episodes < episodes_) return;
    nlohmann::ordered_json j;
    j["version"] = g.policy_version;
    j["rollouts"] = at->second;
    j["episodes"] = episodes;
    j["success_rate"] = double(successes) / episodes;
    for (const auto& [id, c] : per_task) j["tasks"][id] = {{"episodes", c.first}, {"success", c.second}};
    out_ << j.dump() << "\n";
    out_.flush();
    spdlog::info("eval of policy version {}: success {:.3f} ({}/{} episodes, mean action)", g.policy_version,
                 j["success_rate"].get<double>(), successes, episodes);
    tally_.erase(g.policy_version);
    rollouts_at_.erase(at);
  }
  // True while the newest evaluated version up to `version` has not been written yet (EVAL
  // actors take the newest weights, so an older one may have been skipped for good).
  bool pending(uint64_t version) const {
    auto it = rollouts_at_.upper_bound(version);
    return it != rollouts_at_.begin();
  }
  void drop_pending() {
    for (const auto& [v, r] : rollouts_at_)
      spdlog::warn("no complete evaluation of policy version {} arrived ({} of {} episodes): not written", v,
                   tally_.count(v) ? totals(tally_.at(v)).first : 0, episodes_);
  }

 private:
  using Tally = std::map<std::string, std::pair<int, int>>;  // task id -> episodes, successes
  static std::pair<int, int> totals(const Tally& t) {
    std::pair<int, int> sum{0, 0};
    for (const auto& [id, c] : t) {
      sum.first += c.first;
      sum.second += c.second;
    }
    return sum;
  }
  int every_, episodes_;
  std::ofstream out_;
  std::map<uint64_t, int64_t> rollouts_at_;
  std::map<uint64_t, Tally> tally_;
};

// What the relabeler named for each group it relabeled: the commanded instruction, the hindsight
// one, and how many of the K rollouts achieved the latter (R~ >= 0.5), so that a run shows which
// goals hindsight taught.
nlohmann::ordered_json named_goals(const std::vector<TrajectoryGroup>& groups,
                                   const std::map<std::string, HindsightGroup>& answers) {
  auto out = nlohmann::ordered_json::array();
  for (const auto& g : groups) {
    const auto a = answers.find(g.group_id);
    if (a == answers.end() || a->second.status != HindsightStatus::Relabeled) continue;
    const auto achieved = std::count_if(a->second.rewards.begin(), a->second.rewards.end(), [](float r) { return r >= 0.5f; });
    out.push_back({{"instruction", g.instruction}, {"hindsight", a->second.instruction}, {"achieved", achieved}});
  }
  return out;
}

// The groups and answers that arrive, and the rules for which of them a step may use.
class Inbox {
 public:
  Inbox(Participant& p, const LearnerConfig& c, EvalBook& eval)
      : groups_(p), hindsight_(p), config_(c), mode_(relabel_mode_from_string(c.relabel_mode)), eval_(eval) {}

  // Pulls what arrived within `timeout`.
  void poll(uint64_t version, std::chrono::milliseconds timeout) {
    for (auto& g : groups_.take(timeout, 8)) accept(std::move(g), version);
    for (auto& h : hindsight_.take(0ms, 64)) accept(std::move(h));
  }
  // Drops groups that became too old for `version` (counted).
  void expire(uint64_t version) {
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (it->second.policy_version + config_.max_version_lag < version) {
        ++dropped_stale_;
        answers_.erase(it->first);
        it = pending_.erase(it);
      } else {
        ++it;
      }
    }
  }
  size_t ready() const { return pending_.size(); }
  // The first B pending groups by group_id; their answers move along.
  std::vector<TrajectoryGroup> take_groups(size_t b) {
    std::vector<TrajectoryGroup> out;
    while (out.size() < b && !pending_.empty()) {
      consumed_.insert(pending_.begin()->first);
      out.push_back(std::move(pending_.begin()->second));
      pending_.erase(pending_.begin());
    }
    return out;
  }
  const HindsightGroup* answer(const std::string& group_id) const {
    auto it = answers_.find(group_id);
    return it == answers_.end() ? nullptr : &it->second;
  }
  void forget_answer(const std::string& group_id) { answers_.erase(group_id); }
  uint64_t dropped_stale() const { return dropped_stale_; }
  uint64_t refused() const { return refused_; }

 private:
  void accept(TrajectoryGroup&& g, uint64_t version) {
    if (g.kind == GroupKind::Eval && eval_.enabled()) eval_.add(g);
    if (g.kind != GroupKind::Train) return;  // EVAL and DEMO groups are not training data
    if (consumed_.count(g.group_id) || pending_.count(g.group_id)) {
      spdlog::warn("group {} arrived twice; the second copy is ignored", g.group_id);
      return;
    }
    if (g.policy_version > version) {
      ++refused_;
      spdlog::error("group {} claims policy version {}, newer than the learner's {}: dropped (another learner on "
                    "this experiment?)", g.group_id, g.policy_version, version);
      return;
    }
    if (g.policy_version + config_.max_version_lag < version) {
      ++dropped_stale_;
      return;
    }
    pending_.emplace(g.group_id, std::move(g));
  }
  void accept(HindsightGroup&& h) {
    if (h.mode != mode_) {
      ++refused_;
      spdlog::error("hindsight answer for {} was made in relabel mode '{}' but this learner runs '{}': ignored "
                    "(the relabeler and the learner must share learner.relabel_mode)",
                    h.group_id, to_string(h.mode), to_string(mode_));
      return;
    }
    answers_[h.group_id] = std::move(h);
  }

  Reader<TrajectoryGroup> groups_;
  Reader<HindsightGroup> hindsight_;
  const LearnerConfig& config_;
  RelabelMode mode_;
  EvalBook& eval_;
  std::map<std::string, TrajectoryGroup> pending_;
  std::map<std::string, HindsightGroup> answers_;
  std::set<std::string> consumed_;
  uint64_t dropped_stale_ = 0, refused_ = 0;
};

struct State {
  uint64_t version = 0;
  int64_t step = 0;
  int64_t rollouts = 0;
  double cap = 1e9;
  bool cap_fixed = true;
  std::vector<double> early_losses;
};

std::string rng_text(const std::mt19937_64& rng) {
  std::ostringstream s;
  s << rng;
  return s.str();
}

// --exploration-std: a run from the SFT checkpoint takes it; a resumed one already has it and
// must not silently change noise halfway.
policy::PolicyNet apply_exploration_std(policy::PolicyNet& net, double std, bool resumed) {
  const double had = exploration_std(net);
  if (std <= 0) {
    spdlog::info("exploration std {:.3f} (the {} checkpoint's)", had, resumed ? "resumed" : "initial");
    return net;
  }
  if (resumed) {
    if (!same_exploration_std(std, had))
      throw Error("learner: --exploration-std " + std::to_string(std) + " differs from the resumed checkpoint's " +
                  std::to_string(had) + ": a run keeps the noise it started with");
    return net;
  }
  spdlog::info("exploration std {:.3f} (the initial checkpoint's was {:.3f})", std, had);
  return with_exploration_std(net, std);
}

}  // namespace

std::string config_hash(const LearnerConfig& c) {
  nlohmann::ordered_json j;
  j["algorithm"] = c.algorithm;
  j["relabel_mode"] = c.relabel_mode;
  j["groups_per_step"] = c.groups_per_step;
  j["max_version_lag"] = c.max_version_lag;
  j["epochs"] = c.epochs;
  j["micro_batch"] = c.micro_batch;
  j["global_batch"] = c.global_batch;
  j["lr"] = c.lr;
  j["adam"] = {c.adam_beta1, c.adam_beta2, c.adam_eps, c.weight_decay};
  j["grad_clip"] = c.grad_clip;
  j["clip"] = {c.clip_low, c.clip_high, c.dual_clip, c.log_ratio_limit};
  j["kl_beta"] = c.kl_beta;
  j["hindsight"] = {c.hindsight_lambda, c.hindsight_cap, double(c.auto_cap), double(c.auto_cap_steps), c.auto_cap_quantile};
  j["seed"] = c.seed;
  return fnv1a64_hex(j.dump());
}

int train(const Config& config, const TrainOptions& opt) {
  const LearnerConfig& lc = config.learner;
  const std::string run_dir = "runs/" + config.experiment;
  const std::string ckpt_dir = opt.checkpoint_dir.empty() ? run_dir + "/checkpoints" : opt.checkpoint_dir;
  const std::string metrics_path = opt.metrics.empty() ? run_dir + "/metrics.jsonl" : opt.metrics;
  const std::string chash = config_hash(lc);
  const bool use_hindsight = lc.algorithm == "lfh";

  // The network: from the newest checkpoint when resuming, else from the SFT checkpoint.
  std::optional<std::string> resume_from;
  if (opt.resume) resume_from = newest_checkpoint(ckpt_dir);
  if (!resume_from && opt.init.empty())
    throw Error(opt.resume ? "learner: --resume found no checkpoint in " + ckpt_dir + " and no --init was given"
                           : "learner: --init <SFT checkpoint> is required (or --resume)");
  CheckpointMeta init_meta;
  policy::PolicyNet net = load_policy(resume_from ? *resume_from : opt.init, &init_meta);
  net = apply_exploration_std(net, opt.exploration_std, resume_from.has_value());
  std::optional<policy::PolicyNet> reference;
  if (lc.kl_beta > 0) {
    // The reference samples with the run's noise too, or k3 would not be 0 at the reference.
    policy::PolicyNet ref = load_policy(opt.init.empty() ? *resume_from : opt.init);
    const double run_std = exploration_std(net);
    if (!same_exploration_std(exploration_std(ref), run_std)) ref = with_exploration_std(ref, run_std);
    reference.emplace(ref);
  }
  std::vector<torch::Tensor> params;
  for (const auto& p : net->parameters())
    if (p.requires_grad()) params.push_back(p);
  torch::optim::AdamW optimizer(params, torch::optim::AdamWOptions(lc.lr)
                                            .betas({lc.adam_beta1, lc.adam_beta2})
                                            .eps(lc.adam_eps)
                                            .weight_decay(lc.weight_decay));
  std::mt19937_64 rng(lc.seed);
  State st;
  st.cap = lc.hindsight_cap;
  st.cap_fixed = !lc.auto_cap;
  if (resume_from) {
    const CheckpointMeta m = load_checkpoint(*resume_from, net, &optimizer, chash);
    std::istringstream(m.rng_state) >> rng;
    st.version = m.version;
    st.step = m.step;
    st.rollouts = m.rollouts;
    st.cap = m.cap;
    st.cap_fixed = m.cap_fixed;
    st.early_losses = m.early_hindsight_losses;
    spdlog::info("resumed from {} (step {}, policy version {})", *resume_from, st.step, st.version);
  } else {
    spdlog::info("starting from SFT checkpoint {}", opt.init);
  }
  spdlog::info("policy: {} parameters, architecture {}; algorithm {}{}, B={} groups/step, lag {}",
               policy::parameter_count(*net), net->architecture().hash(), lc.algorithm,
               use_hindsight ? " (relabel mode " + lc.relabel_mode + ")" : "", lc.groups_per_step, lc.max_version_lag);

  Domain domain(config.transport);
  Participant participant(domain, config.experiment);
  Heartbeat heartbeat(participant, config.experiment, "learner", opt.learner_id);
  Writer<PolicyWeights> weights_writer(participant);
  std::filesystem::create_directories(std::filesystem::path(metrics_path).parent_path());
  const std::string eval_path = opt.eval_metrics.empty()
                                    ? (std::filesystem::path(metrics_path).parent_path() / "eval.jsonl").string()
                                    : opt.eval_metrics;
  EvalBook eval(opt, eval_path);
  Inbox inbox(participant, lc, eval);
  std::ofstream metrics(metrics_path, std::ios::app);
  if (!metrics) throw Error("learner: cannot open metrics file " + metrics_path);

  const auto publish = [&] {
    auto w = policy::make_weights(net, st.version, config.experiment, opt.learner_id);
    w.created_ns = dds_time();
    weights_writer.write(w);
    heartbeat.set_counter("version", static_cast<double>(st.version));
  };
  const auto checkpoint = [&] {
    CheckpointMeta m;
    m.version = st.version;
    m.step = st.step;
    m.architecture = net->architecture().to_json();
    m.config_hash = chash;
    m.rng_state = rng_text(rng);
    m.rollouts = st.rollouts;
    m.cap = st.cap;
    m.cap_fixed = st.cap_fixed;
    m.early_hindsight_losses = st.early_losses;
    const std::string where = save_checkpoint(ckpt_dir, m, net, &optimizer);
    spdlog::info("checkpoint {}", where);
  };
  publish();
  eval.published(st.version, st.rollouts);
  spdlog::info("published policy version {}; waiting for {} group(s) of it", st.version, lc.groups_per_step);
  heartbeat.set_state(ProcessState::Running);
  const policy::Tokenizer tokenizer(net->architecture());
  const auto run_start = Clock::now();
  const int64_t first_step = st.step;
  int64_t last_checkpoint_step = st.step;

  while (!shutdown::requested() && (lc.steps == 0 || st.step < lc.steps)) {
    // 1. Wait for B groups of the current version (or within the lag).
    const auto t_wait = Clock::now();
    auto last_log = Clock::now();
    heartbeat.set_state(ProcessState::Waiting);
    while (!shutdown::requested() && inbox.ready() < size_t(lc.groups_per_step)) {
      inbox.poll(st.version, 200ms);
      if (seconds_since(last_log) > 10) {
        spdlog::info("step {}: waiting for groups of policy version {}: {}/{} so far ({:.0f} s)", st.step + 1,
                     st.version, inbox.ready(), lc.groups_per_step, seconds_since(t_wait));
        last_log = Clock::now();
      }
    }
    if (shutdown::requested()) break;
    std::vector<TrajectoryGroup> groups = inbox.take_groups(lc.groups_per_step);
    // 2. For LfH, the relabeler's answer to each of them.
    std::map<std::string, HindsightGroup> answers;
    std::vector<std::string> missing;
    if (use_hindsight) {
      const auto t_h = Clock::now();
      for (;;) {
        missing.clear();
        for (const auto& g : groups)
          if (!inbox.answer(g.group_id)) missing.push_back(g.group_id);
        if (missing.empty() || shutdown::requested() || seconds_since(t_h) > lc.hindsight_timeout_s) break;
        inbox.poll(st.version, 100ms);
      }
      for (const auto& id : missing)
        spdlog::error("step {}: no hindsight answer for group {} within {} s: it trains without one (is "
                      "lfh-relabeler running on experiment '{}'?)", st.step + 1, id, lc.hindsight_timeout_s,
                      config.experiment);
      for (const auto& g : groups)
        if (const auto* h = inbox.answer(g.group_id)) {
          answers.emplace(g.group_id, *h);
          inbox.forget_answer(g.group_id);
        }
    }
    const double wait_s = seconds_since(t_wait);
    heartbeat.set_state(ProcessState::Running);

    // 3. The update.
    const auto t_compute = Clock::now();
    StepBatch batch = build_batch(groups, answers, tokenizer, net->architecture());
    const UpdateStats us = update(net, optimizer, batch, update_options(lc, st.cap), rng,
                                  reference ? &*reference : nullptr);
    const double compute_s = seconds_since(t_compute);
    ++st.step;
    ++st.version;
    if (!st.cap_fixed) {
      st.early_losses.insert(st.early_losses.end(), us.hindsight_losses.begin(), us.hindsight_losses.end());
      if (st.step >= lc.auto_cap_steps && !st.early_losses.empty()) {
        st.cap = quantile(st.early_losses, lc.auto_cap_quantile);
        st.cap_fixed = true;
        spdlog::info("auto cap: c = {:.4f}, the {:.0f}th percentile of {} hindsight losses of the first {} steps",
                     st.cap, 100 * lc.auto_cap_quantile, st.early_losses.size(), st.step);
      }
    }

    // 4. Publish the next version.
    const auto t_pub = Clock::now();
    publish();
    const double publish_s = seconds_since(t_pub);

    // 5. Metrics.
    int trajectories = 0, successes = 0;
    std::map<std::string, int> outcomes;
    int grpo_groups = 0, hind_groups = 0;
    for (const auto& g : groups)
      for (const auto& t : g.trajectories) {
        ++trajectories;
        successes += t.success;
      }
    for (const auto& u : batch.groups) {
      grpo_groups += u.grpo;
      hind_groups += u.hindsight;
      // "missing": no answer came within the timeout (NOT_SELECTED is the relabeler's answer).
      if (use_hindsight) ++outcomes[answers.count(u.group_id) ? to_string(u.status) : "missing"];
    }
    st.rollouts += trajectories;
    eval.published(st.version, st.rollouts);
    nlohmann::ordered_json j;
    j["step"] = st.step;
    j["version"] = st.version;
    j["algorithm"] = lc.algorithm;
    j["rollouts"] = st.rollouts;
    j["groups"] = groups.size();
    j["train_success"] = trajectories ? double(successes) / trajectories : 0.0;
    j["groups_kept"] = groups.empty() ? 0.0 : double(batch.groups_kept()) / groups.size();
    j["groups_grpo"] = grpo_groups;
    j["groups_hindsight"] = hind_groups;
    j["relabel"] = outcomes;
    if (use_hindsight) j["hindsight"] = named_goals(groups, answers);
    j["samples_grpo"] = batch.orig_samples;
    j["samples_hindsight"] = batch.hind_samples;
    j["dropped_stale"] = inbox.dropped_stale();
    j["refused"] = inbox.refused();
    j["loss"] = us.loss;
    j["loss_grpo"] = us.loss_grpo;
    j["loss_hindsight"] = us.loss_hindsight;
    j["loss_hindsight_capped"] = us.loss_hindsight_capped;
    j["kl"] = us.kl;
    j["clip_frac_grpo"] = us.clip_frac_grpo;
    j["clip_frac_hindsight"] = us.clip_frac_hindsight;
    j["dual_clip_frac"] = us.dual_clip_frac;
    j["cap"] = st.cap;
    j["cap_bind_frac"] = us.cap_bind_frac;
    j["ratio_grpo_max_dev_first"] = us.ratio_grpo_max_dev_first;
    j["ratio_hindsight_q"] = {us.ratio_hindsight_q10, us.ratio_hindsight_q50, us.ratio_hindsight_q90};
    j["grad_norm"] = us.grad_norm;
    j["grad_norm_grpo"] = us.grad_norm_grpo;
    j["grad_norm_hindsight"] = us.grad_norm_hindsight;
    j["optimizer_steps"] = us.optimizer_steps;
    j["time_wait_s"] = wait_s;
    j["time_compute_s"] = compute_s;
    j["time_publish_s"] = publish_s;
    j["wall_s"] = seconds_since(run_start);
    metrics << j.dump() << "\n";
    metrics.flush();
    heartbeat.set_counter("step", static_cast<double>(st.step));
    heartbeat.set_counter("rollouts", static_cast<double>(st.rollouts));

    const double per_step = seconds_since(run_start) / static_cast<double>(st.step - first_step);
    const std::string eta = lc.steps ? fmt::format(", ETA {:.0f} s", per_step * double(lc.steps - st.step)) : "";
    spdlog::info("step {}{} | rollouts {} | success {:.2f} | kept {}/{} (grpo {}, hindsight {}){} | loss {:.4f} "
                 "| wait {:.1f} s, compute {:.1f} s{}",
                 st.step, lc.steps ? "/" + std::to_string(lc.steps) : "", st.rollouts,
                 trajectories ? double(successes) / trajectories : 0.0, batch.groups_kept(), groups.size(), grpo_groups,
                 hind_groups, use_hindsight ? " | relabel " + j["relabel"].dump() : "", us.loss, wait_s, compute_s, eta);
    if (st.step % lc.checkpoint_every == 0) {
      checkpoint();
      last_checkpoint_step = st.step;
    }
    inbox.expire(st.version);
  }
  heartbeat.set_state(ProcessState::Stopping);
  if (st.step != last_checkpoint_step || !newest_checkpoint(ckpt_dir)) checkpoint();
  if (eval.enabled() && !shutdown::requested()) {
    // The last evaluations are still being rolled: wait for them (a signal cuts this short).
    const auto t0 = Clock::now();
    while (eval.pending(st.version) && !shutdown::requested() && seconds_since(t0) < opt.eval_timeout_s)
      inbox.poll(st.version, 200ms);
  }
  if (eval.enabled()) eval.drop_pending();
  dds_wait_for_acks(weights_writer.handle(), DDS_SECS(5));
  spdlog::info("stopped after step {} (policy version {}, {} rollouts)", st.step, st.version, st.rollouts);
  return 0;
}

}  // namespace lfh::learner
