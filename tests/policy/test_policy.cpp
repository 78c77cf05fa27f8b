// The policy network: tokenizer, architecture description, exact Gaussian log-prob, language
// through FiLM, and the PolicyWeights checks an actor relies on.
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include <cmath>

#include "common/error.hpp"
#include "policy/checkpoint.hpp"
#include "policy/inference.hpp"
#include "policy/network.hpp"
#include "policy/weights.hpp"
#include "tasks/suite.hpp"
#include "tests/support/fixtures.hpp"

using namespace lfh;
using namespace lfh::policy;

using Catch::Contains;

TEST_CASE("the tokenizer maps grammar words, pads, and marks unknown words", "[policy]") {
  const Architecture a = test::tiny_architecture();
  const Tokenizer tok(a);
  const auto ids = tok.encode("Pick up the RED cube!");
  REQUIRE(ids.size() == 10);
  // vocabulary sorted: blue cube green left on pick plate push put red the up -> ids from 2
  CHECK(ids[0] == 2 + 5);   // pick
  CHECK(ids[1] == 2 + 11);  // up
  CHECK(ids[3] == 2 + 9);   // red
  CHECK(ids[5] == 0);
  CHECK(tok.unknown_words("pick up the purple cube") == 1);
  CHECK(tok.encode("pick up the purple cube")[3] == 1);
  CHECK_THROWS_WITH(tok.encode("the the the the the the the the the the the"), Contains("11 words"));
  CHECK_THROWS_WITH(tok.encode(" ?! "), Contains("no words"));
}

TEST_CASE("the architecture round-trips through JSON and its hash tracks shape and vocabulary", "[policy]") {
  const Architecture a = test::tiny_architecture();
  const Architecture b = Architecture::from_json(a.to_json());
  CHECK(b.to_json() == a.to_json());
  CHECK(b.hash() == a.hash());
  Architecture c = a;
  c.vocabulary.push_back("zebra");
  CHECK(c.hash() != a.hash());
  Architecture d = a;
  d.image_size = 18;
  CHECK_THROWS_WITH(d.validate(), Contains("image_size 18"));
  CHECK_THROWS_WITH(Architecture::from_json("{\"image_size\": 16}"), Contains("missing field"));
  CHECK_THROWS_WITH(Architecture::from_json("not json"), Contains("not JSON"));
}

TEST_CASE("the ordered encoder tells instructions apart that differ only in word order", "[policy]") {
  torch::manual_seed(3);
  Architecture a = test::tiny_architecture();
  REQUIRE(a.encoder == "gru");
  PolicyNet net(a);
  const Tokenizer tok(a);
  const auto codes = net->encode_instruction(tok.encode_batch(
      {"put the red cube on the plate", "put the plate on the red cube", "put the red cube on the plate"}));
  CHECK((codes[0] - codes[1]).abs().max().item<float>() > 1e-3);
  CHECK((codes[0] - codes[2]).abs().max().item<float>() == 0.0f);
  // Padding after the last word does not reach the code: one instruction alone and in a batch
  // with a longer one encode the same.
  const auto alone = net->encode_instruction(tok.encode_batch({"push the red cube left"}));
  const auto mixed =
      net->encode_instruction(tok.encode_batch({"put the red cube on the plate", "push the red cube left"}));
  CHECK(torch::allclose(alone[0], mixed[1], 1e-6, 1e-6));
  // The legacy bag of words cannot: same words, same length, same code.
  a.encoder = "bag";
  PolicyNet bag(a);
  const auto bag_codes =
      bag->encode_instruction(tok.encode_batch({"put the red cube on the plate", "put the plate on the red cube"}));
  CHECK(torch::allclose(bag_codes[0], bag_codes[1], 1e-6, 1e-6));
}

TEST_CASE("an architecture written before the ordered encoder loads as a bag of words", "[policy]") {
  Architecture a = test::tiny_architecture();
  a.encoder = "bag";
  std::string json = a.to_json();
  const std::string field = ",\"encoder\":\"bag\"";
  REQUIRE(json.find(field) != std::string::npos);
  json.erase(json.find(field), field.size());
  CHECK(Architecture::from_json(json).encoder == "bag");
  Architecture bad = test::tiny_architecture();
  bad.encoder = "lstm";
  CHECK_THROWS_WITH(bad.validate(), Contains("encoder 'lstm'"));
}

TEST_CASE("log_prob is the exact diagonal Gaussian density with the floored log-std", "[policy]") {
  Architecture a = test::tiny_architecture();
  a.log_std = -1.0;
  a.log_std_min = -1.0;
  PolicyNet net(a);
  const auto mean = torch::tensor({{0.1f, -0.2f, 0.3f, 0.0f}});
  const auto act = torch::tensor({{0.5f, -0.2f, 0.0f, 1.0f}});
  double expect = 0;
  const double sd = std::exp(-1.0);
  const float m[4] = {0.1f, -0.2f, 0.3f, 0.0f}, x[4] = {0.5f, -0.2f, 0.0f, 1.0f};
  for (int k = 0; k < 4; ++k)
    expect += -0.5 * std::pow((x[k] - m[k]) / sd, 2) - std::log(sd) - 0.5 * std::log(2 * M_PI);
  CHECK(net->log_prob(mean, act).item<double>() == Catch::Detail::Approx(expect).epsilon(1e-5));
  {
    torch::NoGradGuard ng;
    for (auto& p : net->named_parameters())
      if (p.key() == "log_std") p.value().fill_(-5.0);  // below the floor
  }
  CHECK(net->log_std()[0].item<double>() == Catch::Detail::Approx(-1.0));
}

