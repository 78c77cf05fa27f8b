// An experiment plan: which runs to make (suites × seeds × methods, every run from the same
// initial policy with the same rollout budget), how many side by side, how each is evaluated and
// supervised. A plan is a YAML file (experiments/*.yaml), read and validated like a config (its
// errors name file, line and key; --set KEY=VALUE on the command line lays values on it), and a
// run's name and folder follow from it: RUNS/EXPERIMENT/SUITE/METHOD/seedN.
#pragma once

#include <string>
#include <vector>

#include "common/config.hpp"
#include "runner/methods.hpp"

namespace lfh::runner {

// Where every run starts: a checkpoint folder, behaviour cloning on scripted demonstrations
// (made once, RUNS/EXPERIMENT/sft), or an untrained network per seed.
enum class InitKind { Checkpoint, Sft, Scratch };

struct Demos {
  std::string suite = "train";  // the demonstrations' suite (sft); scratch takes the scene of the first suite
  int groups = 600;
  int seed = 7;
};

struct Supervision {
  bool restart = false;       // a dead or silent process is started again (a learner resumed)
  double stale_s = 60;        // a process without a heartbeat this long is silent (hung, stopped)
  int restart_max = 10;       // restarts of one process before the run stops
  double restart_cap_s = 30;  // the back-off's cap: 1, 2, 4, ... seconds
  double stop_s = 60;         // SIGINT, then SIGKILL after this long
};

struct Plan {
  std::string file;        // the plan file
  std::string experiment;  // the run folder's name and the DDS partitions' prefix
  std::string config;      // the experiment config every run starts from
  std::string runs = "runs";
  int domain = -1;                   // overrides transport.domain_id (-1: the config's)
  std::vector<Assignment> settings;  // laid on the config for every run (the plan's `settings:`)
  InitKind init = InitKind::Checkpoint;
  std::string checkpoint;  // InitKind::Checkpoint
  Demos demos;
  std::vector<std::string> suites;  // empty in the file: the config's actor.suite
  std::vector<int> seeds;
  std::vector<Method> methods;  // none: a plan that only makes and evaluates its initial policy
  int lanes = 1;                // runs side by side
  bool evaluate = true;         // the initial policy and every checkpoint, frozen (false: training only)
  int eval_episodes = 8;        // per task, for every frozen evaluation
  // Which initial states evaluations start from: "held-out" (ones no actor trains from) or
  // "training" (the suite's, as before 2026-12-22).
  std::string eval_states = "held-out";
  // Pretrained goals evaluated beside the initial policy and every checkpoint (forgetting), with
  // this many episodes per task ("" : none).
  std::string retention;
  int retention_episodes = 8;
  int torch_threads = 0;  // per learner (0: 2 alone, 1 with runs side by side)
  int video_every = 10;   // groups between rollout videos (0: none)
  Supervision supervision;
};

// Reads a plan; `sets` are the command line's --set KEY=VALUE on the plan's keys
// (settings.learner.steps=6 reaches the config). Every method name is resolved against `book`
// and the config is loaded with each method's settings, so nothing runs before all is valid.
// Throws config::ConfigError or lfh::Error naming what is wrong and where.
Plan load_plan(const std::string& path, const std::vector<std::string>& sets, const MethodBook& book,
               const std::string& experiment_override = "", const std::string& config_override = "");

// One run of the plan.
struct Cell {
  size_t index = 0;
  std::string suite;
  size_t method = 0;  // into Plan::methods
  std::string method_name;
  int seed = 0;
  std::string label;  // "SUITE/METHOD/seedN": its folder under the experiment's
};

// Every run, in the order they are taken: seed, then suite, then method (a Slurm array's
// task i is cells()[i]).
std::vector<Cell> cells(const Plan& plan);

// The config of one run: the plan's config, its settings, the method's, then the run's own
// (suite, seeds) and what the runner decides (the experiment id), with the origin of each.
std::vector<Assignment> run_assignments(const Plan& plan, const Cell& cell);
Config run_config(const Plan& plan, const Cell& cell);

// A DDS partition for the run: EXPERIMENT.SUITE.METHOD.sSEED.
std::string partition(const Plan& plan, const Cell& cell);

}  // namespace lfh::runner
