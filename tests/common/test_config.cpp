// The experiment config: defaults, and an error naming file, line and key for each bad input.
#include <catch2/catch.hpp>

#include <fstream>

#include "common/config.hpp"
#include "common/config_check.hpp"
#include "common/config_node.hpp"
#include "common/dds.hpp"
#include "tests/support/process.hpp"

using namespace lfh;
using Catch::Contains;

TEST_CASE("an empty config gives the defaults", "[config]") {
  const Config c = parse_config("", "empty.yaml");
  CHECK(c.experiment == "default");
  CHECK(c.transport.domain_id == 0);
  CHECK(c.transport.peers == std::vector<std::string>{"127.0.0.1"});
  CHECK(c.logging.level == "info");
}

TEST_CASE("a full config is read field by field", "[config]") {
  const Config c = parse_config(R"(
experiment: exp-1.lfh
transport:
  domain_id: 17
  interface: lo
  peers: [127.0.0.1, 127.0.0.2]
  max_participant_index: 20
logging:
  level: debug
  dir: /tmp/logs
)",
                                "full.yaml");
  CHECK(c.experiment == "exp-1.lfh");
  CHECK(c.transport.domain_id == 17);
  CHECK(c.transport.interface == "lo");
  CHECK(c.transport.peers == std::vector<std::string>{"127.0.0.1", "127.0.0.2"});
  CHECK(c.transport.max_participant_index == 20);
  CHECK(c.logging.level == "debug");
  CHECK(c.logging.dir == "/tmp/logs");
}

TEST_CASE("an unknown key names the file, the line, the key and the known keys", "[config]") {
  CHECK_THROWS_WITH(parse_config("experiment: a\ntransport:\n  domain_idd: 3\n", "my.yaml"),
                    Contains("my.yaml:3:3") && Contains("unknown key 'transport.domain_idd'") && Contains("domain_id"));
  CHECK_THROWS_WITH(parse_config("experimnt: a\n", "my.yaml"),
                    Contains("my.yaml:1:1") && Contains("unknown key 'experimnt' at the top level"));
}

TEST_CASE("a wrong type names what was expected", "[config]") {
  CHECK_THROWS_WITH(parse_config("transport:\n  domain_id: seven\n", "t.yaml"),
                    Contains("t.yaml:2:14") && Contains("'transport.domain_id'") &&
                        Contains("expected an integer in [0, 230]") && Contains("got 'seven'"));
  CHECK_THROWS_WITH(parse_config("transport:\n  peers: 127.0.0.1\n", "t.yaml"),
                    Contains("'transport.peers'") && Contains("a list of strings"));
  CHECK_THROWS_WITH(parse_config("transport: 3\n", "t.yaml"), Contains("'transport'") && Contains("a mapping"));
  CHECK_THROWS_WITH(parse_config("logging:\n  level: loud\n", "t.yaml"),
                    Contains("'logging.level'") && Contains("one of trace, debug, info, warn, error"));
}

TEST_CASE("an out-of-range value is refused", "[config]") {
  CHECK_THROWS_WITH(parse_config("transport:\n  domain_id: 231\n", "r.yaml"),
                    Contains("r.yaml:2:14") && Contains("got '231'"));
  CHECK_THROWS_WITH(parse_config("transport:\n  max_message_size: 70000\n", "r.yaml"),
                    Contains("'transport.max_message_size'"));
  CHECK_THROWS_WITH(parse_config("transport:\n  fragment_size: 64000\n  max_message_size: 50000\n", "r.yaml"),
                    Contains("'transport.fragment_size'") && Contains("below"));
}

TEST_CASE("bad YAML and bad experiment ids are refused", "[config]") {
  CHECK_THROWS_WITH(parse_config("transport: [1, 2\n", "y.yaml"), Contains("y.yaml:") && Contains("YAML syntax error"));
  CHECK_THROWS_WITH(parse_config("- a\n- b\n", "y.yaml"), Contains("top level must be a mapping"));
  CHECK_THROWS_WITH(parse_config("experiment: 'has space'\n", "y.yaml"),
                    Contains("'experiment'") && Contains("letters, digits"));
  CHECK_THROWS_WITH(load_config("/nonexistent/x.yaml"), Contains("/nonexistent/x.yaml: cannot open"));
}

