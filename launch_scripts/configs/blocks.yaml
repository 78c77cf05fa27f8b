# The blocks world (tasks/scenes/blocks.yaml) from its base policy: the paper's step of 8 groups
# x K = 8 rollouts for 40 steps, a checkpoint every 2 steps (so that a 5x sample-efficiency
# ratio is observable on the evaluation grid), on the validation split by default: every choice
# of method and setting is made there, the claim suite is run once (docs/RESULTS.md).
#   build/bin/lfh-experiment run experiments/validation_blocks.yaml   (and claim_blocks.yaml, once)
experiment: blocks
transport:
  domain_id: 0
  interface: 127.0.0.1
  # peers: the hosts, or 127.0.0.1 without them (transport.hosts makes a multi-host run)

policy:                       # as local.yaml (the base policy's own architecture is what runs)
  image_size: 64
  stem_channels: [16, 32, 32]
  film_blocks: 2
  hidden: 128
  log_std: -1.2
  log_std_min: -3.0

learner:
  algorithm: lfh
  groups_per_step: 8          # the paper's 64 rollouts per step
  max_version_lag: 0
  epochs: 2
  micro_batch: 256
  global_batch: 1024
  lr: 3.0e-4
  clip_low: 0.2
  clip_high: 0.2
  hindsight_lambda: 1.0       # until the auto lambda is fixed
  hindsight_cap: 1.0e9
  auto_cap: true
  auto_lambda: true
  auto_cap_steps: 3
  auto_cap_quantile: 0.85
  kl_hindsight: true          # the KL term (kl_beta, 0 here as in the paper's sim runs) over hindsight samples too
  steps: 40
  checkpoint_every: 2
  seed: 1
  sft:
    epochs: 20
    batch: 256
    lr: 1.0e-3

actor:
  suite: blocks_validation
  k: 8
  groups_per_version: 8       # = learner.groups_per_step with one actor
  max_steps: 0
  seed: 1

relabeler:
  mode: lfh
  selection: random
  fraction: 0.7
  backend: oracle
  concurrency: 4
  queue: 64
  oracle:
    unsure_band: 0.005        # m (or rad) of margin: the VLM-like abstention
