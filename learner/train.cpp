#include "learner/train.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <torch/torch.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "common/peer_watch.hpp"
#include "learner/work_planner.hpp"
#include "common/dds.hpp"
#include "common/error.hpp"
#include "common/heartbeat.hpp"
#include "common/shutdown.hpp"
#include "common/topics.hpp"
#include "learner/batch.hpp"
#include "learner/eval_book.hpp"
#include "learner/exploration.hpp"
#include "learner/inbox.hpp"
#include "learner/run_state.hpp"
#include "learner/step_record.hpp"
#include "learner/update.hpp"
#include "policy/checkpoint.hpp"
#include "policy/device.hpp"
#include "policy/weights.hpp"

namespace lfh::learner {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Where a run's files go.
struct Paths {
  std::string checkpoints, metrics, eval;
};

Paths paths_for(const Config& config, const TrainOptions& opt) {
  const std::string run_dir = "runs/" + config.experiment;
  Paths p;
  p.checkpoints = opt.checkpoint_dir.empty() ? run_dir + "/checkpoints" : opt.checkpoint_dir;
  p.metrics = opt.metrics.empty() ? run_dir + "/metrics.jsonl" : opt.metrics;
  p.eval = opt.eval_metrics.empty() ? (std::filesystem::path(p.metrics).parent_path() / "eval.jsonl").string()
                                    : opt.eval_metrics;
  return p;
}

// learner.exploration_std: a run from the SFT checkpoint takes it; a resumed one already has it and
// must not silently change noise halfway.
policy::PolicyNet apply_exploration_std(policy::PolicyNet& net, double std, bool resumed) {
  const double had = exploration_std(net);
  if (std <= 0) {
    spdlog::info("exploration std {:.3f} (the {} checkpoint's)", had, resumed ? "resumed" : "initial");
    return net;
  }
  if (resumed) {
    if (!same_exploration_std(std, had))
      throw Error("learner: learner.exploration_std " + std::to_string(std) +
                  " differs from the resumed checkpoint's " + std::to_string(had) +
                  ": a run keeps the noise it started with");
    return net;
  }
  spdlog::info("exploration std {:.3f} (the initial checkpoint's was {:.3f})", std, had);
  return with_exploration_std(net, std);
}

// The network and what trains it: from the newest checkpoint when resuming, else from the
// initial (SFT) checkpoint; the frozen KL reference when kl_beta > 0; PPO's value head (a
// fresh one, predicting 0, when starting from the initial checkpoint).
struct Model {
  torch::Device device{torch::kCPU};
  policy::PolicyNet net{nullptr};
  std::optional<policy::PolicyNet> reference;
  std::optional<ValueHead> value;
  std::unique_ptr<torch::optim::AdamW> optimizer;
  RunState state;

  // The value head as the checkpoint code takes it: null unless the algorithm has a critic.
  torch::nn::Module* value_module() { return value ? value->get() : nullptr; }
};

// AdamW's moments follow the parameters to the device (a checkpoint loads them on the CPU).
void move_optimizer_state(torch::optim::AdamW& optimizer, const torch::Device& device) {
  for (auto& [key, state] : optimizer.state()) {
    auto& s = static_cast<torch::optim::AdamWParamState&>(*state);
    s.exp_avg(s.exp_avg().to(device));
    s.exp_avg_sq(s.exp_avg_sq().to(device));
    if (s.max_exp_avg_sq().defined()) s.max_exp_avg_sq(s.max_exp_avg_sq().to(device));
  }
}

// Between the checkpoints of checkpoint_every (the ones evaluated and kept), the newest step
// is also saved here, so that no completed step is lost to a crash; only the newest is kept.
std::string resume_dir(const Paths& paths) { return paths.checkpoints + "/resume"; }

// The newest of the kept checkpoints and the resume point, by step.
std::optional<std::string> newest_resumable(const Paths& paths) {
  auto kept = policy::newest_checkpoint(paths.checkpoints);
  auto point = policy::newest_checkpoint(resume_dir(paths));
  if (!kept || !point) return kept ? kept : point;
  return std::filesystem::path(*point).filename() > std::filesystem::path(*kept).filename() ? point : kept;
}

// Removes the step_* checkpoints of `dir` but the newest `keep` and the one of version `best`
// (a checkpoint's step is its policy version).
void prune_checkpoints(const std::string& dir, int keep, std::optional<uint64_t> best) {
  std::vector<std::filesystem::path> steps;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().rfind("step_", 0) == 0) steps.push_back(e.path());
  std::sort(steps.begin(), steps.end());
  char best_name[32] = "";
  if (best) std::snprintf(best_name, sizeof best_name, "step_%06llu", static_cast<unsigned long long>(*best));
  for (size_t i = 0; i + static_cast<size_t>(keep) < steps.size(); ++i) {
    if (steps[i].filename() == best_name) continue;
    std::error_code ec;
    std::filesystem::remove_all(steps[i], ec);
    if (ec) spdlog::warn("learner.keep_checkpoints: cannot remove {}: {}", steps[i].string(), ec.message());
  }
}