TEST_CASE("config files load from disk", "[config]") {
  const std::string path = test::scratch_dir() + "/exp.yaml";
  std::ofstream(path) << "experiment: disk\ntransport:\n  domain_id: 9\n";
  const Config c = load_config(path);
  CHECK(c.experiment == "disk");
  CHECK(c.transport.domain_id == 9);
  CHECK(c.source == path);
}

TEST_CASE("the built-in Cyclone config carries the transport settings", "[config]") {
  TransportConfig t;
  t.peers = {"127.0.0.1", "10.0.0.2"};
  t.max_participant_index = 33;
  const std::string xml = cyclone_xml(t);
  CHECK_THAT(xml, Contains("<NetworkInterface address=\"127.0.0.1\"/>") && Contains("<Peer address=\"10.0.0.2\"/>") &&
                      Contains("<AllowMulticast>false</AllowMulticast>") &&
                      Contains("<MaxAutoParticipantIndex>33</MaxAutoParticipantIndex>") &&
                      Contains("<MaxMessageSize>65500B</MaxMessageSize>"));
  t.interface = "eth0";
  CHECK_THAT(cyclone_xml(t), Contains("<NetworkInterface name=\"eth0\"/>"));
}

TEST_CASE("a missing Cyclone config file is a clear error", "[config]") {
  TransportConfig t;
  t.domain_id = 90;
  t.cyclone_config = "/nonexistent/cyclone.xml";
  CHECK_THROWS_WITH(Domain(t), Contains("transport.cyclone_config") && Contains("/nonexistent/cyclone.xml"));
}

TEST_CASE("the configs shipped in launch_scripts/configs load", "[config]") {
  const std::string dir = std::string(LFH_SOURCE_DIR) + "/launch_scripts/configs/";
  const Config local = load_config(dir + "local.yaml");
  CHECK(local.experiment == "local");
  CHECK(local.transport.interface == "127.0.0.1");
  CHECK(local.actor.suite == "heldout_compose_hard");  // the main job's setting: the paper's step and budget
  CHECK(local.learner.groups_per_step == 8);
  CHECK(local.actor.groups_per_version == local.learner.groups_per_step);
  CHECK(local.learner.steps == 40);
  const Config cluster = load_config(dir + "cluster.example.yaml");
  CHECK(cluster.transport.peers.size() == 3);
  CHECK(cluster.transport.domain_id == 7);
  CHECK(cluster.transport.interface == "auto");
  CHECK(cluster.actor.work == "demand");  // any number of actors fills B
  const Config compose = load_config(dir + "compose.yaml");
  CHECK(compose.learner.groups_per_step == 8);
  CHECK(compose.actor.groups_per_version == compose.learner.groups_per_step);
  CHECK(compose.actor.suite == "heldout_compose");
  CHECK(load_config(dir + "pretrain.yaml").learner.sft.epochs == 20);
}

