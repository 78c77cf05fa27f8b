# The main job on one machine (run_local.sh): GRPO and LfH from the base policy
# (data/base_policy) on heldout_compose_hard, the five held-out compositions it cannot do
# (0.01-0.02 at the start), with the paper's step of 8 groups x K = 8 rollouts for 40 steps and
# its LfH defaults (as compose.yaml): c the 85th percentile of the first steps' hindsight
# losses, lambda so that the two terms' gradients pull equally, random selection of 70 % of the
# groups, an oracle that abstains ("unsure", R~ = 0.5) within 5 mm of a threshold. Every
# process binds to loopback and finds the others through unicast peers (127.0.0.1), so nothing
# needs multicast and nothing leaks onto a LAN; each run has its own partition.
experiment: local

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
  algorithm: lfh              # each method sets its own (lfh_method's --set pairs)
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
  sft:                        # init: sft and pretrain.sh: on 600 demonstration groups
    epochs: 40
    batch: 256
    lr: 1.0e-3

actor:
  suite: heldout_compose_hard # compositions the base policy never trained and cannot do yet
  k: 8
  groups_per_version: 8       # = learner.groups_per_step with one actor
  max_steps: 0                # the suite's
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
