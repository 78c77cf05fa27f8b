# The base policy (launch_scripts/pretrain.sh; data/base_policy is one): scripted demonstrations
# of every pretraining task behaviour-cloned, then evaluated on the pretraining suite and on its
# held-out compositions. No training runs.
experiment: base
config: launch_scripts/configs/pretrain.yaml
init: sft
demos: {suite: pretrain, groups: 1800}   # 100 per pretraining task
suites: [heldout_compose]                # where the initial policy is evaluated besides the demonstrations' suite
methods: []
eval_episodes: 16