TEST_CASE("the policy, learner and actor sections are read and checked", "[config]") {
  const Config c = parse_config(R"(
policy:
  image_size: 32
  stem_channels: [8, 16]
  log_std: -1.0
learner:
  algorithm: grpo
  groups_per_step: 2
  hindsight_cap: 0.5
  sft: {epochs: 3}
actor:
  k: 4
  suite: heldout_task
)",
                                "roles.yaml");
  CHECK(c.policy.image_size == 32);
  CHECK(c.policy.stem_channels == std::vector<int64_t>{8, 16});
  CHECK(c.learner.algorithm == "grpo");
  CHECK(c.learner.groups_per_step == 2);
  CHECK(c.learner.hindsight_cap == 0.5);
  CHECK(c.learner.sft.epochs == 3);
  CHECK(c.learner.epochs == 2);  // default
  CHECK(c.actor.k == 4);
  CHECK(c.actor.suite == "heldout_task");
  CHECK_THROWS_WITH(parse_config("learner:\n  algorithm: trpo\n", "bad.yaml"), Contains("learner.algorithm"));
  CHECK_THROWS_WITH(parse_config("learner:\n  dual_clip: 0.5\n", "bad.yaml"), Contains("dual_clip"));
  CHECK_THROWS_WITH(parse_config("policy:\n  image_size: 30\n", "bad.yaml"), Contains("multiple of 8"));
  CHECK_THROWS_WITH(parse_config("policy:\n  stem_channels: [8, x]\n", "bad.yaml"), Contains("policy.stem_channels"));
  CHECK_THROWS_WITH(parse_config("policy:\n  log_std: -4\n", "bad.yaml"), Contains("log_std_min"));
  CHECK_THROWS_WITH(parse_config("learner:\n  sft: {epoch: 3}\n", "bad.yaml"), Contains("learner.sft.epoch"));
  CHECK(parse_config("learner:\n  sft: {augment_shift: 2}\n", "ok.yaml").learner.sft.augment_shift == 2);
  CHECK_THROWS_WITH(parse_config("learner:\n  sft: {augment_shift: 40}\n", "bad.yaml"),
                    Contains("bad.yaml") && Contains("augment_shift"));
}

TEST_CASE("--set assignments apply on top of the file and are validated like it", "[config][set]") {
  const std::string file = "learner:\n  steps: 30\n  lr: 0.001\nactor:\n  suite: train\n";
  const Config c = parse_config(file, "base.yaml",
                                {"learner.steps=7", "transport.peers=[127.0.0.2, 127.0.0.3]",
                                 "relabeler.oracle.unsure_band=0.1", "actor.suite=heldout_push", "policy.encoder=bag"});
  CHECK(c.learner.steps == 7);
  CHECK(c.learner.lr == 0.001);  // untouched
  CHECK(c.transport.peers == std::vector<std::string>{"127.0.0.2", "127.0.0.3"});
  CHECK(c.relabeler.oracle.unsure_band == 0.1);  // a section the file does not have
  CHECK(c.actor.suite == "heldout_push");
  CHECK(c.policy.encoder == "bag");
  // The later of two assignments to one key wins.
  CHECK(parse_config(file, "base.yaml", {"learner.steps=7", "learner.steps=9"}).learner.steps == 9);

  // Errors about a set key name the --set, not the file.
  CHECK_THROWS_WITH(parse_config(file, "base.yaml", {"learner.steps=many"}),
                    Contains("--set learner.steps=many") && Contains("'learner.steps'") && Contains("an integer"));
  CHECK_THROWS_WITH(parse_config(file, "base.yaml", {"learner.stepz=3"}),
                    Contains("--set learner.stepz=3") && Contains("unknown key 'learner.stepz'"));
  CHECK_THROWS_WITH(parse_config(file, "base.yaml", {"learner.sft={epoch: 3}"}),
                    Contains("--set learner.sft={epoch: 3}") && Contains("learner.sft.epoch"));
  CHECK_THROWS_WITH(parse_config(file, "base.yaml", {"learner.lr=2"}),
                    Contains("--set learner.lr=2") && Contains("[0, 1]"));
  // An error elsewhere still names the file and line.
  CHECK_THROWS_WITH(parse_config("learner:\n  steps: x\n", "base.yaml", {"learner.lr=0.1"}),
                    Contains("base.yaml:2:") && !Contains("--set"));
  // Malformed assignments.
  CHECK_THROWS_WITH(parse_config(file, "base.yaml", {"learner.steps"}), Contains("expected key.path=value"));
  CHECK_THROWS_WITH(parse_config(file, "base.yaml", {"learner..steps=1"}), Contains("empty key part"));
  CHECK_THROWS_WITH(parse_config(file, "base.yaml", {"=1"}), Contains("expected key.path=value"));
  CHECK_THROWS_WITH(parse_config(file, "base.yaml", {"learner.steps.x=1"}),
                    Contains("'learner.steps' is not a mapping") && Contains("base.yaml"));
  CHECK_THROWS_WITH(parse_config(file, "base.yaml", {"transport.peers=[a, b"}), Contains("not YAML"));
}

