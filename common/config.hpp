// The experiment config: one YAML file per experiment, read by every process, validated on
// load (unknown keys, wrong types and out-of-range values are errors naming file, line and key).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace lfh {

// How a process joins the DDS domain.
// DDS Security (docs/SECURITY.md): authentication, access control and encryption with Cyclone's
// plugins. Off while `pki` and `certificate` are empty. Each file defaults to
// launch_scripts/make_pki.sh's layout in `pki` for `identity`.
struct SecurityConfig {
  std::string pki;       // the folder make_pki.sh wrote
  std::string identity;  // "" : the process's role (learner, actor, relabeler; observer for tools)
  std::string identity_ca, certificate, private_key;    // "" : pki/identity_ca.pem, <identity>.pem, .key
  std::string permissions_ca, governance, permissions;  // "" : pki/permissions_ca.pem, governance.p7s,
                                                        //      permissions_<identity>.p7s
  bool enabled() const { return !pki.empty() || !certificate.empty(); }
};

struct TransportConfig {
  uint32_t domain_id = 0;
  // "" : the built-in config generated from the fields below (loopback, explicit peers);
  // "env": whatever CYCLONEDDS_URI says; anything else: a path to a Cyclone XML file.
  std::string cyclone_config;
  // Address or name of the network interface; "auto": the local address this host reaches
  // hosts[0] from (the routing table's choice; on hosts[0] itself its own address), resolved
  // when the process joins the domain, so one file serves every host.
  std::string interface = "127.0.0.1";
  std::vector<std::string> peers = {"127.0.0.1"};  // unicast discovery peers (no multicast)
  // The experiment's hosts (addresses, the learner's first): peers default to them.
  std::vector<std::string> hosts;
  int max_participant_index = 64;           // processes per host and domain
  int64_t max_message_size = 65500;         // UDP payload, bytes
  int64_t fragment_size = 64000;            // DDSI fragment, bytes
  int64_t whc_high = 64 << 20;              // writer history high-water mark, bytes
  int64_t socket_receive_buffer = 8 << 20;  // requested SO_RCVBUF, bytes
  SecurityConfig security;
};

// The identity a process of `role` takes in a secure experiment (make_pki.sh's names).
std::string security_identity_for(const std::string& role);

struct LoggingConfig {
  std::string level = "info";
  std::string dir;  // "" : stderr only
};

// The policy network's shape and exploration noise (policy::Architecture without the
// vocabulary, which comes from the scene).
struct PolicyConfig {
  int image_size = 64;
  std::vector<int64_t> stem_channels = {16, 32, 32};
  int film_blocks = 2;
  int word_dim = 32;
  int lang_dim = 64;
  int hidden = 128;
  int max_words = 12;
  std::string encoder = "gru";  // instruction encoder: "gru" (word order kept) or "bag" (legacy)
  double log_std = -1.2;        // per action component, in the [-1, 1] action units
  double log_std_min = -3.0;
  bool learn_log_std = false;
};

// Behaviour cloning on demonstrations (lfh-learner sft).
struct SftConfig {
  int epochs = 30;
  int batch = 256;
  double lr = 1e-3;
  double val_fraction = 0.1;  // of the demonstration groups, held out for the validation loss
  int augment_shift = 0;      // random image shift of up to this many pixels per sample (0 = off)
};

// PPO's critic and advantages (learner.algorithm = ppo or lfh-ppo): a value head on the policy's trunk,
// GAE(gamma, gae_lambda) over each trajectory with its terminal reward, advantages normalised
// over the step's samples; loss = L_clip + value_coef * 0.5 * (V - return)^2.
struct PpoConfig {
  double gamma = 0.99;
  double gae_lambda = 0.95;
  double value_coef = 0.5;
};

