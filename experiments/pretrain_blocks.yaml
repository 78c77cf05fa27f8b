# The blocks world's base policy (launch_scripts/pretrain.sh base_blocks experiments/pretrain_blocks.yaml):
# scripted demonstrations of the 73 pretraining tasks of tasks/suites/blocks_pretrain.yaml (40
# each), behaviour-cloned, then evaluated on the pretraining suite and on the validation split
# only: the claim and final suites are not looked at before the claim is registered
# (docs/RESULTS.md).
experiment: base_blocks
config: launch_scripts/configs/pretrain.yaml
init: sft
demos: {suite: blocks_pretrain, groups: 2920}
suites: [blocks_validation]
methods: []
eval_episodes: 8
