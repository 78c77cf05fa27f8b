# The blocks world's base policy with the order-blind instruction encoder (a bag of word and
# position embeddings) instead of the GRU: the same demonstrations as pretrain_blocks.yaml (same
# suite, count and seed), the other candidate for the encoder, chosen between by transfer on the
# validation split (docs/RESULTS.md).
experiment: base_blocks_bag
config: launch_scripts/configs/pretrain.yaml
init: sft
demos: {suite: blocks_pretrain, groups: 2920}
suites: [blocks_validation]
methods: []
eval_episodes: 8
settings: {policy.encoder: bag}