// The RL update (lfh-learner train); docs/ARCHITECTURE.md states its rules.
struct LearnerConfig {
  // grpo | lfh (GRPO + hindsight GRPO) | ppo | lfh-ppo (PPO's critic on the original groups,
  // hindsight GRPO on the relabeled ones: LfH whose original term never drops a group)
  std::string algorithm = "lfh";
  int groups_per_step = 4;           // B: groups of the current policy version per update
  int max_version_lag = 0;           // accept groups this many versions old
  double hindsight_timeout_s = 120;  // wait for the relabeler's answer to each group
  int epochs = 2;
  int micro_batch = 256;    // samples per forward/backward
  int global_batch = 1024;  // samples per optimizer step (gradient accumulation)
  double lr = 3e-4;
  double adam_beta1 = 0.9, adam_beta2 = 0.95, adam_eps = 1e-8;
  double weight_decay = 0.01;
  double grad_clip = 1.0;
  double clip_low = 0.2, clip_high = 0.2;
  double dual_clip = 0;  // PPO dual-clip constant for negative advantages (0: off)
  double log_ratio_limit = 20;
  double kl_beta = 0;  // k3 KL to the initial (reference) policy
  double hindsight_lambda = 1.0;
  double hindsight_cap = 1e9;  // c in lambda * min(L_H, c)
  bool auto_cap = false;       // c := quantile of the first auto_cap_steps' hindsight losses
  int auto_cap_steps = 3;
  double auto_cap_quantile = 0.85;
  // lambda := the median over the first auto_cap_steps steps of the lambda rule's ratio;
  // hindsight_lambda is used until then.
  bool auto_lambda = false;
  // "gradient": |grad L_GRPO| / |grad L_H| (the first micro batch's, before lambda), so the two
  // terms pull about equally; "loss": |L_GRPO| / |min(L_H, c)| (means over the step's micro
  // batches), the paper's appendix B: "the weighted LfH batch loss roughly equal to the original
  // batch policy loss".
  std::string lambda_rule = "gradient";
  // The auto lambda's aim: hindsight's pull as a fraction of the original term's (1: equal, the
  // paper's rule). Below 1 hindsight is a bounded auxiliary, for a learner whose original term
  // has signal from the first step (PPO's critic) and competes with it under the gradient clip.
  double hindsight_pull = 1.0;
  // Hindsight that fades as the original groups become informative: each step's lambda is the
  // lambda in force times the share of its original groups without a reward spread (GRPO learns
  // nothing from those). 1 while every group fails alike; 0 once every group is mixed.
  bool hindsight_fade = false;
  // The hindsight ratio. paper: pi(a|o,g') / pi_old(a|o,g), clipped (the action was sampled
  // under g, so at theta_old it is not 1). decoupled: the trust region is taken around
  // pi_old(.|o,g') — ratio pi(a|o,g') / pi_old(a|o,g'), clipped — and the off-policy weight
  // pi_old(a|o,g') / pi_old(a|o,g), detached and capped at hindsight_weight_cap, scales the
  // advantage (decoupled PPO / V-trace style truncated importance sampling).
  std::string hindsight_ratio = "paper";
  double hindsight_weight_cap = 1.0;
  bool kl_hindsight = false;  // the KL term also over hindsight samples, under g' (the paper's objective)
  // Exploration noise std per action component for a run started from its initial checkpoint
  // (0: the checkpoint's). A resumed run keeps its checkpoint's and refuses another value.
  double exploration_std = 0;
  // Where the network trains, for train and sft alike: "cpu", "cuda" or "cuda:N". CUDA needs a
  // LibTorch built with it (Torch_DIR); the learner stops at start, saying so, when none is.
  std::string device = "cpu";
  int steps = 0;  // 0: until interrupted
  int checkpoint_every = 5;
  // Checkpoints kept: the newest N (and the best evaluated one, when EVAL actors evaluate); 0
  // keeps every one. The resume point is apart.
  int keep_checkpoints = 0;
  uint64_t seed = 1;
  SftConfig sft;
  PpoConfig ppo;
};

struct ActorConfig {
  std::string suite = "train";
  int k = 8;
  int groups_per_version = 4;  // with lag 0: groups rolled per policy version, then wait
  int max_steps = 0;           // caps every task's episode length in policy rollouts (not demos); 0: the suite's
  int relabel_every = 5;       // control steps between relabeler frames of TRAIN groups (0: none)
  // sparse: 1 on success, else 0. progress: a dense reward from the privileged state, 1 on
  // success, else the share of the commanded predicate's initial margin closed, in [0, 1).
  std::string reward = "sparse";
  // Several actors of one experiment: each takes every shard_count-th of the (task, initial
  // state) draws of the shared seed, starting at shard_index, so no two roll the same one.
  // groups_per_version is then each actor's share of learner.groups_per_step.
  int shard_index = 0;
  int shard_count = 1;
  // static: each actor rolls groups_per_version groups per version from its shard of the draws.
  // demand: the learner's WorkOrders say which draws each actor rolls (any number of actors,
  // joining and leaving; a silent one's draws go to the others). Learner and actors must agree.
  std::string work = "static";
  // Where the policy runs its inference (cpu, cuda, cuda:N), for lfh-actor and lfh-eval alike.
  std::string device = "cpu";
  uint64_t seed = 1;
};