TEST_CASE("dump_config writes every setting and reads back to the same config", "[config][set]") {
  const Config c =
      parse_config("learner:\n  lr: 0.0003\n  hindsight_cap: 1.0e9\n", "d.yaml",
                   {"transport.peers=[127.0.0.2, 127.0.0.3]", "relabeler.eta=0.5", "policy.stem_channels=[8, 16]"});
  const std::string text = dump_config(c);
  CHECK(text.find("lr: 0.0003") != std::string::npos);  // shortest round-trip text, not 0.00029999…
  const Config back = parse_config(text, "dump.yaml");
  CHECK(dump_config(back) == text);
  CHECK(back.learner.lr == c.learner.lr);
  CHECK(back.learner.hindsight_cap == 1e9);
  CHECK(back.transport.peers == c.transport.peers);
  CHECK(back.policy.stem_channels == c.policy.stem_channels);
  CHECK(back.relabeler.eta == 0.5);
  // A default that no file mentions is in the dump too.
  CHECK(config_value(c, "learner.epochs") == "2");
  CHECK(config_value(c, "relabeler.eta") == "0.5");
  CHECK(config_value(c, "transport.peers") == "[127.0.0.2, 127.0.0.3]");
  CHECK(config_value(c, "learner.sft.epochs") == std::to_string(SftConfig{}.epochs));
  CHECK_THROWS_WITH(config_value(c, "learner.stepz"), Contains("no setting 'learner.stepz'"));
  CHECK_THROWS_WITH(config_value(c, "learner.steps.x"), Contains("no setting 'learner.steps.x'"));
}

TEST_CASE("a relabel may not be longer than the policy's instructions", "[config]") {
  CHECK(parse_config("", "d.yaml").relabeler.openai.max_words <= parse_config("", "d.yaml").policy.max_words);
  CHECK_THROWS_WITH(
      parse_config("relabeler: {openai: {max_words: 20}}\n", "w.yaml"),
      Contains("w.yaml") && Contains("'relabeler.openai.max_words' (20)") && Contains("'policy.max_words' (12)"));
  CHECK(parse_config("policy: {max_words: 20}\nrelabeler: {openai: {max_words: 20}}\n", "w.yaml")
            .relabeler.openai.max_words == 20);
}

TEST_CASE("the object-list ablation is refused with the oracle, which has no object list", "[config]") {
  CHECK_THROWS_WITH(parse_config("relabeler: {prompt: {objects: false}}\n", "o.yaml"),
                    Contains("o.yaml") && Contains("'relabeler.prompt.objects: false'") && Contains("oracle"));
  CHECK_FALSE(
      parse_config("relabeler: {backend: openai, prompt: {objects: false}}\n", "o.yaml").relabeler.prompt.objects);
  CHECK_FALSE(parse_config("relabeler: {prompt: {nothing: false, unsure: false}}\n", "o.yaml").relabeler.prompt.unsure);
}

TEST_CASE("the emulated judge's errors belong to the oracle: refused on the VLM backend, range-checked", "[config]") {
  CHECK(parse_config("relabeler: {oracle: {error_scale: 0.005}}\n", "j.yaml").relabeler.oracle.error_scale == 0.005);
  CHECK_THROWS_WITH(parse_config("relabeler: {backend: openai, oracle: {error_scale: 0.005}}\n", "j.yaml"),
                    Contains("j.yaml") && Contains("'relabeler.oracle.error_scale'") && Contains("openai"));
  CHECK_THROWS_WITH(parse_config("relabeler: {oracle: {error_scale: -0.01}}\n", "j.yaml"), Contains("error_scale"));
}

