# The comparison behind the paper's claims (launch_scripts/run_comparison.sh): GRPO, LfH and
# the paper's ablations, three seeds each, on the held-out push and position suites, every run
# from one behaviour-cloned policy with the same rollout budget. Hours with these settings;
# running it again resumes it.
experiment: comparison
config: launch_scripts/configs/local.yaml
init: sft
demos: {suite: train, groups: 600}
suites: [heldout_push, heldout_position]
seeds: [1, 2, 3]
methods: [grpo, lfh, rephrase-only, reward-only, random-reward, lfh-eta0.5, lfh-all, lfh-random]
lanes: 1
eval_episodes: 8
retention: retain        # six pretrained goals beside every evaluation (forgetting)
retention_episodes: 8
