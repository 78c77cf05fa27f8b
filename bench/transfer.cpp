// lfh-bench transfer: how far training on one goal's data carries to the other goals, the
// property LfH's relabels rely on (a rollout relabeled "push the bowl left" teaching "push the
// blue cube left"). From a base checkpoint, for each source goal A and seed: behaviour cloning
// on the scripted expert's successful episodes of A only, for a fixed budget; then every goal of
// the pool is measured again, and each goal's change is bucketed by what it shares with A
// (tasks::shared_parts: verb, object, relation). Two measures of the change, each against the
// untrained base policy measured in the same run:
//   likelihood  the fall of the behaviour-cloning loss on held-out expert episodes of each goal
//               (forward passes only: seconds)
//   success     frozen-policy success (mean action) from evaluation initial states disjoint from
//               both the training and the held-out episodes (rollouts: minutes)
// T(bucket) = mean change over the bucket's goals / change on A, a ratio of means over the
// (A, seed) units with a bootstrap over them (compare::ratio_of_means). Written to OUT:
// transfer.json (every unit's per-goal changes), transfer.md (the tables), transfer.png.
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "actor/network_policy.hpp"
#include "actor/rollout.hpp"
#include "bench/bench.hpp"
#include "common/error.hpp"
#include "common/file_io.hpp"
#include "common/plot.hpp"
#include "common/shutdown.hpp"
#include "learner/sft.hpp"
#include "policy/checkpoint.hpp"
#include "policy/inference.hpp"
#include "policy/weights.hpp"
#include "tasks/grammar.hpp"
#include "tools/compare_stats.hpp"

