#include "common/config.hpp"

#include <algorithm>
#include <charconv>
#include <type_traits>
#include <cstdint>
#include <regex>

#include <yaml-cpp/yaml.h>

#include "common/config_node.hpp"

namespace lfh {
namespace {

SecurityConfig parse_security(config::Node n) {
  SecurityConfig s;
  s.pki = n.get_string("pki", s.pki);
  s.identity = n.get_string("identity", s.identity);
  s.identity_ca = n.get_string("identity_ca", s.identity_ca);
  s.certificate = n.get_string("certificate", s.certificate);
  s.private_key = n.get_string("private_key", s.private_key);
  s.permissions_ca = n.get_string("permissions_ca", s.permissions_ca);
  s.governance = n.get_string("governance", s.governance);
  s.permissions = n.get_string("permissions", s.permissions);
  n.finish();
  if (s.pki.empty() && s.certificate.empty())
    for (const auto& [key, value] : {std::pair{"identity_ca", s.identity_ca},
                                     {"private_key", s.private_key},
                                     {"permissions_ca", s.permissions_ca},
                                     {"governance", s.governance},
                                     {"permissions", s.permissions},
                                     {"identity", s.identity}})
      if (!value.empty())
        throw config::ConfigError(n.file() + ": 'transport.security." + key +
                                  "' is set but security is off: give 'transport.security.pki' (or "
                                  "'transport.security.certificate' and the other files)");
  if (s.pki.empty() && !s.certificate.empty())
    for (const auto& [key, value] : {std::pair{"identity_ca", s.identity_ca},
                                     {"private_key", s.private_key},
                                     {"permissions_ca", s.permissions_ca},
                                     {"governance", s.governance},
                                     {"permissions", s.permissions}})
      if (value.empty())
        throw config::ConfigError(n.file() + ": 'transport.security." + key +
                                  "' is needed when 'transport.security.certificate' is given without "
                                  "'transport.security.pki'");
  if (!s.identity.empty() && s.identity.find_first_of("/ ") != std::string::npos)
    throw config::ConfigError(n.file() + ": 'transport.security.identity' must be a name (as in make_pki.sh), not '" +
                              s.identity + "'");
  return s;
}

TransportConfig parse_transport(config::Node n) {
  TransportConfig t;
  t.domain_id = static_cast<uint32_t>(n.get_int("domain_id", t.domain_id, 0, 230));
  t.cyclone_config = n.get_string("cyclone_config", t.cyclone_config);
  t.interface = n.get_string("interface", t.interface);
  t.hosts = n.get_string_list("hosts", t.hosts);
  t.peers = n.get_string_list("peers", n.has("peers") || t.hosts.empty() ? t.peers : t.hosts);
  t.max_participant_index = static_cast<int>(n.get_int("max_participant_index", t.max_participant_index, 1, 120));
  t.max_message_size = n.get_int("max_message_size", t.max_message_size, 1400, 65500);
  t.fragment_size = n.get_int("fragment_size", t.fragment_size, 1025, 64000);
  t.whc_high = n.get_int("whc_high", t.whc_high, 1 << 16, int64_t{1} << 32);
  t.socket_receive_buffer = n.get_int("socket_receive_buffer", t.socket_receive_buffer, 0, int64_t{1} << 30);
  t.security = parse_security(n.section("security"));
  n.finish();
  if (t.interface == "auto" && t.hosts.empty())
    throw config::ConfigError(n.file() +
                              ": 'transport.interface: auto' finds the interface from the route to the "
                              "first of 'transport.hosts', which is empty");
  // A multi-host run that could not hear itself is refused here, naming the keys, instead of
  // waiting for peers it never reaches.
  // (Addresses only: a name that resolves to loopback is config_check's.)
  const auto loopback = [](const std::string& a) { return a.rfind("127.", 0) == 0 || a == "::1"; };
  if (!t.hosts.empty() && n.has("peers"))
    for (const auto& h : t.hosts)
      if (std::find(t.peers.begin(), t.peers.end(), h) == t.peers.end())
        throw config::ConfigError(n.file() + ": 'transport.peers' leaves out '" + h + "' of 'transport.hosts': its " +
                                  "processes would never be found (the peers default to the hosts: leave " +
                                  "'transport.peers' out, or list every host in it)");
  if (!t.hosts.empty() && std::any_of(t.hosts.begin(), t.hosts.end(), loopback) &&
      !std::all_of(t.hosts.begin(), t.hosts.end(), loopback))
    throw config::ConfigError(n.file() + ": 'transport.hosts' mixes loopback and other addresses: the host given as " +
                              "loopback could not be reached from the others (a name that resolves to 127.0.1.1, " +
                              "Debian's line for the host's own name, does that: give its address)");
  if (loopback(t.interface))
    for (const auto& p : t.peers)
      if (!loopback(p) && p != "localhost")
        throw config::ConfigError(n.file() + ": 'transport.interface' is " + t.interface + " (loopback) but '" + p +
                                  "' of 'transport.peers' is another host: nothing would reach it (interface: auto " +
                                  "takes the address that routes to the first of 'transport.hosts')");
  if (t.fragment_size > t.max_message_size - 256)
    throw config::ConfigError(n.file() + ": 'transport.fragment_size' (" + std::to_string(t.fragment_size) +
                              ") must be at least 256 bytes below 'transport.max_message_size' (" +
                              std::to_string(t.max_message_size) + ")");
  return t;
}

LoggingConfig parse_logging(config::Node n) {
  LoggingConfig l;
  l.level = n.get_enum("level", l.level, {"trace", "debug", "info", "warn", "error"});
  l.dir = n.get_string("dir", l.dir);
  n.finish();
  return l;
}

PolicyConfig parse_policy(config::Node n) {
  PolicyConfig p;
  p.image_size = static_cast<int>(n.get_int("image_size", p.image_size, 16, 256));
  p.stem_channels = n.get_int_list("stem_channels", p.stem_channels, 1, 256);
  p.film_blocks = static_cast<int>(n.get_int("film_blocks", p.film_blocks, 1, 8));
  p.word_dim = static_cast<int>(n.get_int("word_dim", p.word_dim, 1, 1024));
  p.lang_dim = static_cast<int>(n.get_int("lang_dim", p.lang_dim, 1, 1024));
  p.hidden = static_cast<int>(n.get_int("hidden", p.hidden, 1, 4096));
  p.max_words = static_cast<int>(n.get_int("max_words", p.max_words, 1, 64));
  p.encoder = n.get_enum("encoder", p.encoder, {"gru", "bag"});
  p.log_std = n.get_double("log_std", p.log_std, -10, 2);
  p.log_std_min = n.get_double("log_std_min", p.log_std_min, -10, 2);
  p.learn_log_std = n.get_bool("learn_log_std", p.learn_log_std);
  n.finish();
  if (p.log_std < p.log_std_min)
    throw config::ConfigError(n.file() + ": 'policy.log_std' (" + std::to_string(p.log_std) +
                              ") is below 'policy.log_std_min' (" + std::to_string(p.log_std_min) + ")");
  const int div = 1 << p.stem_channels.size();
  if (p.image_size % div != 0)
    throw config::ConfigError(n.file() + ": 'policy.image_size' (" + std::to_string(p.image_size) +
                              ") must be a multiple of " + std::to_string(div) +
                              " (one halving per stem channel entry)");
  return p;
}

SftConfig parse_sft(config::Node n) {
  SftConfig s;
  s.epochs = static_cast<int>(n.get_int("epochs", s.epochs, 1, 10000));
  s.batch = static_cast<int>(n.get_int("batch", s.batch, 1, 1 << 16));
  s.lr = n.get_double("lr", s.lr, 1e-8, 1);
  s.val_fraction = n.get_double("val_fraction", s.val_fraction, 0, 0.5);
  s.augment_shift = static_cast<int>(n.get_int("augment_shift", s.augment_shift, 0, 16));
  n.finish();
  return s;
}

PpoConfig parse_ppo(config::Node n) {
  PpoConfig p;
  p.gamma = n.get_double("gamma", p.gamma, 0, 1);
  p.gae_lambda = n.get_double("gae_lambda", p.gae_lambda, 0, 1);
  p.value_coef = n.get_double("value_coef", p.value_coef, 0, 100);
  n.finish();
  return p;
}

// A device setting's form (whether the device exists is the process's to say, at start).
void check_device(const config::Node& n, const std::string& key, const std::string& value) {
  if (!std::regex_match(value, std::regex("cpu|cuda(:[0-9]+)?")))
    throw config::ConfigError(n.file() + ": '" + key + "' must be cpu, cuda or cuda:N, not '" + value + "'");
}

LearnerConfig parse_learner(config::Node n) {
  LearnerConfig l;
  l.algorithm = n.get_enum("algorithm", l.algorithm, {"grpo", "lfh", "ppo", "lfh-ppo"});
  l.groups_per_step = static_cast<int>(n.get_int("groups_per_step", l.groups_per_step, 1, 4096));
  l.max_version_lag = static_cast<int>(n.get_int("max_version_lag", l.max_version_lag, 0, 1000));
  l.hindsight_timeout_s = n.get_double("hindsight_timeout_s", l.hindsight_timeout_s, 0.1, 86400);
  l.epochs = static_cast<int>(n.get_int("epochs", l.epochs, 1, 100));
  l.micro_batch = static_cast<int>(n.get_int("micro_batch", l.micro_batch, 1, 1 << 20));
  l.global_batch = static_cast<int>(n.get_int("global_batch", l.global_batch, 1, 1 << 24));
  l.lr = n.get_double("lr", l.lr, 0, 1);
  l.adam_beta1 = n.get_double("adam_beta1", l.adam_beta1, 0, 0.999999);
  l.adam_beta2 = n.get_double("adam_beta2", l.adam_beta2, 0, 0.999999);
  l.adam_eps = n.get_double("adam_eps", l.adam_eps, 1e-12, 1);
  l.weight_decay = n.get_double("weight_decay", l.weight_decay, 0, 1);
  l.grad_clip = n.get_double("grad_clip", l.grad_clip, 0, 1e6);
  l.clip_low = n.get_double("clip_low", l.clip_low, 0, 1);
  l.clip_high = n.get_double("clip_high", l.clip_high, 0, 100);
  l.dual_clip = n.get_double("dual_clip", l.dual_clip, 0, 1000);
  l.log_ratio_limit = n.get_double("log_ratio_limit", l.log_ratio_limit, 0.1, 80);
  l.kl_beta = n.get_double("kl_beta", l.kl_beta, 0, 100);
  l.hindsight_lambda = n.get_double("hindsight_lambda", l.hindsight_lambda, 0, 1000);
  l.hindsight_cap = n.get_double("hindsight_cap", l.hindsight_cap, -1e9, 1e9);
  l.auto_cap = n.get_bool("auto_cap", l.auto_cap);
  l.auto_lambda = n.get_bool("auto_lambda", l.auto_lambda);
  l.hindsight_pull = n.get_double("hindsight_pull", l.hindsight_pull, 0.01, 100);
  l.lambda_rule = n.get_enum("lambda_rule", l.lambda_rule, {"gradient", "loss"});
  l.hindsight_fade = n.get_bool("hindsight_fade", l.hindsight_fade);
  l.auto_cap_steps = static_cast<int>(n.get_int("auto_cap_steps", l.auto_cap_steps, 1, 1000));
  l.auto_cap_quantile = n.get_double("auto_cap_quantile", l.auto_cap_quantile, 0, 1);
  l.hindsight_ratio = n.get_enum("hindsight_ratio", l.hindsight_ratio, {"paper", "decoupled"});
  l.hindsight_weight_cap = n.get_double("hindsight_weight_cap", l.hindsight_weight_cap, 0.01, 1000);
  l.kl_hindsight = n.get_bool("kl_hindsight", l.kl_hindsight);
  l.exploration_std = n.get_double("exploration_std", l.exploration_std, 0, 10);
  l.device = n.get_string("device", l.device);
  l.steps = static_cast<int>(n.get_int("steps", l.steps, 0, 1 << 30));
  l.checkpoint_every = static_cast<int>(n.get_int("checkpoint_every", l.checkpoint_every, 1, 1 << 30));
  l.keep_checkpoints = static_cast<int>(n.get_int("keep_checkpoints", l.keep_checkpoints, 0, 1 << 30));
  l.seed = static_cast<uint64_t>(n.get_int("seed", static_cast<int64_t>(l.seed), 0, INT64_MAX));
  l.sft = parse_sft(n.section("sft"));
  l.ppo = parse_ppo(n.section("ppo"));
  n.finish();
  check_device(n, "learner.device", l.device);
  if (l.dual_clip != 0 && l.dual_clip <= 1)
    throw config::ConfigError(n.file() + ": 'learner.dual_clip' must be 0 (off) or > 1, not " +
                              std::to_string(l.dual_clip));
  if (l.lambda_rule != "gradient" && !l.auto_lambda)
    throw config::ConfigError(n.file() + ": 'learner.lambda_rule: " + l.lambda_rule +
                              "' is how the auto lambda is measured; it needs 'learner.auto_lambda: true'");
  if (l.hindsight_pull != 1 && !l.auto_lambda)
    throw config::ConfigError(n.file() + ": 'learner.hindsight_pull' (" + std::to_string(l.hindsight_pull) +
                              ") aims the auto lambda; it needs 'learner.auto_lambda: true' (or set hindsight_lambda)");
  return l;
}

ActorConfig parse_actor(config::Node n) {
  ActorConfig a;
  a.suite = n.get_string("suite", a.suite);
  a.k = static_cast<int>(n.get_int("k", a.k, 1, 64));
  a.groups_per_version = static_cast<int>(n.get_int("groups_per_version", a.groups_per_version, 1, 1 << 20));
  a.max_steps = static_cast<int>(n.get_int("max_steps", a.max_steps, 0, 10000));
  a.relabel_every = static_cast<int>(n.get_int("relabel_every", a.relabel_every, 0, 10000));
  a.reward = n.get_enum("reward", a.reward, {"sparse", "progress"});
  a.shard_index = static_cast<int>(n.get_int("shard_index", a.shard_index, 0, 4095));
  a.shard_count = static_cast<int>(n.get_int("shard_count", a.shard_count, 1, 4096));
  a.work = n.get_enum("work", a.work, {"static", "demand"});
  a.device = n.get_string("device", a.device);
  a.seed = static_cast<uint64_t>(n.get_int("seed", static_cast<int64_t>(a.seed), 0, INT64_MAX));
  n.finish();
  check_device(n, "actor.device", a.device);
  if (a.shard_index >= a.shard_count)
    throw config::ConfigError(n.file() + ": 'actor.shard_index' (" + std::to_string(a.shard_index) +
                              ") must be below 'actor.shard_count' (" + std::to_string(a.shard_count) + ")");
  return a;
}

RelabelerConfig parse_relabeler(config::Node n) {
  RelabelerConfig r;
  r.mode = n.get_enum("mode", r.mode, {"lfh", "rephrase-only", "reward-only", "random-reward"});
  r.selection = n.get_enum("selection", r.selection, {"threshold", "all", "random"});
  r.eta = n.get_double("eta", r.eta, 0, 1.000001);
  r.fraction = n.get_double("fraction", r.fraction, 0, 1);
  r.backend = n.get_enum("backend", r.backend, {"oracle", "openai"});
  r.seed = static_cast<uint64_t>(n.get_int("seed", static_cast<int64_t>(r.seed), 0, INT64_MAX));
  r.concurrency = static_cast<int>(n.get_int("concurrency", r.concurrency, 1, 1024));
  r.queue = static_cast<int>(n.get_int("queue", r.queue, 1, 1 << 20));
  config::Node q = n.section("prompt");
  r.prompt.objects = q.get_bool("objects", r.prompt.objects);
  r.prompt.nothing = q.get_bool("nothing", r.prompt.nothing);
  r.prompt.unsure = q.get_bool("unsure", r.prompt.unsure);
  q.finish();
  config::Node o = n.section("oracle");
  r.oracle.unsure_band = o.get_double("unsure_band", r.oracle.unsure_band, 0, 1);
  r.oracle.wrong_rate = o.get_double("wrong_rate", r.oracle.wrong_rate, 0, 1);
  r.oracle.flip_rate = o.get_double("flip_rate", r.oracle.flip_rate, 0, 1);
  r.oracle.error_scale = o.get_double("error_scale", r.oracle.error_scale, 0, 1);
  o.finish();
  config::Node v = n.section("openai");
  auto& a = r.openai;
  a.base_url = v.get_string("base_url", a.base_url);
  a.model = v.get_string("model", a.model);
  a.api_key_env = v.get_string("api_key_env", a.api_key_env);
  a.temperature = v.get_double("temperature", a.temperature, 0, 2);
  a.max_tokens = static_cast<int>(v.get_int("max_tokens", a.max_tokens, 1, 1 << 20));
  a.max_reply_bytes = v.get_int("max_reply_bytes", a.max_reply_bytes, 1024, int64_t{1} << 30);
  a.timeout_s = v.get_double("timeout_s", a.timeout_s, 0.01, 3600);
  a.retries = static_cast<int>(v.get_int("retries", a.retries, 0, 100));
  a.backoff_s = v.get_double("backoff_s", a.backoff_s, 0, 600);
  a.max_frames = static_cast<int>(v.get_int("max_frames", a.max_frames, 2, 256));
  a.media = v.get_enum("media", a.media, {"images", "video"});
  a.video_fps = static_cast<int>(v.get_int("video_fps", a.video_fps, 1, 60));
  a.propose_prompt = v.get_string("propose_prompt", a.propose_prompt);
  a.score_prompt = v.get_string("score_prompt", a.score_prompt);
  a.check_words = v.get_bool("check_words", a.check_words);
  a.max_words = static_cast<int>(v.get_int("max_words", a.max_words, 1, 200));
  a.cassette = v.get_enum("cassette", a.cassette, {"off", "record", "replay"});
  a.cassette_path = v.get_string("cassette_path", a.cassette_path);
  v.finish();
  n.finish();
  if (a.cassette != "off" && a.cassette_path.empty())
    throw config::ConfigError(n.file() + ": 'relabeler.openai.cassette' is " + a.cassette +
                              " but 'relabeler.openai.cassette_path' is empty");
  // A run that names this ablation would otherwise be plain LfH under another name.
  if (!r.prompt.objects && r.backend == "oracle")
    throw config::ConfigError(n.file() + ": 'relabeler.prompt.objects: false' has no meaning for the oracle backend" +
                              " (it names goals from the task grammar, not from an object list); it ablates the" +
                              " VLM's prompt ('relabeler.backend: openai')");
  // The emulated judge's errors stand in for a VLM's; a run on the VLM that sets them would
  // believe it had added noise it never gets.
  if (r.oracle.error_scale > 0 && r.backend != "oracle")
    throw config::ConfigError(n.file() + ": 'relabeler.oracle.error_scale' emulates a VLM's judging errors on the" +
                              " oracle backend; with 'relabeler.backend: " + r.backend +
                              "' the VLM's own errors apply (leave it 0)");
  return r;
}

RobotConfig parse_robot(config::Node n) {
  RobotConfig r;
  r.backend = n.get_enum("backend", r.backend, {"sim", "franka"});
  r.task = n.get_string("task", r.task);
  r.k = static_cast<int>(n.get_int("k", r.k, 2, 64));
  r.episode_s = n.get_double("episode_s", r.episode_s, 0.1, 3600);
  r.control_hz = n.get_double("control_hz", r.control_hz, 1, 1000);
  r.reward = n.get_enum("reward", r.reward, {"web", "terminal"});
  r.page_bind = n.get_string("page_bind", r.page_bind);
  r.page_port = static_cast<int>(n.get_int("page_port", r.page_port, 0, 65535));
  r.page_token_file = n.get_string("page_token_file", r.page_token_file);
  r.view_fps = n.get_double("view_fps", r.view_fps, 0.5, 60);
  r.teleop_device = n.get_string("teleop_device", r.teleop_device);
  r.sim_speed = n.get_double("sim_speed", r.sim_speed, 0, 1000);
  r.dir = n.get_string("dir", r.dir);
  r.policy_camera = n.get_enum("policy_camera", r.policy_camera, {"third_person", "wrist"});
  r.scene_objects = n.get_string_list("scene_objects", r.scene_objects);
  r.fixtures = n.get_string_list("fixtures", r.fixtures);
  config::Node c = n.section("cameras");
  r.cameras.third_person = c.get_string("third_person", r.cameras.third_person);
  r.cameras.wrist = c.get_string("wrist", r.cameras.wrist);
  r.cameras.stale_s = c.get_double("stale_s", r.cameras.stale_s, 0.05, 60);
  c.finish();
  config::Node s = n.section("safety");
  r.safety.workspace_min = s.get_double_list("workspace_min", r.safety.workspace_min, -2, 2, 3);
  r.safety.workspace_max = s.get_double_list("workspace_max", r.safety.workspace_max, -2, 2, 3);
  r.safety.max_step_m = s.get_double("max_step_m", r.safety.max_step_m, 0.0001, 0.2);
  r.safety.joint_margin_rad = s.get_double("joint_margin_rad", r.safety.joint_margin_rad, 0, 0.5);
  r.safety.watchdog_s = s.get_double("watchdog_s", r.safety.watchdog_s, 0.01, 10);
  s.finish();
  config::Node f = n.section("franka");
  r.franka.host = f.get_string("host", r.franka.host);
  r.franka.base_to_table = f.get_double_list("base_to_table", r.franka.base_to_table, -3, 3, 3);
  f.finish();
  n.finish();
  for (int k = 0; k < 3; ++k)
    if (!(r.safety.workspace_min[k] < r.safety.workspace_max[k]))
      throw config::ConfigError(n.file() +
                                ": 'robot.safety.workspace_min' must be below 'robot.safety.workspace_max' "
                                "on every axis (axis " +
                                std::to_string(k) + ": " + std::to_string(r.safety.workspace_min[k]) + " against " +
                                std::to_string(r.safety.workspace_max[k]) + ")");
  if (r.backend == "sim" && r.control_hz != 10)
    throw config::ConfigError(n.file() + ": 'robot.control_hz' is " + std::to_string(r.control_hz) +
                              ": the sim backend's controller (and the policy trained on it) runs at 10 Hz");
  if (r.backend == "franka" && r.scene_objects.empty())
    throw config::ConfigError(n.file() +
                              ": 'robot.scene_objects' is empty: the franka backend needs the lab scene's "
                              "objects (the task grammar's words; the relabeler's object list)");
  return r;
}

Config parse(config::Node root) {
  Config c;
  c.source = root.file();
  c.experiment = root.get_string("experiment", c.experiment);
  try {
    check_experiment_id(c.experiment);
  } catch (const Error& e) {
    throw config::ConfigError(root.file() + ": 'experiment': " + e.what());
  }
  c.transport = parse_transport(root.section("transport"));
  c.logging = parse_logging(root.section("logging"));
  c.policy = parse_policy(root.section("policy"));
  c.learner = parse_learner(root.section("learner"));
  c.actor = parse_actor(root.section("actor"));
  c.relabeler = parse_relabeler(root.section("relabeler"));
  c.robot = parse_robot(root.section("robot"));
  root.finish();
  if (c.relabeler.openai.max_words > c.policy.max_words)
    throw config::ConfigError(root.file() + ": 'relabeler.openai.max_words' (" +
                              std::to_string(c.relabeler.openai.max_words) + ") is above 'policy.max_words' (" +
                              std::to_string(c.policy.max_words) +
                              "): the learner could not train on a relabel that long");
  return c;
}

}  // namespace

bool uses_hindsight(const LearnerConfig& c) { return c.algorithm == "lfh" || c.algorithm == "lfh-ppo"; }
bool uses_critic(const LearnerConfig& c) { return c.algorithm == "ppo" || c.algorithm == "lfh-ppo"; }

Config load_config(const std::string& path, const std::vector<std::string>& sets) {
  config::Node root = config::Node::load_file(path);
  for (const auto& s : sets) root.set(s);
  return parse(root);
}

Config load_config(const std::string& path, const std::vector<Assignment>& sets) {
  config::Node root = config::Node::load_file(path);
  for (const auto& s : sets) root.set(s.text, s.origin);
  return parse(root);
}

Config parse_config(const std::string& text, const std::string& name, const std::vector<std::string>& sets) {
  config::Node root = config::Node::parse(text, name);
  for (const auto& s : sets) root.set(s);
  return parse(root);
}

namespace {

// The shortest text that reads back as the same double (0.0003, not 0.00029999999999999997),
// plain decimals while they stay short.
std::string shortest(double v) {
  char buf[400];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  if (r.ec != std::errc() || r.ptr - buf > 12) r = std::to_chars(buf, buf + sizeof buf, v);  // 1e-08, not 0.00000001
  return std::string(buf, r.ptr);
}

// One YAML mapping being written: key, value pairs in the order parse() reads them.
class Out {
 public:
  explicit Out(YAML::Emitter& e) : e_(e) { e_ << YAML::BeginMap; }
  ~Out() { e_ << YAML::EndMap; }
  template <class T>
  Out& operator()(const char* key, const T& v) {
    e_ << YAML::Key << key << YAML::Value << v;
    return *this;
  }
  Out& operator()(const char* key, double v) {
    e_ << YAML::Key << key << YAML::Value << shortest(v);
    return *this;
  }
  Out& list(const char* key, const auto& v) {
    e_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& x : v) {
      if constexpr (std::is_same_v<std::decay_t<decltype(x)>, double>)
        e_ << shortest(x);
      else
        e_ << x;
    }
    e_ << YAML::EndSeq;
    return *this;
  }
  YAML::Emitter& key(const char* k) { return e_ << YAML::Key << k << YAML::Value; }

