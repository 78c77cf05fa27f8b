# The base policy's behaviour cloning (launch_scripts/pretrain.sh): local.yaml with 20 SFT
# epochs over the 1800 demonstrations of the pretrain suite (~17 min with two torch threads).
experiment: base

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

policy:                       # 64x64 frames, ~0.34 M parameters (docs/PERFORMANCE.md)
  image_size: 64
  stem_channels: [16, 32, 32]
  film_blocks: 2
  hidden: 128
  log_std: -1.2               # exploration noise std 0.30 in action units (max step 3 cm)
  log_std_min: -3.0

learner:
  algorithm: lfh              # run_local.sh overrides per method
  groups_per_step: 4          # B groups of K rollouts per update
  max_version_lag: 0
  epochs: 2
  micro_batch: 256
  global_batch: 1024
  lr: 3.0e-4
  clip_low: 0.2
  clip_high: 0.2
  hindsight_lambda: 1.0
  hindsight_cap: 1.0e9
  steps: 30
  checkpoint_every: 5
  seed: 1
  sft:                        # on 600 demonstration groups (run_local.sh's default)
    epochs: 20
    batch: 256
    lr: 1.0e-3

actor:
  suite: heldout_push         # pushes SFT never made: what failed attempts achieve (docs/RESULTS.md)
  k: 8
  groups_per_version: 4       # = learner.groups_per_step with one actor
  max_steps: 0                # the suite's: 40 control steps per push
  seed: 1

relabeler:
  mode: lfh
  selection: threshold
  eta: 0.8
  backend: oracle
  concurrency: 4
  queue: 64