// What of an earlier run is at `paths`: its checkpoints and non-empty metrics files.
std::vector<std::string> earlier_run(const Paths& paths) {
  std::vector<std::string> found;
  if (policy::newest_checkpoint(paths.checkpoints) || policy::newest_checkpoint(resume_dir(paths)))
    found.push_back(paths.checkpoints);
  for (const std::string& f : {paths.metrics, paths.eval}) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(f, ec) && std::filesystem::file_size(f, ec) > 0) found.push_back(f);
  }
  return found;
}

// A fresh start never lands in a folder that holds a run: its steps would be appended to the
// old run's metrics and its early checkpoints would overwrite the old ones while the old later
// ones stay, for a --resume to take. --force-new moves the old run aside instead.
void claim_run_folder(const Paths& paths, const TrainOptions& opt) {
  if (opt.resume) return;
  const std::vector<std::string> found = earlier_run(paths);
  if (found.empty()) return;
  std::string list;
  for (const auto& f : found) list += (list.empty() ? "" : ", ") + f;
  if (!opt.force_new)
    throw Error("learner: " + list + " already hold(s) a training run; --resume continues it, --force-new moves it " +
                "aside and starts afresh (never both in one folder)");
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", std::gmtime(&now));
  for (const auto& f : found) {
    const std::string aside = f + ".previous-" + stamp;
    std::error_code ec;
    std::filesystem::rename(f, aside, ec);
    if (ec) throw Error("learner: --force-new cannot move " + f + " to " + aside + ": " + ec.message());
    spdlog::warn("--force-new: the earlier run's {} moved to {}", f, aside);
  }
}

// The hash a checkpoint must carry to be resumed: this build's, or for a checkpoint of a build
// that hashed a hand-kept list, that list's hash of this config (the new checkpoints carry the
// full one).
std::string hash_to_resume(const std::string& checkpoint, const std::string& chash, const std::string& legacy) {
  const std::string written = policy::read_checkpoint_meta(checkpoint).config_hash;
  if (written == chash || written != legacy) return chash;
  spdlog::info("{}: an older build's checkpoint (config hash {}); its settings match this config's", checkpoint,
               written);
  return legacy;
}

Model open_model(const LearnerConfig& lc, const TrainOptions& opt, const Paths& paths, const std::string& chash,
                 const std::string& legacy_hash) {
  std::optional<std::string> resume_from;
  if (opt.resume) resume_from = newest_resumable(paths);
  if (!resume_from && opt.init.empty())
    throw Error(opt.resume
                    ? "learner: --resume found no checkpoint in " + paths.checkpoints + " and no --init was given"
                    : "learner: --init <SFT checkpoint> is required (or --resume)");
  Model m;
  m.device = policy::device_for("learner.device", lc.device);
  m.net = policy::load_policy(resume_from ? *resume_from : opt.init);
  m.net = apply_exploration_std(m.net, lc.exploration_std, resume_from.has_value());
  m.net->to(m.device);
  if (lc.kl_beta > 0) {
    // The reference samples with the run's noise too, or k3 would not be 0 at the reference.
    policy::PolicyNet ref = policy::load_policy(opt.init.empty() ? *resume_from : opt.init);
    const double run_std = exploration_std(m.net);
    if (!same_exploration_std(exploration_std(ref), run_std)) ref = with_exploration_std(ref, run_std);
    ref->to(m.device);
    m.reference.emplace(ref);
  }
  std::vector<torch::Tensor> params;
  for (const auto& p : m.net->parameters())
    if (p.requires_grad()) params.push_back(p);
  if (uses_critic(lc)) {
    m.value.emplace(ValueHead(m.net->architecture().hidden));
    (*m.value)->to(m.device);
    for (const auto& p : (*m.value)->parameters()) params.push_back(p);
  }
  m.optimizer = std::make_unique<torch::optim::AdamW>(params, torch::optim::AdamWOptions(lc.lr)
                                                                  .betas({lc.adam_beta1, lc.adam_beta2})
                                                                  .eps(lc.adam_eps)
                                                                  .weight_decay(lc.weight_decay));
  if (resume_from) {
    m.state =
        RunState::restored(policy::load_checkpoint(*resume_from, m.net, m.optimizer.get(),
                                                   hash_to_resume(*resume_from, chash, legacy_hash), m.value_module()),
                           lc);
    m.net->to(m.device);
    if (m.value) (*m.value)->to(m.device);
    move_optimizer_state(*m.optimizer, m.device);
    spdlog::info("resumed from {} (step {}, policy version {})", *resume_from, m.state.step, m.state.version);
  } else {
    m.state = RunState::fresh(lc);
    spdlog::info("starting from SFT checkpoint {}", opt.init);
  }
  return m;
}