 private:
  YAML::Emitter& e_;
};

void dump(YAML::Emitter& e, const TransportConfig& t) {
  Out o(e);
  o("domain_id", t.domain_id)("cyclone_config", t.cyclone_config)("interface", t.interface)
      .list("peers", t.peers)
      .list("hosts", t.hosts)("max_participant_index", t.max_participant_index)("max_message_size", t.max_message_size)(
          "fragment_size", t.fragment_size)("whc_high", t.whc_high)("socket_receive_buffer", t.socket_receive_buffer);
  const SecurityConfig& s = t.security;
  Out{o.key("security")}("pki", s.pki)("identity", s.identity)("identity_ca", s.identity_ca)(
      "certificate", s.certificate)("private_key", s.private_key)("permissions_ca", s.permissions_ca)(
      "governance", s.governance)("permissions", s.permissions);
}

void dump(YAML::Emitter& e, const PolicyConfig& p) {
  Out{e}("image_size", p.image_size)
      .list("stem_channels", p.stem_channels)("film_blocks", p.film_blocks)("word_dim", p.word_dim)(
          "lang_dim", p.lang_dim)("hidden", p.hidden)("max_words", p.max_words)("encoder", p.encoder)(
          "log_std", p.log_std)("log_std_min", p.log_std_min)("learn_log_std", p.learn_log_std);
}

void dump(YAML::Emitter& e, const LearnerConfig& l) {
  Out o(e);
  o("algorithm", l.algorithm)("groups_per_step", l.groups_per_step)("max_version_lag", l.max_version_lag)(
      "hindsight_timeout_s", l.hindsight_timeout_s)("epochs", l.epochs)("micro_batch", l.micro_batch)(
      "global_batch", l.global_batch)("lr", l.lr)("adam_beta1", l.adam_beta1)("adam_beta2", l.adam_beta2)(
      "adam_eps", l.adam_eps)("weight_decay", l.weight_decay)("grad_clip", l.grad_clip)("clip_low", l.clip_low)(
      "clip_high", l.clip_high)("dual_clip", l.dual_clip)("log_ratio_limit", l.log_ratio_limit)("kl_beta", l.kl_beta)(
      "hindsight_lambda", l.hindsight_lambda)("hindsight_cap", l.hindsight_cap)("auto_cap", l.auto_cap)(
      "auto_lambda", l.auto_lambda)("lambda_rule", l.lambda_rule)("hindsight_pull", l.hindsight_pull)(
      "hindsight_fade", l.hindsight_fade)("auto_cap_steps", l.auto_cap_steps)("auto_cap_quantile", l.auto_cap_quantile)(
      "hindsight_ratio", l.hindsight_ratio)("hindsight_weight_cap", l.hindsight_weight_cap)(
      "kl_hindsight", l.kl_hindsight)("exploration_std", l.exploration_std)("device", l.device)("steps", l.steps)(
      "checkpoint_every", l.checkpoint_every)("keep_checkpoints", l.keep_checkpoints)("seed", l.seed);
  Out{o.key("sft")}("epochs", l.sft.epochs)("batch", l.sft.batch)("lr", l.sft.lr)("val_fraction", l.sft.val_fraction)(
      "augment_shift", l.sft.augment_shift);
  Out{o.key("ppo")}("gamma", l.ppo.gamma)("gae_lambda", l.ppo.gae_lambda)("value_coef", l.ppo.value_coef);
}

void dump(YAML::Emitter& e, const ActorConfig& a) {
  Out{e}("suite", a.suite)("k", a.k)("groups_per_version", a.groups_per_version)("max_steps", a.max_steps)(
      "relabel_every", a.relabel_every)("reward", a.reward)("shard_index", a.shard_index)("shard_count", a.shard_count)(
      "work", a.work)("device", a.device)("seed", a.seed);
}

void dump(YAML::Emitter& e, const RelabelerConfig& r) {
  Out o(e);
  o("mode", r.mode)("selection", r.selection)("eta", r.eta)("fraction", r.fraction)("backend", r.backend)(
      "seed", r.seed)("concurrency", r.concurrency)("queue", r.queue);
  Out{o.key("prompt")}("objects", r.prompt.objects)("nothing", r.prompt.nothing)("unsure", r.prompt.unsure);
  Out{o.key("oracle")}("unsure_band", r.oracle.unsure_band)("wrong_rate", r.oracle.wrong_rate)(
      "flip_rate", r.oracle.flip_rate)("error_scale", r.oracle.error_scale);
  const auto& a = r.openai;
  Out{o.key("openai")}("base_url", a.base_url)("model", a.model)("api_key_env", a.api_key_env)(
      "temperature", a.temperature)("max_tokens", a.max_tokens)("max_reply_bytes", a.max_reply_bytes)(
      "timeout_s", a.timeout_s)("retries", a.retries)("backoff_s", a.backoff_s)("max_frames", a.max_frames)(
      "media", a.media)("video_fps", a.video_fps)("propose_prompt", a.propose_prompt)("score_prompt", a.score_prompt)(
      "check_words", a.check_words)("max_words", a.max_words)("cassette", a.cassette)("cassette_path", a.cassette_path);
}

void dump(YAML::Emitter& e, const RobotConfig& r) {
  Out o(e);
  o("backend", r.backend)("task", r.task)("k", r.k)("episode_s", r.episode_s)("control_hz", r.control_hz)(
      "reward", r.reward)("page_bind", r.page_bind)("page_port", r.page_port)("page_token_file", r.page_token_file)(
      "view_fps", r.view_fps)("teleop_device", r.teleop_device)("sim_speed", r.sim_speed)("dir", r.dir)("policy_camera",
                                                                                                        r.policy_camera)
      .list("scene_objects", r.scene_objects)
      .list("fixtures", r.fixtures);
  Out{o.key("cameras")}("third_person", r.cameras.third_person)("wrist", r.cameras.wrist)("stale_s", r.cameras.stale_s);
  Out{o.key("safety")}
      .list("workspace_min", r.safety.workspace_min)
      .list("workspace_max", r.safety.workspace_max)("max_step_m", r.safety.max_step_m)(
          "joint_margin_rad", r.safety.joint_margin_rad)("watchdog_s", r.safety.watchdog_s);
  Out{o.key("franka")}("host", r.franka.host).list("base_to_table", r.franka.base_to_table);
}

}  // namespace