TEST_CASE("a key given twice, an empty file and a directory are refused by name", "[config]") {
  CHECK_THROWS_WITH(parse_config("learner:\n  steps: 3\n  steps: 4\n", "dup.yaml"),
                    Contains("dup.yaml:3:") && Contains("'learner.steps' is given twice (first at line 2)"));
  CHECK_THROWS_WITH(parse_config("experiment: a\nexperiment: b\n", "dup.yaml"),
                    Contains("'experiment' is given twice"));
  const std::string dir = test::scratch_dir();
  CHECK_THROWS_WITH(load_config(dir), Contains(dir) && Contains("is a directory"));
  std::ofstream(dir + "/empty.yaml") << "  \n\n";
  CHECK_THROWS_WITH(load_config(dir + "/empty.yaml"), Contains("empty.yaml: the config file is empty"));
  CHECK(parse_config("", "<defaults>").experiment == "default");  // no file: the defaults, on purpose
}

TEST_CASE("transport.hosts: the peers by default, and interface auto from the route to the first host",
          "[config][transport]") {
  const Config c = parse_config("transport:\n  hosts: [10.0.0.1, 10.0.0.2]\n  interface: auto\n", "h.yaml");
  CHECK(c.transport.peers == std::vector<std::string>{"10.0.0.1", "10.0.0.2"});
  CHECK(c.transport.interface == "auto");  // resolved per host when the process joins the domain
  // Explicit peers that leave a host out would never find it: refused (peers may add to them).
  CHECK_THROWS_WITH(parse_config("transport:\n  hosts: [10.0.0.1]\n  peers: [10.0.0.9]\n  interface: auto\n", "h.yaml"),
                    Catch::Contains("leaves out '10.0.0.1'"));
  const Config own =
      parse_config("transport:\n  hosts: [10.0.0.1]\n  peers: [10.0.0.1, 10.0.0.9]\n  interface: auto\n", "h.yaml");
  CHECK(own.transport.peers == std::vector<std::string>{"10.0.0.1", "10.0.0.9"});
  CHECK_THROWS_WITH(parse_config("transport:\n  interface: auto\n", "a.yaml"),
                    Catch::Contains("a.yaml") && Catch::Contains("transport.hosts"));
  // The dump reads back to the same settings (what a run folder's config.yaml holds).
  CHECK(parse_config(dump_config(c), "d").transport.hosts == c.transport.hosts);

  CHECK(route_source("127.0.0.1") == "127.0.0.1");  // on the first host itself: its own address
  CHECK(route_source("127.0.0.2").rfind("127.", 0) == 0);
  CHECK_THROWS_WITH(route_source("no-such-host.invalid"), Catch::Contains("no-such-host.invalid"));
  Config loop = parse_config("transport:\n  domain_id: 77\n  hosts: [127.0.0.1]\n  interface: auto\n", "l.yaml");
  CHECK_NOTHROW(Domain(loop.transport));  // Cyclone takes the resolved address
}

TEST_CASE("an actor shard must be one of its count", "[config]") {
  CHECK_THROWS_WITH(parse_config("actor:\n  shard_index: 2\n  shard_count: 2\n", "s.yaml"),
                    Catch::Contains("s.yaml") && Catch::Contains("shard_index") && Catch::Contains("shard_count"));
  CHECK(parse_config("actor:\n  shard_index: 1\n  shard_count: 2\n", "s.yaml").actor.shard_index == 1);
}

TEST_CASE("learner.device, actor.device and actor.work take only what they name", "[config]") {
  CHECK(parse_config("", "d.yaml").learner.device == "cpu");
  CHECK(parse_config("learner:\n  device: cuda:1\n", "d.yaml").learner.device == "cuda:1");
  CHECK(parse_config("learner:\n  device: cuda\n", "d.yaml").learner.device == "cuda");
  CHECK_THROWS_WITH(parse_config("learner:\n  device: gpu0\n", "d.yaml"),
                    Catch::Contains("d.yaml") && Catch::Contains("learner.device") && Catch::Contains("gpu0"));
  CHECK(parse_config("", "d.yaml").actor.device == "cpu");
  CHECK(parse_config("actor:\n  device: cuda:0\n", "d.yaml").actor.device == "cuda:0");
  CHECK_THROWS_WITH(parse_config("actor:\n  device: cuda:x\n", "d.yaml"),
                    Catch::Contains("d.yaml") && Catch::Contains("actor.device") && Catch::Contains("cuda:x"));
  CHECK(parse_config("", "w.yaml").actor.work == "static");
  CHECK(parse_config("actor:\n  work: demand\n", "w.yaml").actor.work == "demand");
  CHECK_THROWS_WITH(parse_config("actor:\n  work: greedy\n", "w.yaml"),
                    Catch::Contains("w.yaml") && Catch::Contains("work") && Catch::Contains("greedy"));
}