namespace lfh::bench {
namespace {

struct TransferOptions {
  std::string checkpoint;
  std::vector<std::string> suites = {"pretrain", "heldout_compose"};
  std::vector<std::string> sources;  // goal ids; default: the last suite's goals
  int demos = 24;                    // expert episodes of A trained on
  int epochs = 3;                    // the budget: passes over A's episodes
  double lr = 3e-4;
  int batch = 128;
  int seeds = 2;
  int probe = 4;          // held-out expert episodes per goal (likelihood)
  int eval_episodes = 8;  // per goal (success); 0: likelihood only
  int threads = 2;
  std::string out = "runs/transfer";
};

// One goal of the pool: its task (and the suite whose initial states it uses).
struct PoolGoal {
  std::string id;  // "<suite>/<task>"
  const tasks::Suite* suite;
  tasks::Task task;
};

// Where each use draws its initial states, so that no two overlap: training episodes from the
// front, held-out (probe) episodes from the back, evaluation episodes between.
struct StateRanges {
  int demos, eval, probe;
  int train(int i) const { return i; }
  int evaluation(int i) const { return demos + i; }
  int held_out(int i, int n) const { return n - 1 - i; }
};

std::vector<TrajectoryGroup> expert_episodes(actor::EnvPool& pool, const actor::EnvSpec& spec, const PoolGoal& g,
                                             const std::vector<int>& states, const std::string& tag) {
  std::vector<TrajectoryGroup> out;
  for (int s : states) {
    TrajectoryGroup grp;
    grp.group_id = tag + "/" + g.id + "/" + std::to_string(s);
    grp.instruction = g.task.instruction;
    grp.kind = GroupKind::Demo;
    pool.rollout(g.task, g.suite->initial_state(g.task, s), actor::expert_policy(1, spec.controller),
                 actor::RolloutOptions{.relabel_every = 0}, grp);
    out.push_back(std::move(grp));
  }
  return out;
}

// Frozen-policy success of `net` on every goal, from the evaluation initial states.
std::vector<double> success(policy::PolicyNet& net, actor::EnvPool& pool, const std::vector<PoolGoal>& goals,
                            const StateRanges& r) {
  auto inference = policy::Inference::from_weights(policy::make_weights(net, 0, "transfer", "bench"));
  std::vector<double> rate;
  for (const PoolGoal& g : goals) {
    int ok = 0;
    for (int e = 0; e < r.eval; ++e) {
      TrajectoryGroup grp;
      pool.rollout(g.task, g.suite->initial_state(g.task, r.evaluation(e)),
                   actor::network_policy(*inference, g.task.instruction, 0, false),
                   actor::RolloutOptions{.relabel_every = 0}, grp);
      ok += grp.trajectories[0].success;
    }
    rate.push_back(r.eval ? double(ok) / r.eval : 0.0);
  }
  return rate;
}

std::vector<double> bc_losses(policy::PolicyNet& net, const std::vector<std::vector<TrajectoryGroup>>& probes) {
  std::vector<double> l;
  for (const auto& p : probes) l.push_back(learner::bc_loss(net, p));
  return l;
}

// The measured change of one unit (a source goal A and a seed) on every goal of the pool.
struct Unit {
  std::string source;
  int seed;
  std::vector<double> d_likelihood, d_success;  // per pool goal; likelihood: loss before - after
};

struct BucketRow {
  std::string bucket;
  int goals = 0;  // (A, B) pairs in the bucket, per seed
  compare::Ratio likelihood, success;
  double mean_d_likelihood = 0, mean_d_success = 0;
};

// A goal's bucket against the source: what it shares with it ("itself" for the source), and
// whether it is a held-out goal (of the sources' suite, the policy weak on it: transfer) or a
// pretrained one (of the other suites, the policy good at it: what the training keeps).
std::string bucket_of(const Unit& u, const PoolGoal& b, const std::map<std::string, tasks::Goal>& parsed,
                      const tasks::Suite* held_out) {
  if (b.id == u.source) return "itself";
  return std::string(b.suite == held_out ? "held-out, " : "pretrained, ") +
         tasks::shared_parts(parsed.at(u.source), parsed.at(b.id)).name();
}

// Per bucket: the units' mean change over the bucket's goals against their change on A.
std::vector<BucketRow> buckets(const std::vector<Unit>& units, const std::vector<PoolGoal>& goals,
                               const std::map<std::string, tasks::Goal>& parsed, const tasks::Suite* held_out,
                               bool with_success) {
  std::set<std::string> names;
  for (const Unit& u : units)
    for (const PoolGoal& b : goals) names.insert(bucket_of(u, b, parsed, held_out));
  std::vector<BucketRow> rows;
  for (const std::string& name : names) {
    BucketRow row;
    row.bucket = name;
    std::set<std::pair<std::string, size_t>> pairs;  // (A, B), over the sources: the seeds repeat them
    std::vector<double> num_l, den_l, num_s, den_s;
    for (const Unit& u : units) {
      const size_t a = static_cast<size_t>(
          std::find_if(goals.begin(), goals.end(), [&](const PoolGoal& g) { return g.id == u.source; }) -
          goals.begin());
      double sl = 0, ss = 0;
      int n = 0;
      for (size_t b = 0; b < goals.size(); ++b) {
        if (bucket_of(u, goals[b], parsed, held_out) != name) continue;
        sl += u.d_likelihood[b];
        if (with_success) ss += u.d_success[b];
        ++n;
        pairs.insert({u.source, b});
      }
      if (n == 0) continue;  // this source has no goal in the bucket
      num_l.push_back(sl / n);
      den_l.push_back(u.d_likelihood[a]);
      if (with_success) {
        num_s.push_back(ss / n);
        den_s.push_back(u.d_success[a]);
      }
    }
    row.goals = static_cast<int>(pairs.size());
    row.likelihood = compare::ratio_of_means(num_l, den_l);
    row.mean_d_likelihood = compare::mean_se(num_l).mean;
    if (with_success) {
      row.success = compare::ratio_of_means(num_s, den_s);
      row.mean_d_success = compare::mean_se(num_s).mean;
    }
    rows.push_back(row);
  }
  // The trained goal itself first; then held-out goals before pretrained ones, each by how much
  // is shared.
  const auto rank = [](const std::string& n) {
    if (n == "itself") return std::pair{0, 0};
    const std::string parts = n.substr(n.find(", ") + 2);
    const int shared = parts == "nothing" ? 0 : 1 + static_cast<int>(std::count(parts.begin(), parts.end(), '+'));
    return std::pair{n.rfind("held-out", 0) == 0 ? 1 : 2, -shared};
  };
  std::sort(rows.begin(), rows.end(), [&](const BucketRow& x, const BucketRow& y) {
    return rank(x.bucket) != rank(y.bucket) ? rank(x.bucket) < rank(y.bucket) : x.bucket < y.bucket;
  });
  return rows;
}

std::string fmt_ratio(const compare::Ratio& r) {
  if (!std::isfinite(r.ratio)) return "undefined";
  if (r.n < 2 || !std::isfinite(r.se)) return fmt::format("{:.2f} (one unit)", r.ratio);
  return fmt::format("{:.2f} ± {:.2f} [{:.2f}, {:.2f}]", r.ratio, r.se, r.q05, r.q95);
}

void run_transfer(const TransferOptions& o) {
  torch::set_num_threads(o.threads);
  const auto t0 = Clock::now();
  // One scene for every suite: the first one's.
  std::vector<std::string> files;
  for (const auto& s : o.suites) files.push_back(tasks::suite_path(s));
  const std::string scene_name = tasks::suite_scene(files.at(0));
  for (size_t i = 1; i < files.size(); ++i)
    if (tasks::suite_scene(files[i]) != scene_name)
      throw Error("lfh-bench transfer: suite " + o.suites[i] + " is in scene '" + tasks::suite_scene(files[i]) + "', " +
                  o.suites[0] + " in '" + scene_name + "': the goals of one pool share a scene");
  const actor::Tabletop scene = actor::load_tabletop(scene_name);
  policy::PolicyNet base = policy::load_policy(o.checkpoint);
  actor::EnvSpec spec;
  spec.image_size = base->architecture().image_size;
  actor::EnvPool pool(scene, spec, 1);

  // The pool of goals: every task of the suites, each instruction once.
  std::vector<tasks::Suite> suites;
  for (const auto& f : files) suites.push_back(tasks::load_suite(f, scene.scene.vocabulary()));
  std::vector<PoolGoal> goals;
  std::map<std::string, tasks::Goal> parsed;
  std::set<std::string> seen;
  const StateRanges ranges{o.demos, o.eval_episodes, o.probe};
  for (const auto& s : suites) {
    if (o.demos + o.eval_episodes + o.probe > s.initial_states)
      throw Error("lfh-bench transfer: --demos + --eval-episodes + --probe (" +
                  std::to_string(o.demos + o.eval_episodes + o.probe) + ") must fit suite " + s.name + "'s " +
                  std::to_string(s.initial_states) + " initial states, so that none is used twice");
    for (const auto& t : s.tasks) {
      if (!seen.insert(tasks::normalize(t.instruction)).second) continue;
      goals.push_back({s.name + "/" + t.id, &s, t});
      parsed[goals.back().id] = t.goal;
    }
  }
  std::vector<std::string> sources = o.sources;
  if (sources.empty())
    for (const auto& g : goals)
      if (g.suite == &suites.back()) sources.push_back(g.id);
  for (auto& src : sources) {
    if (src.find('/') == std::string::npos) src = suites.back().name + "/" + src;
    if (!parsed.count(src)) throw Error("lfh-bench transfer: --sources names '" + src + "', which is not in the pool");
  }
  spdlog::info(
      "transfer: {} goals from {} suites, {} source goals x {} seeds; {} expert episodes of each source, "
      "{} epochs at lr {}; {} held-out episodes per goal, {} evaluation episodes per goal",
      goals.size(), suites.size(), sources.size(), o.seeds, o.demos, o.epochs, o.lr, o.probe, o.eval_episodes);

  // The data: held-out expert episodes of every goal, training episodes of every source.
  std::vector<std::vector<TrajectoryGroup>> probes;
  for (const auto& g : goals) {
    std::vector<int> states;
    for (int i = 0; i < o.probe; ++i) states.push_back(ranges.held_out(i, g.suite->initial_states));
    probes.push_back(expert_episodes(pool, spec, g, states, "probe"));
  }
  std::map<std::string, std::vector<TrajectoryGroup>> train;
  for (const auto& src : sources) {
    const PoolGoal& g = *std::find_if(goals.begin(), goals.end(), [&](const PoolGoal& p) { return p.id == src; });
    std::vector<int> states;
    for (int i = 0; i < o.demos; ++i) states.push_back(ranges.train(i));
    train[src] = expert_episodes(pool, spec, g, states, "train");
    int ok = 0;
    for (const auto& grp : train[src]) ok += grp.trajectories[0].success;
    spdlog::info("transfer: {} expert episodes of {}: {} succeeded (only those are cloned)", o.demos, src, ok);
  }
  spdlog::info("transfer: data ready in {:.0f} s", seconds_since(t0));

  const std::vector<double> loss0 = bc_losses(base, probes);
  const std::vector<double> succ0 = o.eval_episodes ? success(base, pool, goals, ranges) : std::vector<double>{};
  spdlog::info("transfer: the base policy measured in {:.0f} s", seconds_since(t0));

  std::vector<Unit> units;
  const int total = static_cast<int>(sources.size()) * o.seeds;
  for (int seed = 1; seed <= o.seeds; ++seed)
    for (const auto& src : sources) {
      if (shutdown::requested()) throw Error("lfh-bench transfer: interrupted");
      policy::PolicyNet net = policy::load_policy(o.checkpoint);
      SftConfig sft;
      sft.epochs = o.epochs;
      sft.batch = o.batch;
      sft.lr = o.lr;
      sft.val_fraction = 0;
      torch::manual_seed(seed);
      learner::run_sft(net, train[src], sft, static_cast<uint64_t>(seed));
      Unit u{src, seed, {}, {}};
      const std::vector<double> loss = bc_losses(net, probes);
      for (size_t b = 0; b < goals.size(); ++b) u.d_likelihood.push_back(loss0[b] - loss[b]);
      if (o.eval_episodes) {
        const std::vector<double> s = success(net, pool, goals, ranges);
        for (size_t b = 0; b < goals.size(); ++b) u.d_success.push_back(s[b] - succ0[b]);
      }
      units.push_back(std::move(u));
      const double el = seconds_since(t0);
      const size_t a =
          std::find_if(goals.begin(), goals.end(), [&](const PoolGoal& g) { return g.id == src; }) - goals.begin();
      spdlog::info("transfer: {}/{} seed {} {}: loss {:.3f} -> {:.3f}{} | {:.0f} s, ETA {:.0f} s", units.size(), total,
                   seed, src, loss0[a], loss0[a] - units.back().d_likelihood[a],
                   o.eval_episodes
                       ? fmt::format(", success {:.2f} -> {:.2f}", succ0[a], succ0[a] + units.back().d_success[a])
                       : "",
                   el, el / units.size() * (total - static_cast<int>(units.size())));
    }

  const std::vector<BucketRow> rows = buckets(units, goals, parsed, &suites.back(), o.eval_episodes > 0);
  std::filesystem::create_directories(o.out);
  nlohmann::ordered_json j;
  j["checkpoint"] = o.checkpoint;
  j["suites"] = o.suites;
  j["options"] = {{"demos", o.demos},
                  {"epochs", o.epochs},
                  {"lr", o.lr},
                  {"batch", o.batch},
                  {"seeds", o.seeds},
                  {"probe", o.probe},
                  {"eval_episodes", o.eval_episodes}};
  for (size_t b = 0; b < goals.size(); ++b) {
    j["goals"][goals[b].id] = {{"instruction", goals[b].task.instruction}, {"bc_loss", loss0[b]}};
    if (o.eval_episodes) j["goals"][goals[b].id]["success"] = succ0[b];
  }
  for (const Unit& u : units) {
    nlohmann::ordered_json ju = {{"source", u.source}, {"seed", u.seed}};
    for (size_t b = 0; b < goals.size(); ++b) {
      ju["d_likelihood"][goals[b].id] = u.d_likelihood[b];
      if (o.eval_episodes) ju["d_success"][goals[b].id] = u.d_success[b];
    }
    j["units"].push_back(ju);
  }
  std::string md =
      "# Transfer of " + o.checkpoint + "\n\nT = (mean change on goals sharing the parts) / (change on the " +
      "goal trained), a ratio of means over " + std::to_string(units.size()) + " (source, seed) units, ± " +
      "the bootstrap SE [5 %, 95 %]. Likelihood: the fall of the behaviour-cloning loss on held-out expert " +
      "episodes; success: frozen-policy success on disjoint initial states. Held-out: goals of " + suites.back().name +
      " (the sources' suite), where transfer shows; pretrained: the other suites' " +
      "goals, where a loss is forgetting.\n\n" +
      "| shares with the goal trained | pairs | T likelihood | T success | mean Δ success |\n|---|---|---|---|---|\n";
  for (const BucketRow& r : rows) {
    j["buckets"][r.bucket] = {
        {"likelihood",
         {{"T", r.likelihood.ratio}, {"se", r.likelihood.se}, {"q05", r.likelihood.q05}, {"q95", r.likelihood.q95}}},
        {"mean_d_likelihood", r.mean_d_likelihood}};
    if (o.eval_episodes)
      j["buckets"][r.bucket]["success"] = {{"T", r.success.ratio},
                                           {"se", r.success.se},
                                           {"q05", r.success.q05},
                                           {"q95", r.success.q95},
                                           {"mean_d_success", r.mean_d_success}};
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %d | %s | %s | %s |\n", r.bucket.c_str(), r.goals,
                  fmt_ratio(r.likelihood).c_str(), o.eval_episodes ? fmt_ratio(r.success).c_str() : "-",
                  o.eval_episodes ? fmt::format("{:+.3f}", r.mean_d_success).c_str() : "-");
    md += line;
  }
  md += "\nMeasured in " + fmt::format("{:.0f}", seconds_since(t0)) + " s (`lfh-bench transfer`).\n";
  write_file_atomic(o.out + "/transfer.json", j.dump(2) + "\n", "lfh-bench transfer");
  write_file_atomic(o.out + "/transfer.md", md, "lfh-bench transfer");
  std::string dat;
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    const auto or0 = [](double x) { return std::isfinite(x) ? x : 0.0; };
    dat += fmt::format("{} \"{}\" {} {} {} {} {} {}\n", i, r.bucket, or0(r.likelihood.ratio), or0(r.likelihood.q05),
                       or0(r.likelihood.q95), or0(r.success.ratio), or0(r.success.q05), or0(r.success.q95));
  }
  plot::gnuplot(o.out + "/transfer.png",
                "set title 'Transfer from the goal trained, by what a goal shares with it'\n"
                "set ylabel 'T (change / change on the goal trained)'\nset style data histogram\n"
                "set style histogram errorbars gap 2 lw 1\nset style fill solid 0.6 border -1\nset boxwidth 0.9\n"
                "set xtics rotate by -30\nset key top right\nset grid ytics\nset yrange [-1.5:1.5]\n"
                "set bmargin 8\n"
                "plot $DATA using 3:4:5:xtic(2) title 'likelihood', '' using 6:7:8 title 'success'\n",
                dat);
  std::fputs(md.c_str(), stdout);
  std::printf("written: %s/transfer.{json,md,png}\n", o.out.c_str());
}

}  // namespace

