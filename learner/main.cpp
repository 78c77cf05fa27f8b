// lfh-learner: `train` (default) runs GRPO or LfH against actors and a relabeler over DDS;
// `sft` clones scripted demonstrations into the initial checkpoint; `init` writes an untrained
// one (RL from scratch); `loss` prints every loss
// term of a recorded batch under a checkpoint, without updating.
#include <CLI/CLI.hpp>

#include "common/error.hpp"
#include "common/process.hpp"
#include "learner/commands.hpp"
#include "learner/train.hpp"

namespace {

using namespace lfh;

int body(int argc, char** argv) {
  CLI::App app{"lfh-learner: GRPO / LfH updates, behaviour cloning, loss inspection"};
  app.fallthrough();  // before the subcommands: process options (--log-file ...) also after one
  ProcessOptions po;
  add_process_options(app, po);
  learner::TrainOptions to;
  auto* train = app.add_subcommand("train", "run the update loop over DDS (the default)");
  train->add_option("--init", to.init, "SFT checkpoint to start from");
  train->add_option("--checkpoint-dir", to.checkpoint_dir,
                    "where checkpoints go (default runs/<experiment>/checkpoints)");
  train->add_option("--metrics", to.metrics, "metrics JSONL (default runs/<experiment>/metrics.jsonl)");
  train->add_flag("--resume", to.resume, "continue from the newest checkpoint and republish its weights");
  train->add_flag("--force-new", to.force_new,
                  "start afresh where a run already is: its checkpoints and metrics are moved aside first");
  add_config_flag(*train, po, "--exploration-std", "learner.exploration_std",
                  "exploration noise std per action component (0: the initial checkpoint's)");
  add_config_flag(*train, po, "--algorithm", "learner.algorithm", "grpo, lfh, ppo or lfh-ppo");
  add_config_flag(*train, po, "--steps", "learner.steps", "learner steps to run (0: until interrupted)");
  std::string demos, out, batch, ckpt;
  bool json = false;
  uint64_t seed = 1;
  auto* sft = app.add_subcommand("sft", "behaviour cloning on recorded demonstrations");
  sft->add_option("--demos", demos, "MCAP recording of DEMO TrajectoryGroups")->required();
  sft->add_option("--out", out, "checkpoint directory (default runs/<experiment>/sft)");
  sft->add_option("--seed", seed, "initialisation and shuffling seed");
  std::string scene;
  auto* init = app.add_subcommand("init", "an untrained checkpoint, for RL from scratch");
  init->add_option("--scene-from", scene, "a recording of groups in the scene (for its object names)")->required();
  init->add_option("--out", out, "checkpoint directory (default runs/<experiment>/init)");
  init->add_option("--seed", seed, "initialisation seed");
  train->add_option("--eval-every", to.eval_every, "evaluate every M-th policy version through EVAL actors")
      ->check(CLI::NonNegativeNumber);
  train->add_option("--eval-episodes", to.eval_episodes, "EVAL trajectories per evaluated version")
      ->check(CLI::NonNegativeNumber);
  train->add_option("--eval-metrics", to.eval_metrics, "evaluation JSONL (default eval.jsonl beside the metrics)");
  add_config_flag(*train, po, "--seed", "learner.seed", "the learner's shuffling seed");
  auto* loss = app.add_subcommand("loss", "print the loss terms of a recorded batch");
  loss->add_option("--batch", batch, "MCAP recording of TrajectoryGroups (and HindsightGroups)")->required();
  loss->add_option("--checkpoint", ckpt, "checkpoint whose policy is pi_theta")->required();
  loss->add_flag("--json", json, "one JSON object with every sample's terms");
  app.require_subcommand(0, 1);
  CLI11_PARSE(app, argc, argv);

  const Config config = start_process("learner", po);
  if (to.eval_every > 0 && to.eval_episodes <= 0)
    throw Error("lfh-learner train: --eval-every needs --eval-episodes (the EVAL actors' K x groups per version)");
  learner::set_torch_threads_from_env();
  to.learner_id = "learner" + po.id;
  if (*sft) return learner::sft_command(config, demos, out, seed);
  if (*init) return learner::init_command(config, scene, out, seed);
  if (*loss) return learner::loss_command(config, batch, ckpt, json);
  return learner::train(config, to);
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-learner", body, argc, argv); }