// Two learners in one experiment overwrite each other's PolicyWeights and split its groups:
// said once per other learner (a stranger, or a second copy of a launch), and it keeps going —
// which one should stop is the operator's call.
void warn_other_learners(const PeerWatch& peers, std::set<std::string>& warned) {
  for (const auto& s : peers.others("learner", 5.0)) {
    const std::string who = s.process_id + "@" + s.host + ":" + std::to_string(s.pid);
    if (!warned.insert(who).second) continue;
    spdlog::warn(
        "another learner publishes in this experiment: {} on {} (pid {}); two learners overwrite "
        "each other's PolicyWeights and split the actors' groups — stop one of them",
        s.process_id, s.host, s.pid);
  }
}

// Which relabelers are alive, and since when (this learner's clock, from the first heartbeat
// it saw in state RUNNING, which a relabeler sends once its group reader exists). A group that
// reached this learner before any live relabeler was running never reached one either (the
// stream is volatile); one that arrived just after may have come before the relabeler's
// reader matched the actor. Arrival times, not publication times, so that the hosts' clocks
// need not agree.
struct RelabelerWatch {
  static constexpr double kSilentS = 5.0;  // heartbeats come about once a second
  static constexpr double kMatchS = 2.0;   // discovery after the reader exists
  enum class Chance { None, Maybe, Sure };
  struct Since {
    std::string host;
    int32_t pid = 0;
    int64_t ns = 0;
  };
  std::map<std::string, Since> running;  // process_id -> first RUNNING heartbeat of that process
  bool ever = false;                     // some relabeler was heard running
  bool outage = false;                   // said once per outage

  void update(const PeerWatch& peers) {
    std::map<std::string, Since> now;
    for (const auto& r : peers.others("relabeler", kSilentS)) {
      if (r.state != ProcessState::Running) continue;
      const auto it = running.find(r.process_id);
      const bool same = it != running.end() && it->second.pid == r.pid && it->second.host == r.host;
      now[r.process_id] = same ? it->second : Since{r.host, r.pid, dds_time()};
    }
    running = std::move(now);
    ever = ever || !running.empty();
  }
  // Whether a live relabeler had the group: surely (running, and matched, when it arrived),
  // maybe (it arrived within 2 s of one coming up), or not.
  Chance chance(int64_t arrived_ns) const {
    Chance best = Chance::None;
    for (const auto& [id, since] : running) {
      if (arrived_ns >= since.ns + static_cast<int64_t>(kMatchS * 1e9)) return Chance::Sure;
      // The first RUNNING heartbeat reaches this learner up to a heartbeat period late.
      if (arrived_ns >= since.ns - static_cast<int64_t>(kMatchS * 1e9)) best = Chance::Maybe;
    }
    return best;
  }
};

// Whose groups this learner refuses for their settings: a counter per actor instance in the
// heartbeat ("refused:<actor id>/<instance>", which the actor watches: it stops after a few) and
// the newest reason as its last error (which lfh-status shows).
void tell_refusals(Heartbeat& heartbeat, const Inbox& inbox) {
  for (const auto& [key, r] : inbox.refusals()) heartbeat.set_counter("refused:" + key, static_cast<double>(r.count));
  if (!inbox.refusals().empty()) {
    const auto& last = inbox.refusals().rbegin()->second;
    heartbeat.set_error("refusing " + last.actor_id + "'s groups: " + last.why);
  }
}

