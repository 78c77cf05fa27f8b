# The paper's real-robot run on a Franka Research 3 (docs/LAB.md): the SFT policy fine-tuned on
# one held-out instruction, K = 4 rollouts of 30 s one after another, a binary reward from a
# person on the robot actor's page, the dual clip c = 3, one group per learner step. The robot
# actor runs on the lab PC wired to the FR3 (hosts[1]); the learner and the relabeler (a VLM
# server, OpenAI-compatible) on hosts[0]. Edit the addresses, the cameras, the scene's objects
# and the workspace box for your lab; `lfh-config --config THIS check` before the first run.
experiment: lab-fr3

transport:
  domain_id: 0
  interface: auto                   # the address this host reaches hosts[0] from
  hosts: [10.0.0.1, 10.0.0.2]       # learner + relabeler host, robot PC

policy:
  image_size: 64
  stem_channels: [16, 32, 32]
  film_blocks: 2
  hidden: 128
  log_std: -1.2
  log_std_min: -3.0

learner:
  algorithm: lfh
  groups_per_step: 1                # one robot, one group of K per update
  max_version_lag: 1                # the robot is slow: a group rolled under the previous version counts
  dual_clip: 3                      # the paper's c for the real robot
  hindsight_timeout_s: 600          # a VLM answering 4 x 30 s videos
  epochs: 2
  micro_batch: 256
  global_batch: 1024
  lr: 3.0e-4
  auto_cap: true
  auto_lambda: true
  kl_hindsight: true
  steps: 40                         # 160 rollouts
  checkpoint_every: 1               # every step is a person's half hour: never lose one

actor:
  suite: heldout_compose            # the instruction comes from robot.task
  relabel_every: 5                  # 2 fps of JPEG frames for the VLM
  seed: 1

robot:
  backend: franka
  task: push_bowl_left              # one held-out instruction
  k: 4
  episode_s: 30
  control_hz: 10
  reward: web
  page_bind: 0.0.0.0                # the page on the lab network (no authentication: a trusted network only)
  page_port: 8090
  policy_camera: third_person
  scene_objects: [red cube, green cube, blue cube, bowl, plate, mug]
  fixtures: [drawer]
  cameras:
    third_person: "0"               # /dev/video0, or rtsp://..., or a file
    wrist: "2"
    stale_s: 1.0
  safety:                           # the FR3 on a 1.2 x 0.8 m table, base 0.45 m behind its centre
    workspace_min: [-0.30, -0.35, 0.02]
    workspace_max: [0.30, 0.35, 0.45]
    max_step_m: 0.02                # 0.2 m/s at 10 Hz
    joint_margin_rad: 0.10
    watchdog_s: 0.3
  franka:
    host: 172.16.0.2                # the FR3's FCI address (the control box's second port)
    base_to_table: [0.45, 0.0, 0.0]

relabeler:
  mode: lfh
  selection: random
  fraction: 0.7
  backend: openai
  openai:
    base_url: http://127.0.0.1:8000/v1
    model: qwen3-vl
    media: video
    max_words: 12
