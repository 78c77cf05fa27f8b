# The methods an experiment plan names, as overlays of settings on its config.
#
# A method's name is a base followed by options, joined by '-': lfh-dec-fade-eta0.1 is the
# settings of the base lfh, then of the options dec, fade and eta (with the value 0.1), applied
# in that order (a later one wins). An option with `value:` takes a number written right after
# its name (eta0.1, ep4, lr0.0001); `$` in its settings stands for it. `optional` means the
# option also stands alone (random, random0.7), and then its settings that hold `$` are left
# out. `for:` lists the bases an option may follow (default: every base); `not_with:` the
# options it excludes. lfh-experiment method NAME prints what a name resolves to.
#
# A method runs a relabeler when its learner.algorithm trains on hindsight (lfh, lfh-ppo).

bases:
  grpo: {learner.algorithm: grpo}
  ppo: {learner.algorithm: ppo}                    # PPO with a value head
  lfh: {learner.algorithm: lfh, relabeler.mode: lfh}
  # The paper's data ablations: only the instruction relabeled, only the reward, a random reward.
  rephrase-only: {learner.algorithm: lfh, relabeler.mode: rephrase-only}
  reward-only: {learner.algorithm: lfh, relabeler.mode: reward-only}
  random-reward: {learner.algorithm: lfh, relabeler.mode: random-reward}

options:
  # Group selection (paper section 4): a threshold eta, every group, or a random fraction.
  eta: {value: number, for: &lfh [lfh, rephrase-only, reward-only, random-reward],
        set: {relabeler.selection: threshold, relabeler.eta: $}}
  all: {for: *lfh, set: {relabeler.selection: all}}
  random: {value: optional, for: *lfh, set: {relabeler.selection: random, relabeler.fraction: $}}
  # LfH on PPO's critic: its advantages on the original groups, hindsight GRPO on the relabeled.
  ppo: {for: [lfh], set: {learner.algorithm: lfh-ppo}}
  # The hindsight term: the decoupled ratio, its weight cap, fading as original groups become
  # informative, a fixed lambda or the auto lambda's aim, the auto cap.
  dec: {for: *lfh, set: {learner.hindsight_ratio: decoupled}}
  wcap: {value: number, for: *lfh, set: {learner.hindsight_weight_cap: $}}
  fade: {for: *lfh, set: {learner.hindsight_fade: true}}
  # Without auto_lambda false a config's auto lambda would replace the fixed one.
  lam: {value: number, for: *lfh, not_with: [pull], set: {learner.hindsight_lambda: $, learner.auto_lambda: false}}
  pull: {value: number, for: *lfh, not_with: [lam], set: {learner.auto_lambda: true, learner.hindsight_pull: $}}
  autocap: {for: *lfh, set: {learner.auto_cap: true}}
  # The paper's LfH exactly (appendix B): its ratio pi(a|o,g')/pi_old(a|o,g), groups below eta 0.8,
  # c the 85th percentile of the first steps' hindsight losses, lambda so that the weighted
  # hindsight loss equals the original loss, no fade. lfh-paper is the claim's "paper LfH".
  paper: {for: [lfh], not_with: [dec, fade, lam, pull, eta, all, random],
          set: {learner.hindsight_ratio: paper, relabeler.selection: threshold, relabeler.eta: 0.8,
                learner.auto_cap: true, learner.auto_cap_quantile: 0.85, learner.auto_lambda: true,
                learner.lambda_rule: loss, learner.hindsight_pull: 1, learner.hindsight_fade: false}}
  # KL to the initial policy, on hindsight samples too.
  kl: {value: number, for: *lfh, set: {learner.kl_beta: $, learner.kl_hindsight: true}}
  # The prompt ablations, and an oracle that judges like a VLM (wrong with probability
  # 0.5 exp(-|margin| / X), X in metres).
  noobjects: {for: *lfh, set: {relabeler.prompt.objects: false}}
  nonothing: {for: *lfh, set: {relabeler.prompt.nothing: false}}
  nounsure: {for: *lfh, set: {relabeler.prompt.unsure: false}}
  err: {value: number, for: *lfh, set: {relabeler.oracle.error_scale: $}}
  # Every base: the dense progress reward, the dual clip, the exploration noise, the epochs and
  # the learning rate (the sweeps).
  dense: {set: {actor.reward: progress}}
  dual: {value: number, set: {learner.dual_clip: $}}
  std: {value: number, set: {learner.exploration_std: $}}
  ep: {value: integer, set: {learner.epochs: $}}
  lr: {value: number, set: {learner.lr: $}}
