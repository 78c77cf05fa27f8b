#include "runner/plan.hpp"

#include <algorithm>
#include <filesystem>

#include "common/config_check.hpp"
#include "common/config_node.hpp"
#include "common/error.hpp"

namespace lfh::runner {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;

InitKind init_kind(const std::string& plan, const std::string& init, std::string& checkpoint) {
  if (init == "sft") return InitKind::Sft;
  if (init == "scratch") return InitKind::Scratch;
  if (!fs::is_regular_file(fs::path(init) / "step_000000" / "meta.json"))
    throw ConfigError(plan + ": 'init' is '" + init +
                      "': neither sft, scratch nor a checkpoint folder (no step_000000/meta.json in it)");
  checkpoint = init;
  return InitKind::Checkpoint;
}

// A method the plan defines: `define: {NAME: {from: KNOWN, set: {key: value}}}`.
struct Defined {
  std::string from;
  std::vector<Assignment> sets;
};

}  // namespace

Plan load_plan(const std::string& path, const std::vector<std::string>& sets, const MethodBook& book,
               const std::string& experiment_override, const std::string& config_override) {
  config::Node root = config::Node::load_file(path);
  for (const auto& s : sets) root.set(s);
  Plan p;
  p.file = path;
  p.experiment = root.get_string("experiment", fs::path(path).stem().string());
  if (!experiment_override.empty()) p.experiment = experiment_override;
  try {
    check_experiment_id(p.experiment);
  } catch (const Error& e) {
    throw ConfigError(path + ": experiment '" + p.experiment + "': " + e.what());
  }
  p.config = root.get_string("config", "");
  if (!config_override.empty()) p.config = config_override;
  if (p.config.empty()) throw ConfigError(path + ": 'config' is missing: the experiment config every run starts from");
  p.runs = root.get_string("runs", p.runs);
  p.domain = static_cast<int>(root.get_int("domain", -1, -1, 232));
  p.init = init_kind(path, root.get_string("init", "data/base_policy"), p.checkpoint);
  {
    config::Node d = root.section("demos");
    p.demos.suite = d.get_string("suite", p.demos.suite);
    p.demos.groups = static_cast<int>(d.get_int("groups", p.demos.groups, 1, 1'000'000));
    p.demos.seed = static_cast<int>(d.get_int("seed", p.demos.seed, 0, 1'000'000'000));
    d.finish();
  }
  p.suites = root.get_string_list("suites", {});
  for (int64_t s : root.get_int_list("seeds", {1}, 0, 1'000'000'000)) p.seeds.push_back(static_cast<int>(s));
  const std::vector<std::string> names = root.get_string_list("methods", {});
  p.lanes = static_cast<int>(root.get_int("lanes", p.lanes, 1, 64));
  p.evaluate = root.get_bool("evaluate", p.evaluate);
  p.eval_episodes = static_cast<int>(root.get_int("eval_episodes", p.eval_episodes, 1, 100000));
  p.eval_states = root.get_string("eval_states", p.eval_states);
  if (p.eval_states != "held-out" && p.eval_states != "training")
    throw ConfigError(path + ": 'eval_states' is '" + p.eval_states + "': held-out or training");
  p.retention = root.get_string("retention", "");
  p.retention_episodes = static_cast<int>(root.get_int("retention_episodes", p.eval_episodes, 1, 100000));
  p.torch_threads = static_cast<int>(root.get_int("torch_threads", p.torch_threads, 0, 256));
  p.video_every = static_cast<int>(root.get_int("video_every", p.video_every, 0, 1'000'000));
  {
    config::Node s = root.section("supervision");
    Supervision& v = p.supervision;
    v.restart = s.get_bool("restart", v.restart);
    v.stale_s = s.get_double("stale_s", v.stale_s, 1, 1e6);
    v.restart_max = static_cast<int>(s.get_int("restart_max", v.restart_max, 0, 100000));
    v.restart_cap_s = s.get_double("restart_cap_s", v.restart_cap_s, 0, 3600);
    v.stop_s = s.get_double("stop_s", v.stop_s, 1, 3600);
    s.finish();
  }
  for (const auto& leaf : root.section("settings").leaves())
    p.settings.push_back({leaf.key + "=" + leaf.value, leaf.where});
  std::map<std::string, Defined> defined;
  {
    config::Node d = root.section("define");
    for (const auto& name : d.keys()) {
      config::Node m = d.section(name);
      Defined def;
      def.from = m.get_string("from", "");
      for (const auto& leaf : m.section("set").leaves())
        def.sets.push_back({leaf.key + "=" + leaf.value, leaf.where + " (method '" + name + "')"});
      m.finish();
      defined[name] = def;
    }
  }
  root.finish();

  if (names.empty() && p.init == InitKind::Checkpoint)
    throw ConfigError(path + ": 'methods' is empty and 'init' a checkpoint: nothing to do (methods: [grpo, lfh])");
  for (const auto& name : names) {
    if (std::count(names.begin(), names.end(), name) > 1)
      throw ConfigError(path + ": method '" + name + "' is named twice in 'methods'");
    try {
      const auto it = defined.find(name);
      if (it == defined.end()) {
        p.methods.push_back(book.resolve(name));
        continue;
      }
      Method m = it->second.from.empty() ? Method{name, {}} : book.resolve(it->second.from);
      m.name = name;
      m.sets.insert(m.sets.end(), it->second.sets.begin(), it->second.sets.end());
      p.methods.push_back(m);
    } catch (const ConfigError&) {
      throw;
    } catch (const Error& e) {
      throw ConfigError(path + ": " + e.what());
    }
  }
  if (p.seeds.empty()) throw ConfigError(path + ": 'seeds' is empty");
  if (p.suites.empty()) {
    std::vector<Assignment> base = p.settings;
    p.suites.push_back(load_config(p.config, base).actor.suite);
  }
  for (const auto& s : p.suites) {
    if (std::count(p.suites.begin(), p.suites.end(), s) > 1)
      throw ConfigError(path + ": suite '" + s + "' is named twice in 'suites'");
    // RL on the suite the policy was cloned on measures nothing held out.
    if (p.init == InitKind::Sft && !p.methods.empty() && s == p.demos.suite)
      throw ConfigError(path + ": suite '" + s + "' is the demonstrations' (demos.suite) of the sft init: " +
                        "runs from it need a held-out suite");
  }

  if (!p.retention.empty()) {
    if (const std::string why = suite_missing(p.retention); !why.empty())
      throw ConfigError(path + ": 'retention' is '" + p.retention + "': " + why);
    if (std::count(p.suites.begin(), p.suites.end(), p.retention))
      throw ConfigError(path + ": 'retention' is '" + p.retention + "', one of the suites trained on");
  }

  // Every run's config as its processes will read it, checked as they would check it: a bad
  // method setting or suite stops the plan here, not hours in.
  for (const Cell& c : cells(p)) {
    const Config cfg = run_config(p, c);
    if (cfg.learner.steps == 0)
      throw ConfigError(path + ": run " + c.label +
                        ": learner.steps is 0 (until interrupted); a plan's runs need a rollout budget");
    std::vector<std::string> roles = {"learner", "actor"};
    if (uses_hindsight(cfg.learner)) roles.push_back("relabeler");
    check_for_roles(cfg, roles);
  }
  return p;
}

std::vector<Cell> cells(const Plan& plan) {
  std::vector<Cell> out;
  for (int seed : plan.seeds)
    for (const auto& suite : plan.suites)
      for (size_t m = 0; m < plan.methods.size(); ++m) {
        Cell c;
        c.index = out.size();
        c.suite = suite;
        c.method = m;
        c.method_name = plan.methods[m].name;
        c.seed = seed;
        c.label = suite + "/" + c.method_name + "/seed" + std::to_string(seed);
        out.push_back(c);
      }
  return out;
}

std::vector<Assignment> run_assignments(const Plan& plan, const Cell& cell) {
  std::vector<Assignment> a = plan.settings;
  const auto& m = plan.methods.at(cell.method).sets;
  a.insert(a.end(), m.begin(), m.end());
  const std::string run = "the run " + cell.label + " of " + plan.file;
  a.push_back({"actor.suite=" + cell.suite, run});
  a.push_back({"actor.seed=" + std::to_string(cell.seed), run});
  a.push_back({"learner.seed=" + std::to_string(cell.seed), run});
  a.push_back({"experiment=" + partition(plan, cell), run});
  if (plan.domain >= 0) a.push_back({"transport.domain_id=" + std::to_string(plan.domain), plan.file + ": domain"});
  return a;
}

Config run_config(const Plan& plan, const Cell& cell) { return load_config(plan.config, run_assignments(plan, cell)); }

std::string partition(const Plan& plan, const Cell& cell) {
  return plan.experiment + "." + cell.suite + "." + cell.method_name + ".s" + std::to_string(cell.seed);
}

}  // namespace lfh::runner