// Step 1: B groups of the current version (or within the lag), logging every 10 s while it
// waits what it has from whom and which actors it hears (a silent one is what is missing).
// Empty when shutdown was requested.
std::vector<TrajectoryGroup> wait_for_groups(Inbox& inbox, PeerWatch& peers, WorkPlanner* planner,
                                             RelabelerWatch& relabelers, std::set<std::string>& warned,
                                             const RunState& st, const LearnerConfig& lc, Heartbeat& heartbeat) {
  const auto t0 = Clock::now();
  auto last_log = t0;
  while (!shutdown::requested() && inbox.ready() < size_t(lc.groups_per_step)) {
    inbox.poll(st.version, 200ms);
    tell_refusals(heartbeat, inbox);
    peers.poll();
    warn_other_learners(peers, warned);
    if (planner) planner->refresh(peers);
    relabelers.update(peers);
    if (seconds_since(last_log) > 10) {
      std::string from;
      for (const auto& [actor, n] : inbox.pending_by_actor())
        from += (from.empty() ? "" : ", ") + actor + " " + std::to_string(n);
      spdlog::info("step {}: waiting for groups of policy version {}: {}/{} so far{} ({:.0f} s); actors: {}",
                   st.step + 1, st.version, inbox.ready(), lc.groups_per_step, from.empty() ? "" : " (" + from + ")",
                   seconds_since(t0), peers.describe("actor", 5.0));
      last_log = Clock::now();
    }
  }
  if (shutdown::requested()) return {};
  return inbox.take_groups(lc.groups_per_step);
}

// Step 2 (LfH): the relabeler's answer to each group, waiting up to the hindsight timeout; a
// group without one trains without hindsight (logged, and counted as "missing" in the metrics).
// The step waits only for groups a live relabeler can answer (RelabelerWatch; 2 s for one that
// arrived as a relabeler came up): with none alive (stopped, or silent for 5 s; or none heard
// within 30 s of the start) it says so, once per outage, and trains at once; a relabeler
// started again answers the groups that arrive after it came up.
std::map<std::string, HindsightGroup> collect_answers(Inbox& inbox, PeerWatch& peers, RelabelerWatch& relabelers,
                                                      const std::vector<TrajectoryGroup>& groups, const RunState& st,
                                                      const Config& config, double run_s) {
  constexpr double kGraceS = 30.0;  // at the start: how long to wait for a first relabeler
  const double timeout_s = config.learner.hindsight_timeout_s;
  const auto t0 = Clock::now();
  std::vector<std::string> missing;
  size_t waited_for = 0;
  for (;;) {
    peers.poll();
    relabelers.update(peers);
    const double waited_s = seconds_since(t0);
    const bool early = !relabelers.ever && run_s + waited_s < kGraceS;
    missing.clear();
    waited_for = 0;
    for (const auto& g : groups) {
      if (inbox.has_answer(g.group_id)) continue;
      missing.push_back(g.group_id);
      const auto c = relabelers.chance(inbox.arrived_ns(g.group_id));
      if (early || c == RelabelerWatch::Chance::Sure ||
          (c == RelabelerWatch::Chance::Maybe && waited_s < RelabelerWatch::kMatchS))
        ++waited_for;
    }
    if (waited_for == 0 || shutdown::requested() || waited_s > timeout_s) break;
    inbox.poll(st.version, 100ms);
  }
  const bool none_alive = relabelers.running.empty();
  if (none_alive && !missing.empty()) {
    if (!relabelers.outage)
      spdlog::error(
          "step {}: no relabeler is alive in experiment '{}' (relabelers: {}): {} group(s) train without a "
          "hindsight answer, and later steps do not wait for one until a relabeler is heard again",
          st.step + 1, config.experiment, peers.describe("relabeler", RelabelerWatch::kSilentS), missing.size());
    relabelers.outage = true;
  } else {
    if (relabelers.outage && !none_alive) spdlog::info("step {}: a relabeler is answering again", st.step + 1);
    relabelers.outage = none_alive;
    for (const auto& id : missing)
      spdlog::error(
          "step {}: no hindsight answer for group {} ({}): it trains without one (is lfh-relabeler running on "
          "experiment '{}'?)",
          st.step + 1, id,
          waited_for ? "none within " + std::to_string(int(timeout_s)) + " s"
                     : "it arrived before a relabeler was up, or as one came up",
          config.experiment);
  }
  std::map<std::string, HindsightGroup> answers;
  for (const auto& g : groups) {
    HindsightGroup h;
    if (inbox.take_answer(g, h)) answers.emplace(g.group_id, std::move(h));
  }
  return answers;
}