TEST_CASE("transport.security: the pki folder or every file, a missing file named at start", "[config]") {
  CHECK_FALSE(parse_config("", "s.yaml").transport.security.enabled());
  const Config c = parse_config("transport:\n  security: {pki: /nowhere/pki}\n", "s.yaml");
  CHECK(c.transport.security.enabled());
  CHECK(c.transport.security.identity.empty());  // the process's role decides, at start
  CHECK(security_identity_for("actor") == "actor");
  CHECK(security_identity_for("record") == "observer");
  CHECK_THROWS_WITH(
      parse_config("transport:\n  security: {certificate: a.pem}\n", "s.yaml"),
      Contains("s.yaml") && Contains("transport.security.identity_ca") && Contains("transport.security.pki"));
  CHECK_THROWS_WITH(parse_config("transport:\n  security: {pki: p, identity: ../actor}\n", "s.yaml"),
                    Contains("transport.security.identity") && Contains("../actor"));
  CHECK_THROWS_WITH(parse_config("transport:\n  security: {pki: p, keyfile: k}\n", "s.yaml"), Contains("keyfile"));
  CHECK_THROWS_WITH(parse_config("transport:\n  security: {governance: g.p7s}\n", "s.yaml"),
                    Contains("transport.security.governance") && Contains("security is off"));
  TransportConfig t = c.transport;
  t.domain_id = 91;
  t.security.identity = "actor";
  CHECK_THROWS_WITH(Domain(t), Contains("transport.security.identity_ca") && Contains("/nowhere/pki/identity_ca.pem") &&
                                   Contains("make_pki.sh"));
}

