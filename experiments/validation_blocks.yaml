# Where the blocks world's method is chosen (docs/RESULTS.md, "The claim, registered before it is
# tested"): the claim protocol on the validation split, the candidates side by side. The claim
# runs the one this picks by name, with the commit that picked it.
experiment: validation_blocks
config: launch_scripts/configs/blocks.yaml
init: data/blocks_base_policy
suites: [blocks_validation]
seeds: [1, 2, 3]
methods: [grpo, lfh-paper, lfh-dec-fade, lfh-dec-fade-kl0.01]
lanes: 2
eval_episodes: 8          # 14 tasks: 112 episodes per checkpoint, SE <= 0.047
retention: blocks_retain
retention_episodes: 8