// Step 6: the terminal's line for a step.
void log_step(const StepRecord& r, const LearnerConfig& lc, double seconds_per_step) {
  const std::string eta = lc.steps ? fmt::format(", ETA {:.0f} s", seconds_per_step * double(lc.steps - r.step)) : "";
  spdlog::info(
      "step {}{} | rollouts {} | success {:.2f} | kept {}/{} (grpo {}, hindsight {}){} | loss {:.4f} "
      "| wait {:.1f} s, compute {:.1f} s{}",
      r.step, lc.steps ? "/" + std::to_string(lc.steps) : "", r.rollouts, r.train_success(), r.groups_kept, r.groups,
      r.groups_grpo, r.groups_hindsight, r.hindsight_run ? " | relabel " + nlohmann::json(r.relabel).dump() : "",
      r.update.loss, r.wait_s, r.compute_s, eta);
}

}  // namespace

namespace {

// Settings of the learner section that do not change what an update does: everything else is
// hashed, so a setting added later is in the hash unless it is named here.
const std::set<std::string> kNotHashed = {"learner.steps", "learner.checkpoint_every", "learner.keep_checkpoints",
                                          "learner.hindsight_timeout_s", "learner.device",
                                          // checked on its own at resume, with its own message
                                          "learner.exploration_std"};

void hash_lines(const YAML::Node& n, const std::string& prefix, std::string& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) hash_lines(kv.second, prefix + "." + kv.first.as<std::string>(), out);
    return;
  }
  if (kNotHashed.count(prefix) || prefix.rfind("learner.sft.", 0) == 0) return;  // SFT is not the RL update
  YAML::Emitter e;
  e << YAML::Flow << n;
  out += prefix + "=" + e.c_str() + "\n";
}

}  // namespace

std::string config_hash(const Config& config) {
  // The learner section as every process reads it (dump_config: defaults included), and the
  // relabel mode its hindsight answers are made in.
  std::string lines;
  hash_lines(YAML::Load(dump_config(config))["learner"], "learner", lines);
  lines += "relabeler.mode=" + config.relabeler.mode + "\n";
  return "2:" + fnv1a64_hex(lines);
}

// Before every learner setting was hashed (a hand-kept list that left learner.hindsight_fade
// out): accepted at resume so that runs of older builds continue.
std::string legacy_config_hash(const Config& config) {
  const LearnerConfig& c = config.learner;
  nlohmann::ordered_json j;
  j["algorithm"] = c.algorithm;
  j["relabel_mode"] = config.relabeler.mode;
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
  j["hindsight"] = {c.hindsight_lambda, c.hindsight_cap, double(c.auto_cap), double(c.auto_cap_steps),
                    c.auto_cap_quantile};
  // Added later: hashed only when set away from their defaults, so older runs still resume.
  if (c.auto_lambda) j["auto_lambda"] = true;
  if (c.hindsight_pull != 1) j["hindsight_pull"] = c.hindsight_pull;
  if (c.lambda_rule != "gradient") j["lambda_rule"] = c.lambda_rule;
  if (c.hindsight_ratio != "paper") j["hindsight_ratio"] = {c.hindsight_ratio, c.hindsight_weight_cap};
  if (c.kl_hindsight) j["kl_hindsight"] = true;
  if (uses_critic(c)) j["ppo"] = {c.ppo.gamma, c.ppo.gae_lambda, c.ppo.value_coef};
  j["seed"] = c.seed;
  return fnv1a64_hex(j.dump());
}