std::string dump_config(const Config& c) {
  YAML::Emitter e;
  {
    Out o(e);
    o("experiment", c.experiment);
    dump(o.key("transport"), c.transport);
    Out{o.key("logging")}("level", c.logging.level)("dir", c.logging.dir);
    dump(o.key("policy"), c.policy);
    dump(o.key("learner"), c.learner);
    dump(o.key("actor"), c.actor);
    dump(o.key("relabeler"), c.relabeler);
    dump(o.key("robot"), c.robot);
  }
  return std::string(e.c_str()) + "\n";
}

std::string config_value(const Config& c, const std::string& key) {
  YAML::Node cur = YAML::Load(dump_config(c));
  std::string walked;
  for (size_t start = 0;;) {
    const size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot - start);
    walked += (walked.empty() ? "" : ".") + part;
    if (!cur.IsMap() || !cur[part].IsDefined()) throw config::ConfigError("config: no setting '" + walked + "'");
    YAML::Node next;
    next.reset(cur[part]);
    cur.reset(next);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (cur.IsScalar()) return cur.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << cur;
  return e.c_str();
}

void check_experiment_id(const std::string& id) {
  if (id.empty() || id.size() > 100) throw Error("experiment id must be 1 to 100 characters long");
  for (char ch : id) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                    ch == '-' || ch == '.';
    if (!ok) throw Error("experiment id '" + id + "' may only hold letters, digits, '_', '-' and '.'");
  }
}

std::string security_identity_for(const std::string& role) {
  return role == "learner" || role == "actor" || role == "relabeler" ? role : "observer";
}

std::vector<std::pair<std::string, std::string>> actor_shared_settings(const Config& c, bool robot) {
  // What makes a group the run's: its size, the suite it was drawn from, the reward it was
  // judged by, the frames the policy saw. (An episode-length cap is a rollout budget an actor may
  // set for itself.)
  const std::vector<std::string> keys =
      robot ? std::vector<std::string>{"robot.k", "actor.suite", "policy.image_size"}
            : std::vector<std::string>{"actor.k", "actor.suite", "actor.reward", "policy.image_size"};
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& k : keys) out.emplace_back(k, config_value(c, k));
  return out;
}

}  // namespace lfh
