# The main job (the README's second command, launch_scripts/run_local.sh): GRPO and LfH-dec-fade
# from the shipped base policy on the config's held-out suite, side by side with the same seed
# and rollout budget, the initial policy evaluated beside them, every checkpoint evaluated with
# frozen-policy rollouts, then the report: RUNS/EXPERIMENT/SUITE/summary.md and its plots.
experiment: local
config: launch_scripts/configs/local.yaml
init: data/base_policy   # a checkpoint folder; sft: scripted demonstrations behaviour-cloned; scratch
suites: []               # the config's actor.suite (heldout_compose_hard)
seeds: [1]
methods: [grpo, lfh-dec-fade]
lanes: 2                 # runs side by side
eval_episodes: 24        # per task, for every frozen evaluation
retention: retain        # six pretrained goals beside every evaluation (forgetting)
retention_episodes: 8