void add_transfer(CLI::App& app) {
  auto* cmd = app.add_subcommand("transfer",
                                 "how far behaviour cloning on one goal carries to the others, bucketed by what they "
                                 "share (verb, object, relation), against the untrained base in the same run");
  auto o = std::make_shared<TransferOptions>();
  cmd->add_option("--checkpoint", o->checkpoint, "the base policy")->required();
  cmd->add_option("--suites", o->suites, "the pool of goals (default pretrain,heldout_compose)")->delimiter(',');
  cmd->add_option("--sources", o->sources, "goals trained on, one at a time (default: the last suite's)")
      ->delimiter(',');
  cmd->add_option("--demos", o->demos, "expert episodes of the source trained on")->check(CLI::Range(1, 1000));
  cmd->add_option("--epochs", o->epochs, "passes over them (the budget)")->check(CLI::Range(1, 1000));
  cmd->add_option("--lr", o->lr, "learning rate")->check(CLI::PositiveNumber);
  cmd->add_option("--batch", o->batch, "samples per gradient step")->check(CLI::Range(1, 100000));
  cmd->add_option("--seeds", o->seeds, "seeds per source")->check(CLI::Range(1, 100));
  cmd->add_option("--probe", o->probe, "held-out expert episodes per goal (likelihood)")->check(CLI::Range(1, 1000));
  cmd->add_option("--eval-episodes", o->eval_episodes, "evaluation episodes per goal (success; 0: skip)")
      ->check(CLI::Range(0, 1000));
  cmd->add_option("--threads", o->threads, "torch threads")->check(CLI::Range(1, 64));
  cmd->add_option("--out", o->out, "output folder");
  cmd->callback([o] { run_transfer(*o); });
}

}  // namespace lfh::bench