// The oracle backend (sim): judges from the privileged state; optional noise emulates a VLM.
struct OracleConfig {
  double unsure_band = 0.0;  // |margin| below this scores 0.5 ("unsure"), in the predicate's unit
  double wrong_rate = 0.0;   // probability of describing a predicate the anchor did not achieve
  double flip_rate = 0.0;    // probability of flipping each 1/0 reward
  // A VLM-like judge: each 1/0 reward it answers is wrong with probability
  // 0.5 * exp(-|margin| / error_scale) — at chance on the threshold, reliable far from it (the
  // predicate's unit; 0: off). The unsure band, where on, abstains before this error applies.
  double error_scale = 0.0;
};

// The OpenAI-compatible VLM backend (vLLM, SGLang, llama.cpp's server).
struct OpenAiConfig {
  std::string base_url = "http://127.0.0.1:8000/v1";
  std::string model = "qwen3-vl";
  std::string api_key_env = "LFH_VLM_API_KEY";  // the key is read from this variable, never logged
  double temperature = 0.8;
  int max_tokens = 1024;
  int64_t max_reply_bytes = 4 << 20;  // a reply longer than this is cut off and the query fails
  double timeout_s = 120;
  int retries = 3;               // on 429, 5xx and connection errors
  double backoff_s = 1.0;        // doubled after each retry
  int max_frames = 8;            // relabeler frames per proposal request (first and last kept)
  std::string media = "images";  // images: base64 JPEG image parts; video: one mp4 video part
  int video_fps = 2;
  std::string propose_prompt;    // "" : relabeler/prompts/propose.txt
  std::string score_prompt;      // "" : relabeler/prompts/score.txt
  bool check_words = true;       // refuse a g' with a word outside the scene's grammar vocabulary
  int max_words = 12;            // at most policy.max_words: a longer g' could not be trained on
  std::string cassette = "off";  // off | record | replay
  std::string cassette_path;     // JSONL of request key -> response body
};

// The parts of the relabeling question that the ablations switch off. The VLM's prompts lose
// the marked section ({?name} ... {/name}); the oracle answers as that VLM would: without the
// Nothing option it guesses a goal where it would have said Nothing, without unsure it scores
// 1 or 0 whatever its band. The object list has no oracle meaning (it names only the grammar).
struct PromptParts {
  bool objects = true;  // the scene's object list
  bool nothing = true;  // the "Nothing" answer to the proposal
  bool unsure = true;   // the "unsure" answer to the scoring
};

// lfh-relabeler: which groups it takes and how it answers (docs/ARCHITECTURE.md, relabeler).
struct RelabelerConfig {
  std::string mode = "lfh";             // lfh | rephrase-only | reward-only | random-reward
  std::string selection = "threshold";  // threshold (mean R < eta) | all | random
  double eta = 0.8;
  double fraction = 0.5;           // selection random: probability a group is taken
  std::string backend = "oracle";  // oracle | openai
  uint64_t seed = 1;               // anchors, random selection, noise: hash(seed, group_id)
  int concurrency = 8;             // backend calls in flight
  int queue = 64;                  // groups waiting; the oldest is answered BACKEND_FAILED when full
  PromptParts prompt;
  OracleConfig oracle;
  OpenAiConfig openai;
};

// The lab actor (lfh-robot-actor, docs/LAB.md): one arm, K episodes of one instruction one after
// another, rewards from a person.
struct RobotSafetyConfig {
  std::vector<double> workspace_min = {-0.35, -0.40, 0.01};  // grip point bounds, m, policy frame
  std::vector<double> workspace_max = {0.35, 0.40, 0.50};
  double max_step_m = 0.03;        // translation per control period
  double joint_margin_rad = 0.05;  // a joint this close to a limit ends the episode
  double watchdog_s = 0.5;         // no command for this long: the arm is halted, the episode aborted
};

