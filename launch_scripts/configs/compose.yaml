# The held-out compositions from the base policy (data/base_policy, remade by
# launch_scripts/pretrain.sh): the paper's step of 8 groups x K = 8 rollouts for 40 steps, on
# heldout_compose, with the paper's LfH defaults on: c the 85th percentile of the first steps'
# hindsight losses, lambda so that the two terms' gradients pull equally, random selection of
# 70 % of the groups, an oracle that abstains ("unsure", R~ = 0.5) within 5 mm of a threshold.
#   launch_scripts/run_comparison.sh compose launch_scripts/configs/compose.yaml --set init=data/base_policy \
#     --set 'suites=[heldout_compose]' --set 'seeds=[1,2,3,4]' --set 'methods=[grpo,lfh]'
experiment: compose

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
  checkpoint_every: 10
  seed: 1
  sft:
    epochs: 20
    batch: 256
    lr: 1.0e-3

actor:
  suite: heldout_compose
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