TEST_CASE("what a process refuses at start is refused by the config check, naming the key", "[config][check]") {
  using Catch::Contains;
  const std::string dir = test::scratch_dir();
  // A file of comments only, an empty section: not the defaults without a word.
  std::ofstream(dir + "/comments.yaml") << "# learner: {steps: 40}\n# nothing else\n";
  CHECK_THROWS_WITH(load_config(dir + "/comments.yaml"), Contains("comments.yaml") && Contains("holds no settings"));
  CHECK_THROWS_WITH(parse_config("policy: ~\n", "p.yaml"), Contains("p.yaml:1") && Contains("'policy' is empty"));
  // A --set of an unknown section names the --set, not the file.
  CHECK_THROWS_WITH(parse_config("", "f.yaml", {"nosuch.key=1"}),
                    Contains("--set nosuch.key=1") && Contains("unknown key 'nosuch'"));
  const auto refused = [](const std::vector<std::string>& sets, const std::string& role) {
    try {
      check_for_role(parse_config("experiment: x\n", "c.yaml", sets), role);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(refused({}, "learner").empty());
  CHECK(refused({}, "actor").empty());
  CHECK(refused({}, "relabeler").empty());
  CHECK_THAT(refused({"learner.micro_batch=2048"}, "learner"),
             Contains("c.yaml") && Contains("'learner.micro_batch' (2048) is above 'learner.global_batch' (1024)"));
  CHECK_THAT(refused({"actor.k=1"}, "learner"), Contains("'actor.k' is 1"));
  CHECK(refused({"actor.k=1"}, "actor").empty());  // --demos and --eval roll K = 1
  CHECK_THAT(refused({"actor.suite=nosuch"}, "actor"), Contains("'actor.suite' is 'nosuch'"));
  CHECK_THAT(refused({"relabeler.backend=openai", "relabeler.openai.base_url=localhost:8000"}, "relabeler"),
             Contains("'relabeler.openai.base_url' is 'localhost:8000': expected http(s)://host"));
  CHECK(
      refused({"relabeler.backend=openai", "relabeler.openai.base_url=http://127.0.0.1:8000/v1"}, "relabeler").empty());
  CHECK_THAT(refused({"relabeler.backend=openai", "relabeler.openai.cassette=replay",
                      "relabeler.openai.cassette_path=" + dir + "/none.jsonl"},
                     "relabeler"),
             Contains("'relabeler.openai.cassette_path'") && Contains("does not exist"));
  CHECK_THAT(refused({"transport.cyclone_config=" + dir + "/none.xml"}, "actor"),
             Contains("'transport.cyclone_config'") && Contains("does not exist"));
  CHECK_THAT(refused({"transport.security.pki=" + dir + "/nopki"}, "learner"),
             Contains("transport.security.identity_ca") && Contains("identity 'learner'"));
  CHECK_THAT(refused({"transport.hosts=[no-such-host.invalid]", "transport.interface=auto"}, "actor"),
             Contains("'transport.peers' names 'no-such-host.invalid', which does not resolve"));
  CHECK_THAT(refused({"transport.peers=[127.0.0.1, no-such-host.invalid]", "transport.interface=localhost"}, "actor"),
             Contains("names 'no-such-host.invalid', which does not resolve"));
  CHECK_THAT(refused({"robot.backend=franka", "robot.scene_objects=[red cube]", "robot.cameras.wrist=sim"}, "robot"),
             Contains("'robot.cameras.third_person' is 'sim'"));
  CHECK_THAT(refused({"robot.page_token_file=" + dir + "/none"}, "robot"), Contains("'robot.page_token_file'"));
}

TEST_CASE("a multi-host transport that could not hear itself is refused, naming the keys", "[config][transport]") {
  using Catch::Contains;
  // The shipped configs' loopback peers with the hosts a Slurm job sets: deaf, and said so.
  CHECK_THROWS_WITH(parse_config("transport: {peers: [127.0.0.1]}", "c.yaml",
                                 {"transport.hosts=[10.0.0.11,10.0.0.12]", "transport.interface=auto"}),
                    Contains("'transport.peers' leaves out '10.0.0.11' of 'transport.hosts'"));
  // Without peers they default to the hosts: taken.
  const Config ok =
      parse_config("experiment: x\n", "c.yaml", {"transport.hosts=[10.0.0.11,10.0.0.12]", "transport.interface=auto"});
  CHECK(ok.transport.peers == std::vector<std::string>{"10.0.0.11", "10.0.0.12"});
  // Peers may add to the hosts (an observer), not leave one out.
  CHECK_NOTHROW(
      parse_config("transport: {hosts: [10.0.0.11], peers: [10.0.0.11, 10.0.0.99], interface: auto}", "c.yaml"));
  CHECK_THROWS_WITH(parse_config("transport: {hosts: [127.0.0.1, 10.0.0.12], interface: auto}", "c.yaml"),
                    Contains("'transport.hosts' mixes loopback and other addresses"));
  CHECK_THROWS_WITH(parse_config("transport: {interface: 127.0.0.1, peers: [10.0.0.12]}", "c.yaml"),
                    Contains("'transport.interface' is 127.0.0.1 (loopback) but '10.0.0.12'"));
  CHECK_NOTHROW(parse_config("transport: {interface: 127.0.0.1, peers: [127.0.0.1, 127.0.0.2]}", "c.yaml"));
  // A name that resolves to loopback beside real hosts (Debian's 127.0.1.1 line): the check.
  CHECK_THROWS_WITH(check_for_role(parse_config("experiment: x\n", "c.yaml",
                                                {"transport.hosts=[localhost,10.0.0.12]", "transport.interface=auto",
                                                 "transport.peers=[localhost,10.0.0.12]"}),
                                   "actor"),
                    Contains("'transport.hosts' names 'localhost', which resolves to 127.0.0.1 (loopback)"));
}