struct RobotCamerasConfig {
  // A device index ("0"), a URL, a video file, "sim" (the sim backend's camera) or "" (none).
  std::string third_person = "sim";
  std::string wrist = "sim";
  double stale_s = 2.0;  // a camera with no new frame for this long is an error, never a hang
};

struct FrankaConfig {
  std::string host = "172.16.0.2";                   // the FR3's FCI address
  std::vector<double> base_to_table = {0.45, 0, 0};  // the policy frame's origin in the robot's base frame, m
};

struct RobotConfig {
  std::string backend = "sim";  // sim | franka
  std::string task;             // a task id of actor.suite ("" : its first)
  int k = 4;                    // episodes per group, rolled one after another
  double episode_s = 30;
  double control_hz = 10;
  std::string reward = "web";           // web (the page) | terminal
  std::string page_bind = "127.0.0.1";  // an IPv4 address, or the name of the lab network's interface
  int page_port = 8090;                 // 0: any free port (written to <dir>/page_port)
  // The page's token, required by every request but the emergency stop: "" draws a random one
  // at start (printed in the page's URL and written to <dir>/page_url, owner-only); or a file
  // holding one (at least 16 characters), so the URL stays the same across restarts.
  std::string page_token_file;
  double view_fps = 10;  // the page's live camera views, frames per second, in every phase
  // A gamepad or SpaceMouse (Linux evdev, /dev/input/eventN) for the person to take over an
  // episode and drive the arm (actor/robot/teleop.hpp); "" : the page's keys only.
  std::string teleop_device;
  double sim_speed = 1;  // sim backend: 1 real time, 2 twice as fast, 0 unpaced
  std::string dir;       // episodes on disk; "" : runs/<experiment>/robot
  std::string policy_camera = "third_person";
  std::vector<std::string> scene_objects;  // franka: what the scene holds (the task grammar's words)
  std::vector<std::string> fixtures;
  RobotCamerasConfig cameras;
  RobotSafetyConfig safety;
  FrankaConfig franka;
};

struct Config {
  std::string experiment = "default";
  TransportConfig transport;
  LoggingConfig logging;
  PolicyConfig policy;
  LearnerConfig learner;
  ActorConfig actor;
  RelabelerConfig relabeler;
  RobotConfig robot;
  std::string source;  // the file it came from, or "<defaults>"
};

// What learner.algorithm implies: a relabeler's answers are trained on (lfh, lfh-ppo); the
// original samples take GAE advantages from a value head (ppo, lfh-ppo).
bool uses_hindsight(const LearnerConfig& c);
bool uses_critic(const LearnerConfig& c);

// Loads and validates `path` with the command line's `--set key.path=value` assignments applied
// on top (errors about a set key name the --set); throws config::ConfigError.
Config load_config(const std::string& path, const std::vector<std::string>& sets = {});
// Validates YAML text (`name` stands for the file in messages).
Config parse_config(const std::string& text, const std::string& name, const std::vector<std::string>& sets = {});

// One `key.path=value` assignment and where it came from, for errors ("" : the command line's
// --set): the overlays a method or an experiment plan lays on a config.
struct Assignment {
  std::string text;
  std::string origin;
};
// load_config with assignments from several places, applied in order.
Config load_config(const std::string& path, const std::vector<Assignment>& sets);

// Every setting of `c`, defaults included, as YAML that parse_config reads back to the same
// Config: what `lfh-config dump` prints.
std::string dump_config(const Config& c);
// One setting by its key path ("learner.steps", "transport.peers"), as dump_config writes it
// (a list as a YAML flow list). Throws config::ConfigError naming an unknown key.
std::string config_value(const Config& c, const std::string& key);

// The settings an actor shares with the learner it rolls for, as its TrajectoryGroups carry them
// (key, value as config_value gives it): the learner refuses a group whose settings differ from
// its own. `robot`: the lab actor's (its K is robot.k).
std::vector<std::pair<std::string, std::string>> actor_shared_settings(const Config& c, bool robot);

// An experiment id becomes a DDS partition: letters, digits, '_', '-', '.' only.
void check_experiment_id(const std::string& id);

}  // namespace lfh
