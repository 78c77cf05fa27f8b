// The `openai` backend against lfh-vlm-stub (a real HTTP server): the request it sends, every
// answer format, every fault, and the cassette. A broken answer is BACKEND_FAILED with the raw
// text, never a reward.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include <csignal>
#include <fstream>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "relabeler/openai.hpp"
#include "relabeler/rules.hpp"
#include "relabeler/vlm_answer.hpp"
#include "tests/support/process.hpp"

using namespace lfh;
using namespace lfh::relabeler;
using namespace std::chrono_literals;
using Catch::Contains;

namespace {

const char* kScript = R"({"rules": [
  {"contains": "told: \"pick up the red cube\"", "content": "<think>the red cube did not move; the green one slid</think><final>push the green cube left</final>"},
  {"contains": "told: \"pick up the green cube\"", "reasoning_content": "no contact at all", "content": "<final>Nothing</final>"},
  {"contains": "told: \"pick up the blue cube\"", "content": "<final>pick up the red cube</final> or <final>push the mug</final>"},
  {"contains": "told: \"push the red cube left\"", "content": "<final>pick up the toaster</final>"},
  {"contains": "told: \"push the red cube forward\"", "status": 500, "content": "overloaded", "times": 1},
  {"contains": "told: \"push the red cube forward\"", "reasoning": "second try", "content": "<final>pick up the red cube</final>"},
  {"contains": "told: \"move the red cube near the plate\"", "raw": "{not json"},
  {"contains": "told: \"put the red cube on the plate\"", "delay_ms": 3000, "content": "<final>pick up the red cube</final>"},
  {"contains": "told: \"put the red cube in the bowl\"", "content": "I think it pushed the cube."},
  {"contains": "told: \"put the blue cube in the bowl\"", "content": "<final>pick up the red cube</final>", "pad_bytes": 10000000},
  {"contains": "told: \"put the green cube on the plate\"", "endless": true},
  {"contains": "data:video/mp4;base64,", "content": "<final>pick up the red cube</final>"},
  {"contains": "VFJBSjBY", "content": "<answer>yes</answer>"},
  {"contains": "VFJBSjFY", "content": "<think>hard to see</think><answer>unsure</answer>"},
  {"contains": "VFJBSjJY", "content": "<answer>no</answer>"}
]})";

Image jpeg(const std::string& bytes) {
  Image i;
  i.width = i.height = 128;
  i.channels = 3;
  i.encoding = ImageEncoding::Jpeg;
  i.data.assign(bytes.begin(), bytes.end());
  return i;
}

TrajectoryGroup group(const std::string& instruction) {
  TrajectoryGroup g;
  g.group_id = "vlm-" + instruction;
  g.instruction = instruction;
  g.scene_objects = {"red cube", "green cube", "blue cube", "bowl", "plate", "mug"};
  for (int i = 0; i < 3; ++i) {
    Trajectory t;
    // The last frame's bytes "TRAJ<i>X" base64-encode to VFJBSj<i>Y: the stub answers per trajectory.
    t.relabel_frames = {jpeg("first"), jpeg("middle1"), jpeg("middle2"), jpeg("TRAJ" + std::to_string(i) + "X")};
    t.reward = 0;
    t.steps.resize(1);
    g.trajectories.push_back(t);
  }
  return g;
}

struct Stub {
  static inline int instances = 0;  // one scratch dir per test process: a log file per stub
  std::string dir = test::scratch_dir();
  std::string log = dir + "/requests" + std::to_string(instances++) + ".jsonl";
  std::unique_ptr<test::Process> proc;
  std::string url;
  Stub() {
    std::ofstream(dir + "/script.json") << kScript;
    proc = std::make_unique<test::Process>(
        std::vector<std::string>{test::bin("lfh-vlm-stub"), "--script", dir + "/script.json", "--log", log});
    for (int i = 0; i < 100 && url.empty(); ++i) {
      const std::string out = proc->out();
      if (const auto p = out.find("http://"); p != std::string::npos) url = out.substr(p, out.find('\n', p) - p);
      std::this_thread::sleep_for(50ms);
    }
    REQUIRE_FALSE(url.empty());
  }
  ~Stub() {
    proc->signal(SIGINT);
    proc->wait(10s);
  }
};

OpenAiConfig config(const std::string& url) {
  OpenAiConfig c;
  c.base_url = url;
  c.model = "test-vlm";
  c.timeout_s = 1.0;
  c.retries = 2;
  c.backoff_s = 0.05;
  c.max_frames = 3;
  return c;
}

}  // namespace

