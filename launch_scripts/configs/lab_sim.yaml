# The lab's setting (configs/lab_fr3.yaml) with no robot at all: the sim backend behind the
# same Robot interface, its simulated cameras, every process on this host's loopback. For
# trying the page, the terminal and the safety rules before a lab has an arm (docs/LAB.md):
#   lfh-robot-actor --config launch_scripts/configs/lab_sim.yaml --checkpoint data/base_policy
experiment: lab-sim

transport:
  domain_id: 0
  interface: 127.0.0.1
  # peers: the hosts, or 127.0.0.1 without them (transport.hosts makes a multi-host run)

learner:
  algorithm: lfh
  groups_per_step: 1
  max_version_lag: 1
  dual_clip: 3
  hindsight_timeout_s: 600
  steps: 40
  checkpoint_every: 1

actor:
  suite: heldout_compose
  relabel_every: 5
  seed: 1

robot:
  backend: sim
  task: push_bowl_left
  k: 4
  episode_s: 30
  control_hz: 10
  reward: web
  page_bind: 127.0.0.1
  page_port: 8090
  sim_speed: 1                      # real time, as an arm would run
  cameras: {third_person: sim, wrist: sim}
  safety:                           # the sim controller's box (its home pose is above the FR3 box)
    workspace_min: [-0.35, -0.40, 0.01]
    workspace_max: [0.35, 0.40, 0.50]
    max_step_m: 0.02
    joint_margin_rad: 0.10
    watchdog_s: 0.3

relabeler:
  backend: oracle                   # the groups carry no privileged state: the oracle needs --sim-privileged