int train(const Config& config, const TrainOptions& opt) {
  const LearnerConfig& lc = config.learner;
  const Paths paths = paths_for(config, opt);
  const std::string chash = config_hash(config);
  const bool use_hindsight = uses_hindsight(lc);
  claim_run_folder(paths, opt);
  Model model = open_model(lc, opt, paths, chash, legacy_config_hash(config));
  policy::PolicyNet& net = model.net;
  RunState& st = model.state;
  spdlog::info("policy: {} parameters, architecture {}; algorithm {}{}, B={} groups/step, lag {}",
               policy::parameter_count(*net), net->architecture().hash(), lc.algorithm,
               use_hindsight ? " (relabel mode " + config.relabeler.mode + ")" : "", lc.groups_per_step,
               lc.max_version_lag);

  if (opt.resume) {
    // A run killed past its newest checkpoint is about to do those steps again: one line each.
    if (const int n = cut_jsonl(paths.metrics, "step", st.step))
      spdlog::warn("{}: cut back to step {} ({} later line(s) of a run killed past its checkpoint)", paths.metrics,
                   st.step, n);
    if (const int n = cut_jsonl(paths.eval, "version", static_cast<int64_t>(st.version)))
      spdlog::warn("{}: cut back to version {} ({} later line(s))", paths.eval, st.version, n);
  }

  Domain domain(config.transport);
  Participant participant(domain, config.experiment);
  Heartbeat heartbeat(participant, config.experiment, "learner", opt.learner_id);
  Writer<PolicyWeights> weights_writer(participant);
  if (const auto dir = std::filesystem::path(paths.metrics).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir);
  EvalBook eval(opt.eval_every, opt.eval_episodes, paths.eval);
  Inbox inbox(participant, config, net->architecture(), eval);
  PeerWatch peers(participant);
  std::set<std::string> warned_learners;  // other learners already named
  RelabelerWatch relabelers;              // which relabelers can answer (LfH)
  std::optional<WorkPlanner> planner;     // actor.work: demand
  if (config.actor.work == "demand") {
    planner.emplace(participant, config.experiment, opt.learner_id, lc.groups_per_step, 5.0, lc.max_version_lag);
    inbox.set_filter([&planner](const TrajectoryGroup& g) { return planner->want(g); });
  }
  // The draws in flight. At lag 0, the next step's for the version just published. With a lag
  // L, every step up to L ahead is open: the draws of a step opened at version v train at most
  // L versions later, so the actors roll the next steps' while this one waits and updates
  // ((L + 1) x B draws in flight, not B).
  const auto open_next = [&](int64_t step) {
    if (planner) planner->open(static_cast<uint64_t>(step), st.version, peers, lc.max_version_lag);
  };
  std::ofstream metrics(paths.metrics, std::ios::app);
  if (!metrics) throw Error("learner: cannot open metrics file " + paths.metrics);

  const auto publish = [&] {
    auto w = policy::make_weights(net, st.version, config.experiment, opt.learner_id);
    w.created_ns = dds_time();
    weights_writer.write(w);
    heartbeat.set_counter("version", static_cast<double>(st.version));
  };
  int64_t last_checkpoint_step = st.step;
  const auto save_to = [&](const std::string& dir) {
    return policy::save_checkpoint(dir, st.meta(net->architecture(), chash), net, model.optimizer.get(),
                                   model.value_module());
  };
  const auto checkpoint = [&] {
    const std::string where = save_to(paths.checkpoints);
    last_checkpoint_step = st.step;
    std::filesystem::remove_all(resume_dir(paths));  // older than this one now
    spdlog::info("checkpoint {}", where);
    if (lc.keep_checkpoints > 0) prune_checkpoints(paths.checkpoints, lc.keep_checkpoints, eval.best());
  };
  const auto resume_point = [&] {
    const std::string where = save_to(resume_dir(paths));
    for (const auto& e : std::filesystem::directory_iterator(resume_dir(paths)))
      if (e.path().filename() != std::filesystem::path(where).filename()) std::filesystem::remove_all(e.path());
    spdlog::debug("resume point {}", where);
  };
  publish();
  open_next(st.step + 1);
  eval.published(st.version, st.rollouts);
  spdlog::info("published policy version {}; waiting for {} group(s) of it", st.version, lc.groups_per_step);
  heartbeat.set_state(ProcessState::Running);
  const policy::Tokenizer tokenizer(net->architecture());
  const auto run_start = Clock::now();
  const int64_t first_step = st.step;

  while (!shutdown::requested() && (lc.steps == 0 || st.step < lc.steps)) {
    // 1. Wait for the step's groups; 2. for LfH, collect the relabeler's answers.
    const auto t_wait = Clock::now();
    heartbeat.set_state(ProcessState::Waiting);
    const std::vector<TrajectoryGroup> groups =
        wait_for_groups(inbox, peers, planner ? &*planner : nullptr, relabelers, warned_learners, st, lc, heartbeat);
    if (groups.empty()) break;
    const auto answers = use_hindsight
                             ? collect_answers(inbox, peers, relabelers, groups, st, config, seconds_since(run_start))
                             : std::map<std::string, HindsightGroup>{};
    const double wait_s = seconds_since(t_wait);
    heartbeat.set_state(ProcessState::Running);

    // 3. Build the batch; 4. update.
    const auto t_compute = Clock::now();
    const StepBatch batch =
        build_batch(groups, answers, tokenizer, net->architecture(), uses_critic(lc)).to(model.device);
    // learner.hindsight_fade: hindsight weighs as much as the original groups are uninformative.
    const double lambda = lc.hindsight_fade ? st.lambda * batch.uninformative_share() : st.lambda;
    const UpdateStats us = update(net, *model.optimizer, batch, update_options(lc, st.cap, lambda), st.rng,
                                  model.reference ? &*model.reference : nullptr, model.value ? &*model.value : nullptr);
    st.advance(us, lc);
    const double compute_s = seconds_since(t_compute);

    // 5. Publish the next version.
    const auto t_pub = Clock::now();
    publish();
    open_next(st.step + 1);
    const double publish_s = seconds_since(t_pub);

    // 6. Record the step.
    StepRecord rec = describe_step(groups, batch, answers, use_hindsight);
    st.rollouts += rec.trajectories;
    eval.published(st.version, st.rollouts);
    rec.run_id = st.run_id;
    rec.step = st.step;
    rec.version = st.version;
    rec.algorithm = lc.algorithm;
    rec.critic = uses_critic(lc);
    rec.rollouts = st.rollouts;
    rec.dropped_stale = inbox.dropped_stale();
    rec.refused = inbox.refused();
    rec.foreign = inbox.foreign();
    rec.malformed = inbox.malformed();
    rec.refused_settings = inbox.refused_settings();
    rec.collisions = inbox.collisions();
    rec.answers_mismatched = inbox.answers_mismatched();
    for (const auto& g : groups) {
      const uint64_t lag = rec.version - 1 - g.policy_version;  // against the version updated
      rec.lag_mean += double(lag) / double(groups.size());
      rec.lag_max = std::max(rec.lag_max, lag);
      ++rec.groups_by_actor[g.actor_id];
    }
    if (planner) {
      rec.on_demand = true;
      rec.work_unwanted = planner->unwanted();
      rec.work_reassigned = planner->reassigned();
      rec.work_open = planner->take_peak_open();
    }
    rec.update = us;
    rec.cap = st.cap;
    rec.lambda = lambda;
    rec.wait_s = wait_s;
    rec.compute_s = compute_s;
    rec.publish_s = publish_s;
    rec.wall_s = seconds_since(run_start);
    metrics << rec.to_json().dump() << "\n";
    metrics.flush();
    heartbeat.set_counter("step", static_cast<double>(st.step));
    heartbeat.set_counter("rollouts", static_cast<double>(st.rollouts));
    log_step(rec, lc, seconds_since(run_start) / static_cast<double>(st.step - first_step));
    if (st.step % lc.checkpoint_every == 0)
      checkpoint();
    else
      resume_point();
    inbox.expire(st.version);
  }
  heartbeat.set_state(ProcessState::Stopping);
  if (st.step != last_checkpoint_step || !policy::newest_checkpoint(paths.checkpoints)) checkpoint();
  if (eval.enabled() && !shutdown::requested()) {
    // The last evaluations are still being rolled: wait for them (a signal cuts this short).
    const auto t0 = Clock::now();
    while (eval.pending(st.version) && !shutdown::requested() && seconds_since(t0) < opt.eval_timeout_s)
      inbox.poll(st.version, 200ms);
  }
  if (eval.enabled()) eval.drop_pending();
  weights_writer.flush(5s);
  spdlog::info("stopped after step {} (policy version {}, {} rollouts)", st.step, st.version, st.rollouts);
  return 0;
}

}  // namespace lfh::learner