TEST_CASE("answer parsing: reasoning fields, </think>, tags", "[openai]") {
  auto r = parse_chat_response(R"({"choices":[{"message":{"content":"<think>a</think> <final>x</final>"}}]})");
  CHECK(r.reasoning == "a");
  CHECK(r.content == " <final>x</final>");
  r = parse_chat_response(R"({"choices":[{"message":{"content":"b</think><final>y</final>","reasoning":"r"}}]})");
  CHECK(r.reasoning == "r");
  CHECK_THROWS_WITH(parse_chat_response("{}"), Contains("no choices"));
  std::string err;
  CHECK_FALSE(extract_tag("<final>a</final><final>b</final>", "final", &err));
  CHECK_THAT(err, Contains("2 <final> tags"));
  CHECK_FALSE(parse_verdict({"<answer>maybe</answer>", ""}, &err));
  CHECK_THAT(err, Contains("'maybe' is not yes, no or unsure"));
  const auto p = parse_proposal({"<final>one two three four five six seven</final>", ""}, {}, 5);
  CHECK(p.kind == Proposal::Kind::Failed);
  CHECK_THAT(p.error, Contains("7 words"));
  CHECK(parse_proposal({"<final> </final>", ""}, {}, 20).kind == Proposal::Kind::Failed);
  CHECK(base64(reinterpret_cast<const uint8_t*>("TRAJ0X"), 6) == "VFJBSjBY");
}

