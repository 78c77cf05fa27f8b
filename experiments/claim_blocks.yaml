# The registered claim (docs/RESULTS.md, "The claim, registered before it is tested"), run once:
# the blocks world's claim suite from its base policy, six seeds, the paper's step for 40 steps
# with a checkpoint every 2 (launch_scripts/configs/blocks.yaml), evaluations from initial states
# no run trains from, retention beside every checkpoint, every run of one build. The variant the
# validation split chooses (experiments/validation_blocks.yaml) joins `methods` by name before
# the run, in a commit that says so.
experiment: claim_blocks
config: launch_scripts/configs/blocks.yaml
init: data/blocks_base_policy
suites: [blocks_claim]
seeds: [1, 2, 3, 4, 5, 6]
methods: [grpo, ppo, grpo-dense, lfh-paper]
lanes: 2
eval_episodes: 8          # 14 tasks: 112 episodes per checkpoint, SE <= 0.047
eval_states: held-out
retention: blocks_retain
retention_episodes: 8
