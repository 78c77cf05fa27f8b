# The main job's config shrunk for test_run_local (which starts it from SFT): tiny network, a
# few demonstrations and epochs, two learner steps of two groups of K = 4 short episodes on
# heldout_push (the SFT policy's training scene), threshold selection so that every failed
# group is relabeled.
experiment: tiny
transport:
  interface: 127.0.0.1
  # peers: the hosts, or 127.0.0.1 without them (transport.hosts makes a multi-host run)
policy: {image_size: 32, stem_channels: [8, 16], film_blocks: 1, hidden: 32, log_std: -1.2, log_std_min: -3.0}
learner:
  algorithm: lfh
  groups_per_step: 2
  epochs: 1
  micro_batch: 64
  global_batch: 128
  steps: 2
  checkpoint_every: 1
  seed: 1
  sft: {epochs: 2, batch: 64, lr: 1.0e-3}
actor:
  suite: heldout_push
  k: 4
  groups_per_version: 2
  max_steps: 10
  seed: 1
relabeler: {mode: lfh, selection: threshold, eta: 0.8, backend: oracle}