TEST_CASE("prompt ablations cut their marked sections of the shipped prompts, and only those", "[openai]") {
  const auto read = [](const std::string& name) {
    std::ifstream in(std::string(LFH_PROMPTS_DIR) + "/" + name);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::map<std::string, bool> all{{"objects", true}, {"nothing", true}, {"unsure", true}};
  const std::string propose = read("propose.txt"), score = read("score.txt");
  const std::string p_full = prompt_sections(propose, all, "propose.txt");
  const std::string s_full = prompt_sections(score, all, "score.txt");
  CHECK_THAT(p_full, Contains("{objects}") && Contains("<final>Nothing</final>") && !Contains("{?") && !Contains("{/"));
  CHECK_THAT(s_full, Contains("{objects}") && Contains("unsure") && !Contains("{?") && !Contains("{/"));
  auto cut = all;
  cut["objects"] = false;
  CHECK_THAT(prompt_sections(propose, cut, "p"), !Contains("{objects}") && Contains("Nothing"));
  CHECK_THAT(prompt_sections(score, cut, "s"), !Contains("{objects}") && Contains("unsure"));
  cut = all;
  cut["nothing"] = false;
  CHECK_THAT(prompt_sections(propose, cut, "p"), !Contains("Nothing") && Contains("{objects}"));
  cut = all;
  cut["unsure"] = false;
  const std::string s_cut = prompt_sections(score, cut, "s");
  CHECK_THAT(s_cut, !Contains("unsure") && Contains("yes") && Contains("no"));
  CHECK(s_cut.size() < s_full.size());
  CHECK_THROWS_WITH(prompt_sections("a {?objects} b", all, "my.txt"), Contains("my.txt") && Contains("never closed"));
}

TEST_CASE("the openai backend against lfh-vlm-stub: request shape and answer formats", "[openai]") {
  Stub stub;
  OpenAiBackend b(config(stub.url));
  const auto g = group("pick up the red cube");
  const Proposal p = b.propose(g, 1);
  REQUIRE(p.kind == Proposal::Kind::Instruction);
  CHECK(p.instruction == "push the green cube left");
  CHECK(p.reasoning == "the red cube did not move; the green one slid");

  // The request: model, temperature, one text part with g and the object list, max_frames images.
  std::ifstream in(stub.log);
  std::string line;
  REQUIRE(std::getline(in, line));
  const auto j = nlohmann::json::parse(line);
  CHECK(j["model"] == "test-vlm");
  CHECK(j["temperature"].get<double>() == Catch::Detail::Approx(0.8));
  const auto& content = j["messages"][0]["content"];
  REQUIRE(content.size() == 4);  // text + 3 of the 4 frames (first and last kept)
  CHECK_THAT(content[0]["text"].get<std::string>(),
             Contains("pick up the red cube") && Contains("red cube, green cube, blue cube, bowl, plate, mug"));
  CHECK(content[1]["image_url"]["url"].get<std::string>().rfind("data:image/jpeg;base64,", 0) == 0);
  CHECK_THAT(content[3]["image_url"]["url"].get<std::string>(), Contains("VFJBSjFY"));  // anchor 1's last frame

  const Proposal nothing = b.propose(group("pick up the green cube"), 0);
  CHECK(nothing.kind == Proposal::Kind::Nothing);
  CHECK(nothing.reasoning == "no contact at all");

  const Scores s = b.score(g, "push the green cube left");
  REQUIRE_FALSE(s.failed);
  CHECK(s.rewards == std::vector<float>{1, 0.5f, 0});
  CHECK(s.queries == 3);

  const Proposal retried = b.propose(group("push the red cube forward"), 0);  // a 500 first, then the answer
  CHECK(retried.kind == Proposal::Kind::Instruction);
  CHECK(retried.reasoning == "second try");
}

TEST_CASE("every fault is a named BACKEND_FAILED, and the service rules keep going", "[openai]") {
  Stub stub;
  OpenAiBackend b(config(stub.url));
  const std::vector<std::pair<std::string, std::string>> faults = {
      {"pick up the blue cube", "2 <final> tags"},
      {"push the red cube left", "word 'toaster' is not in the scene's vocabulary"},
      {"move the red cube near the plate", "not JSON"},
      {"put the red cube on the plate", "Timeout"},
      {"put the red cube in the bowl", "no <final>"},
  };
  Rules rules;
  for (const auto& [g, why] : faults) {
    INFO(g);
    const HindsightGroup h = relabel(group(g), b, rules, "r");
    CHECK(h.status == HindsightStatus::BackendFailed);
    CHECK_THAT(h.error, Contains(why));
    CHECK(h.rewards.empty());
  }
  OpenAiConfig down = config("http://127.0.0.1:9");  // nothing listens there
  down.retries = 1;
  OpenAiBackend nobody(down);
  const Proposal p = nobody.propose(group("pick up the red cube"), 0);
  CHECK(p.kind == Proposal::Kind::Failed);
  CHECK_THAT(p.error, Contains("after 1 retries"));
}

TEST_CASE("a cassette records the answers and replays them without the server", "[openai]") {
  const std::string cassette = test::scratch_dir() + "/cassette.jsonl";
  Proposal live;
  Scores live_scores;
  {
    Stub stub;
    OpenAiConfig c = config(stub.url);
    c.cassette = "record";
    c.cassette_path = cassette;
    OpenAiBackend b(c);
    live = b.propose(group("pick up the red cube"), 2);
    live_scores = b.score(group("pick up the red cube"), live.instruction);
  }
  OpenAiConfig c = config("http://127.0.0.1:9");
  c.cassette = "replay";
  c.cassette_path = cassette;
  OpenAiBackend replay(c);
  const Proposal again = replay.propose(group("pick up the red cube"), 2);
  CHECK(again.instruction == live.instruction);
  CHECK(replay.score(group("pick up the red cube"), live.instruction).rewards == live_scores.rewards);
  const Proposal missing = replay.propose(group("pick up the green cube"), 0);
  CHECK(missing.kind == Proposal::Kind::Failed);
  CHECK_THAT(missing.error, Contains("not in the cassette"));
}

TEST_CASE("media: video sends the anchor's frames as one mp4 part", "[openai]") {
  Stub stub;
  OpenAiConfig c = config(stub.url);
  c.media = "video";
  OpenAiBackend b(c);
  auto g = group("move the red cube near the blue cube");  // no "told:" rule: the video rule answers
  for (auto& t : g.trajectories) {
    t.relabel_frames.clear();
    for (int f = 0; f < 6; ++f) {
      cv::Mat img(128, 128, CV_8UC3, cv::Scalar(20 * f, 100, 200));
      std::vector<uint8_t> jpg;
      cv::imencode(".jpg", img, jpg);
      Image i = jpeg("");
      i.data = jpg;
      t.relabel_frames.push_back(i);
    }
  }
  const Proposal p = b.propose(g, 0);
  INFO(p.error);
  REQUIRE(p.kind == Proposal::Kind::Instruction);
  CHECK(p.instruction == "pick up the red cube");
  std::ifstream in(stub.log);
  std::string line;
  REQUIRE(std::getline(in, line));
  const auto j = nlohmann::json::parse(line);
  const auto& content = j["messages"][0]["content"];
  REQUIRE(content.size() == 2);
  CHECK(content[1]["type"] == "video_url");
  const std::string url = content[1]["video_url"]["url"];
  CHECK(url.rfind("data:video/mp4;base64,", 0) == 0);
  CHECK(url.size() > 1000);

  auto broken = g;
  broken.trajectories[0].relabel_frames[2].data = {1, 2, 3};
  const Proposal f = b.propose(broken, 0);
  CHECK(f.kind == Proposal::Kind::Failed);
  CHECK_THAT(f.error, Contains("frame 2 does not decode"));
  // The half-written scratch mp4 of the failed encode is gone too.
  const std::string mine = "lfh-frames-" + std::to_string(getpid()) + "-";
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::temp_directory_path()))
    CHECK(e.path().filename().string().rfind(mine, 0) == std::string::npos);
}

TEST_CASE("a reply past max_reply_bytes is cut off there, named, and not retried", "[openai]") {
  Stub stub;
  OpenAiConfig c = config(stub.url);
  c.max_reply_bytes = 1 << 20;
  c.retries = 3;
  OpenAiBackend b(c);
  for (const char* told : {"put the blue cube in the bowl", "put the green cube on the plate"}) {
    INFO(told);  // a 10 MB answer, then one that never ends
    const auto t0 = std::chrono::steady_clock::now();
    const Proposal p = b.propose(group(told), 0);
    CHECK(p.kind == Proposal::Kind::Failed);
    CHECK_THAT(p.error, Contains("relabeler.openai.max_reply_bytes (1048576 bytes)") && Contains(stub.url));
    CHECK(std::chrono::steady_clock::now() - t0 < 20s);  // at the limit, not at a timeout
  }
  // One request each: a server that sends too much would send it again.
  std::ifstream log(stub.log);
  int requests = 0;
  for (std::string line; std::getline(log, line);) ++requests;
  CHECK(requests == 2);
}
