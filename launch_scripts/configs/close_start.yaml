# RL from scratch on the close_start suite, small enough for the full comparison on two cores
# (launch_scripts/run_comparison.sh with --set init=scratch --set 'suites=[close_start]'): 16 px
# frames, K = 8, 20 to 45 control steps, fixed exploration std 0.5 (~1.5 cm per step).
experiment: close_start

transport:
  domain_id: 0
  cyclone_config: ""          # "" = built from the keys below; "env" = CYCLONEDDS_URI; or a file
  interface: 127.0.0.1
  # peers: the hosts, or 127.0.0.1 without them (transport.hosts makes a multi-host run)
  max_participant_index: 64   # processes per host on this domain
  max_message_size: 65500     # bytes of UDP payload
  fragment_size: 64000
  whc_high: 67108864          # 64 MiB of unacknowledged data per writer before it blocks
  socket_receive_buffer: 8388608

logging:
  level: info
  dir: ""                     # run_local.sh gives each process its own --log-file

policy:                       # 16x16 frames
  image_size: 16
  stem_channels: [8, 16]
  film_blocks: 1
  word_dim: 16
  lang_dim: 16
  hidden: 64
  log_std: -0.7
  log_std_min: -0.7
  learn_log_std: false

learner:
  algorithm: lfh              # run_comparison.sh overrides per method
  groups_per_step: 4
  max_version_lag: 0
  epochs: 4
  micro_batch: 160
  global_batch: 160
  lr: 3.0e-3
  weight_decay: 0             # so that a step without gradient leaves the network as it was
  clip_low: 0.2
  clip_high: 0.2
  hindsight_lambda: 1.0
  hindsight_cap: 1.0e9
  steps: 15
  checkpoint_every: 3
  seed: 1

actor:
  suite: close_start
  k: 8
  groups_per_version: 4       # = learner.groups_per_step with one actor
  max_steps: 0                # the suite's per-task budgets (20 to 45 steps)
  seed: 1

relabeler:
  mode: lfh
  selection: threshold
  eta: 0.8
  backend: oracle
  concurrency: 4
  queue: 64
