// The whole system over DDS on a tiny config: learner, relabeler (oracle) and actor as separate
// processes for a few learner steps. Weights versions advance, groups and hindsight answers
// flow, metrics lines are written, a resumed learner continues from its checkpoint, and every
// process exits cleanly on its own or on SIGINT.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include <csignal>
#include <fstream>

#include "learner/checkpoint.hpp"
#include "learner/sft.hpp"
#include "tests/support/process.hpp"

using namespace lfh;
using namespace std::chrono_literals;
using Catch::Contains;

namespace {

const char* kConfig = R"(experiment: e2e
transport: {domain_id: 51}
policy: {image_size: 32, stem_channels: [8, 16], hidden: 32, lang_dim: 16, word_dim: 16}
learner:
  algorithm: lfh
  groups_per_step: 2
  steps: 3
  checkpoint_every: 2
  micro_batch: 64
  global_batch: 128
  hindsight_timeout_s: 60
actor: {suite: heldout_task, k: 4, groups_per_version: 2, max_steps: 8}
relabeler: {selection: all}
)";

std::vector<nlohmann::json> read_metrics(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

}  // namespace

TEST_CASE("learner, relabeler and actor train over DDS and stop cleanly", "[e2e]") {
  const std::string dir = test::scratch_dir();
  const std::string cfg = dir + "/e2e.yaml";
  std::ofstream(cfg) << kConfig;
  const Config config = load_config(cfg);
  torch::manual_seed(1);
  policy::PolicyNet net(learner::architecture_for(config.policy, {"red cube", "green cube", "blue cube", "bowl", "plate", "mug"},
                                                  {"drawer"}));
  learner::CheckpointMeta m;
  m.kind = "sft";
  m.architecture = net->architecture().to_json();
  const std::string init = learner::save_checkpoint(dir + "/sft", m, net, nullptr);
  const std::string metrics = dir + "/metrics.jsonl", ckpts = dir + "/checkpoints";

  test::Process relabeler({test::bin("lfh-relabeler"), "--config", cfg});
  test::Process actor({test::bin("lfh-actor"), "--config", cfg, "--video-every", "0"});
  {
    test::Process learner({test::bin("lfh-learner"), "--config", cfg, "train", "--init", init, "--metrics", metrics,
                           "--checkpoint-dir", ckpts});
    const int rc = learner.wait(240s);
    INFO(learner.err());
    REQUIRE(rc == 0);
  }
  auto lines = read_metrics(metrics);
  REQUIRE(lines.size() == 3);
  for (size_t i = 0; i < lines.size(); ++i) {
    INFO(lines[i].dump());
    CHECK(lines[i]["step"] == i + 1);
    CHECK(lines[i]["version"] == i + 1);
    CHECK(lines[i]["groups"] == 2);
    CHECK(lines[i]["rollouts"] == 8 * (i + 1));
    int answers = 0;
    for (const auto& [k, v] : lines[i]["relabel"].items()) {
      CHECK(k != "missing");
      answers += v.get<int>();
    }
    CHECK(answers == 2);  // one answer per group: selection all takes them all
  }
  CHECK(learner::newest_checkpoint(ckpts).value_or("").find("step_000003") != std::string::npos);

  // Resume: continues at step 4 from the newest checkpoint, republishes its weights at once.
  std::ofstream(cfg, std::ios::app) << "";
  {
    const std::string cfg4 = dir + "/e2e4.yaml";
    std::string text = kConfig;
    text.replace(text.find("steps: 3"), 8, "steps: 4");
    std::ofstream(cfg4) << text;
    test::Process learner({test::bin("lfh-learner"), "--config", cfg4, "train", "--resume", "--metrics", metrics,
                           "--checkpoint-dir", ckpts});
    const int rc = learner.wait(180s);
    INFO(learner.err());
    REQUIRE(rc == 0);
    CHECK_THAT(learner.err(), Contains("resumed from") && Contains("step 3"));
  }
  lines = read_metrics(metrics);
  REQUIRE(lines.size() == 4);
  CHECK(lines[3]["step"] == 4);
  CHECK(lines[3]["version"] == 4);

  actor.signal(SIGINT);
  relabeler.signal(SIGINT);
  CHECK(actor.wait(30s) == 0);
  CHECK(relabeler.wait(30s) == 0);
  CHECK_THAT(relabeler.err(), Contains("RELABELED") || Contains("NOTHING"));
}