TEST_CASE("the instruction changes the action through FiLM; the stem does not see it", "[policy]") {
  torch::manual_seed(1);
  PolicyNet net(test::tiny_architecture());
  {
    torch::NoGradGuard ng;
    for (auto& p : net->named_parameters())
      if (p.key().find("film_params") != std::string::npos) p.value().normal_(0, 0.5);
  }
  const Tokenizer tok(net->architecture());
  const auto frames = torch::randint(0, 255, {2, 16, 16, 3}).to(torch::kUInt8);
  const auto proprio = torch::zeros({2, 4});
  const auto m1 = net->mean(frames, tok.encode_batch({"pick up the red cube", "pick up the red cube"}), proprio);
  const auto m2 =
      net->mean(frames, tok.encode_batch({"push the green cube left", "push the green cube left"}), proprio);
  CHECK((m1 - m2).abs().max().item<double>() > 1e-3);
  const auto s = net->stem(frames);
  CHECK(s.sizes() == std::vector<int64_t>({2, 8, 4, 4}));
}

TEST_CASE("PolicyWeights: a bad checksum or another architecture is refused and the old weights stay", "[policy]") {
  torch::manual_seed(2);
  PolicyNet a(test::tiny_architecture());
  auto inf = Inference::from_weights(make_weights(a, 3, "exp", "learner0"));
  CHECK(inf->version() == 3);
  const std::vector<uint8_t> frame(16 * 16 * 3, 100);
  std::vector<float> act0, lp0, act1, lp1;
  inf->act({frame.data()}, {{0, 0, 0.1f, 0.04f}}, "pick up the red cube", {}, act0, lp0);

  torch::manual_seed(3);
  PolicyNet b(test::tiny_architecture());
  auto w = make_weights(b, 4, "exp", "learner0");
  w.parameters[w.parameters.size() / 2] ^= 0x55;
  CHECK_THROWS_WITH(inf->apply(w), Contains("checksum mismatch"));
  Architecture other = test::tiny_architecture();
  other.hidden = 24;
  PolicyNet c(other);
  CHECK_THROWS_WITH(inf->apply(make_weights(c, 5, "exp", "learner0")), Contains("architecture"));
  CHECK(inf->version() == 3);
  inf->act({frame.data()}, {{0, 0, 0.1f, 0.04f}}, "pick up the red cube", {}, act1, lp1);
  CHECK(act1 == act0);

  inf->apply(make_weights(b, 4, "exp", "learner0"));
  CHECK(inf->version() == 4);
  inf->act({frame.data()}, {{0, 0, 0.1f, 0.04f}}, "pick up the red cube", {}, act1, lp1);
  CHECK(act1 != act0);
}

TEST_CASE("inference samples mean + std * noise and records that action's log-prob", "[policy]") {
  torch::manual_seed(4);
  PolicyNet net(test::tiny_architecture());
  auto inf = Inference::from_weights(make_weights(net, 0, "exp", "l"));
  const std::vector<uint8_t> frame(16 * 16 * 3, 30);
  std::vector<float> mean, lpm, act, lp;
  inf->act({frame.data()}, {{0, 0, 0.1f, 0.04f}}, "pick up the red cube", {}, mean, lpm);
  const std::vector<float> noise = {1, -2, 0.5f, 0};
  inf->act({frame.data()}, {{0, 0, 0.1f, 0.04f}}, "pick up the red cube", noise, act, lp);
  const double sd = std::exp(test::tiny_architecture().log_std);
  double expect = 0;
  for (int k = 0; k < 4; ++k) {
    CHECK(act[k] == Catch::Detail::Approx(mean[k] + sd * noise[k]).margin(1e-5));
    expect += -0.5 * noise[k] * noise[k] - std::log(sd) - 0.5 * std::log(2 * M_PI);
  }
  CHECK(lp[0] == Catch::Detail::Approx(expect).epsilon(1e-5));
}

TEST_CASE("the shipped base policy loads, reads its instructions in order and knows every held-out word", "[policy]") {
  CheckpointMeta meta;
  PolicyNet net = load_policy(std::string(LFH_SOURCE_DIR) + "/data/base_policy", &meta);
  CHECK(meta.kind == "sft");
  CHECK(net->architecture().encoder == "gru");
  const Tokenizer tok(net->architecture());
  const tasks::SceneVocabulary scene{{"red cube", "green cube", "blue cube", "bowl", "plate", "mug"}, {"drawer"}};
  for (const char* suite : {"pretrain", "heldout_compose"})
    for (const auto& t : tasks::load_suite(tasks::suite_path(suite), scene).tasks) {
      INFO(suite << "/" << t.id);
      CHECK(tok.unknown_words(t.instruction) == 0);
    }
}
