// The lab actor's parts without a robot: the Safety layer and watchdog, the person's desk and
// its terminal keys, the on-disk episode store (resume, damage, aborts), cameras from a video
// file the test makes (and missing ones), and the sim backend behind the Robot interface.
#include <catch2/catch.hpp>
#include <httplib.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <fcntl.h>
#include <linux/input.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "actor/robot/camera.hpp"
#include "actor/robot/desk.hpp"
#include "actor/robot/episode.hpp"
#include "actor/robot/episode_store.hpp"
#include "actor/robot/franka_robot.hpp"
#include "actor/robot/safety.hpp"
#include "actor/robot/sim_robot.hpp"
#include "actor/robot/teleop.hpp"
#include "actor/robot/terminal.hpp"
#include "common/config.hpp"
#include "common/error.hpp"
#include "policy/inference.hpp"

using namespace lfh;
using namespace lfh::robot;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

RobotState at(double x, double y, double z) {
  RobotState s;
  s.ee_position = {x, y, z};
  s.joints = {0, 0, 0, -1.5, 0, 1.5, 0};
  return s;
}

const JointLimits kLimits = {{-2.9, -1.8, -2.9, -3.0, -2.8, 0.5, -3.0}, {2.9, 1.8, 2.9, -0.15, 2.8, 4.5, 3.0}};

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lfh_test_robot_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Trajectory episode(int steps, uint8_t shade) {
  Trajectory t;
  for (int i = 0; i < steps; ++i) {
    Step s;
    s.frame = {8, 8, 3, ImageEncoding::RawRgb8, std::vector<uint8_t>(8 * 8 * 3, static_cast<uint8_t>(shade + i))};
    s.proprio = {0.1f * i, 0.f, 0.2f, 0.08f};
    s.action = {0.5f, -0.5f, 0.f, 1.f};
    s.logprob = -1.5f - i;
    s.state.object_pose = {0.1f * i, 0.2f, 0.02f, 1, 0, 0, 0};
    s.state.touching = {static_cast<uint8_t>(i % 2)};
    t.steps.push_back(s);
  }
  t.relabel_frames.push_back({4, 4, 3, ImageEncoding::Jpeg, {0xff, 0xd8, 1, 2, 3}});
  t.relabel_frame_steps.push_back(0);
  t.termination = "timeout";
  t.final_state.fixture_qpos = {0.05f};
  return t;
}

}  // namespace

TEST_CASE("safety scales actions, limits the step and keeps the grip point in its box") {
  SafetyLimits l;  // box x [-0.35, 0.35], y [-0.4, 0.4], z [0.01, 0.5]; 0.03 m per unit
  const float a[4] = {1.f, 0.f, 0.f, 1.f};
  SafeCommand s = make_safe(a, at(0, 0, 0.2), false, l, kLimits);
  CHECK(s.command.delta[0] == Approx(0.03));
  CHECK_FALSE(s.command.close_gripper);
  CHECK_FALSE((s.clipped_box || s.clipped_step || s.clipped_action));

  const float big[4] = {5.f, 0.f, 0.f, -1.f};  // outside [-1, 1]: clipped to one unit
  s = make_safe(big, at(0, 0, 0.2), false, l, kLimits);
  CHECK(s.clipped_action);
  CHECK(s.command.delta[0] == Approx(0.03));
  CHECK(s.command.close_gripper);

  l.max_step_m = 0.02;  // a diagonal of 0.03 * sqrt(3) is cut to 0.02 m, direction kept
  const float diag[4] = {1.f, 1.f, -1.f, 1.f};
  s = make_safe(diag, at(0, 0, 0.2), false, l, kLimits);
  CHECK(s.clipped_step);
  const auto& d = s.command.delta;
  CHECK(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) == Approx(0.02));
  CHECK(d[0] == Approx(-d[2]));

  // At the table (z near its floor 0.01) a push down stops at the floor.
  l.max_step_m = 0.03;
  const float down[4] = {0.f, 0.f, -1.f, 1.f};
  s = make_safe(down, at(0, 0, 0.02), false, l, kLimits);
  CHECK(s.clipped_box);
  CHECK(0.02 + s.command.delta[2] == Approx(0.01));
  // Outside the box already: motion further out is refused, motion back in allowed.
  const float out[4] = {1.f, 0.f, 0.f, 1.f}, in[4] = {-1.f, 0.f, 0.f, 1.f};
  CHECK(make_safe(out, at(0.4, 0, 0.2), false, l, kLimits).command.delta[0] == Approx(0.0));
  CHECK(make_safe(in, at(0.4, 0, 0.2), false, l, kLimits).command.delta[0] == Approx(-0.03));
}

TEST_CASE("safety refuses a non-finite action and stops at the joint margins") {
  SafetyLimits l;
  const float nan_action[4] = {NAN, 0.f, 0.f, -1.f};
  SafeCommand s = make_safe(nan_action, at(0, 0, 0.2), true, l, kLimits);
  CHECK(s.refused);
  CHECK(s.command.delta == std::array<double, 3>{0, 0, 0});
  CHECK(s.command.close_gripper);  // the gripper stays as it was

  RobotState near = at(0, 0, 0.2);
  near.joints[3] = -0.17;  // joint 4's upper limit is -0.15, the margin 0.05
  const float a[4] = {1.f, 0.f, 0.f, 1.f};
  s = make_safe(a, near, false, l, kLimits);
  CHECK_THAT(s.joint_violation, Catch::Contains("joint 4"));
  CHECK(s.command.delta == std::array<double, 3>{0, 0, 0});

  SafetyLimits bad;
  bad.workspace_min[2] = 0.6;
  CHECK_THROWS_WITH(check_limits(bad), Catch::Contains("workspace_min z"));
}

TEST_CASE("the watchdog halts when no command comes in time, and not while fed") {
  std::atomic<int> halts{0};
  Watchdog w(100ms, [&] { ++halts; });
  w.arm();
  for (int i = 0; i < 6; ++i) {
    std::this_thread::sleep_for(30ms);
    w.feed();
  }
  CHECK(halts == 0);
  CHECK_FALSE(w.tripped());
  std::this_thread::sleep_for(250ms);
  CHECK(halts == 1);  // once, not every period
  CHECK(w.tripped());
  w.disarm();
  w.arm();
  CHECK_FALSE(w.tripped());
  w.disarm();
  std::this_thread::sleep_for(200ms);
  CHECK(halts == 1);  // disarmed: nothing
}

TEST_CASE("the desk takes the person's presses in order and allows corrections until publication") {
  std::atomic<int> halts{0};
  Desk desk([&] { ++halts; });
  desk.begin_group("g1", "push the red cube left", {-1, -1});
  CHECK_THAT(desk.press_reward(0, true), Catch::Contains("no video"));
  CHECK_THAT(desk.press_publish(), Catch::Contains("not complete"));
  desk.set_arm({true, ""});
  std::thread person([&] {
    for (int i = 0; i < 200 && desk.state()["phase"] != "waiting_reset"; ++i) std::this_thread::sleep_for(5ms);
    desk.press_estop("test");
    CHECK(halts == 1);  // the arm stopped before anything else
    CHECK_THAT(desk.press_reset_done(), Catch::Contains("emergency stop"));
    CHECK(desk.press_release().empty());
    CHECK(desk.press_reset_done().empty());
  });
  CHECK(desk.wait_scene(0) == SceneRequest::ResetDone);
  person.join();
  desk.running(0, 3.0);
  std::thread judge([&] {
    for (int i = 0; i < 200 && desk.state()["phase"] != "waiting_reward"; ++i) std::this_thread::sleep_for(5ms);
    CHECK(press_line(desk, "s").empty());  // the terminal's key for the current episode
  });
  CHECK(desk.wait_reward(0, "/nowhere/video.mp4") == std::optional<bool>(true));
  judge.join();
  CHECK(desk.video(0) == "/nowhere/video.mp4");
  std::thread judge2([&] {
    for (int i = 0; i < 200 && desk.state()["phase"] != "waiting_reward"; ++i) std::this_thread::sleep_for(5ms);
    CHECK(desk.press_reward(1, false).empty());
  });
  CHECK(desk.wait_reward(1, "v1.mp4") == std::optional<bool>(false));
  judge2.join();
  std::thread publisher([&] {
    for (int i = 0; i < 200 && desk.state()["phase"] != "waiting_publish"; ++i) std::this_thread::sleep_for(5ms);
    CHECK(press_line(desk, "u 2").empty());  // episode 2 (numbered from 1): unsure
    CHECK(desk.state()["rewards"][1] == 2);
    CHECK(press_line(desk, "f 2").empty());  // and back to a failure
    CHECK(press_line(desk, "f 1").empty());  // episode 1 (numbered from 1) corrected to a failure
    CHECK_THAT(press_line(desk, "q"), Catch::Contains("unknown key"));
    CHECK(desk.press_publish().empty());
  });
  const auto rewards = desk.wait_publish();
  publisher.join();
  REQUIRE(rewards);
  CHECK(*rewards == std::vector<int>{0, 0});
  desk.stop();
  CHECK(desk.wait_scene(0) == SceneRequest::Stop);  // stopped: waits return
}

TEST_CASE("the episode store keeps a group's episodes and rewards for a restart") {
  const fs::path dir = temp_dir("store");
  {
    EpisodeStore store(dir.string());
    CHECK_FALSE(store.pending());
    store.begin({"robot0-v3-1", "heldout/push", "push the red cube left", 3, 2, 5});
    store.save_episode(0, episode(4, 10));
    store.save_reward(0, true);
    store.abort_episode(1, episode(2, 50), "emergency stop");
  }
  EpisodeStore store(dir.string());  // a restarted actor
  const auto g = store.pending();
  REQUIRE(g);
  CHECK(g->group_id == "robot0-v3-1");
  CHECK(g->policy_version == 3);
  CHECK(g->initial_state == 5);
  CHECK(store.episodes() == 1);  // the aborted one is not in the group
  const Trajectory t = store.load_episode(0);
  const Trajectory want = episode(4, 10);
  CHECK(t.steps == want.steps);
  CHECK(t.relabel_frames == want.relabel_frames);
  CHECK(t.final_state == want.final_state);
  CHECK(t.success);
  CHECK(t.reward == 1.f);
  CHECK_FALSE(store.reward(1));
  int aborted = 0;
  for (const auto& e : fs::directory_iterator(dir / "aborted")) {
    ++aborted;
    CHECK(fs::exists(e.path() / "steps.bin"));
  }
  CHECK(aborted == 1);

  // A damaged steps file is named with its byte offset, never read as a shorter episode.
  const fs::path steps = dir / "pending/ep0/steps.bin";
  fs::resize_file(steps, fs::file_size(steps) - 7);
  CHECK_THROWS_WITH(store.load_episode(0), Catch::Contains("steps.bin is damaged at byte"));

  // Unsure: the label kept, the reward a half (as the relabeler's unsure); an older reward.json
  // (success only) still reads.
  store.save_label(0, 2);
  CHECK(store.label(0) == std::optional<int>(2));
  CHECK(store.reward(0) == std::optional<bool>(false));
  std::ofstream(dir / "pending/ep0/reward.json") << R"({"success": true})";
  CHECK(store.label(0) == std::optional<int>(1));
  std::ofstream(dir / "pending/ep0/reward.json") << R"({"label": "maybe"})";
  CHECK_THROWS_WITH(store.label(0), Catch::Contains("none of failure, success, unsure"));
  {
    const fs::path d2 = temp_dir("store_unsure");
    EpisodeStore s2(d2.string());
    s2.begin({"robot0-v4-1", "heldout/push", "push the red cube left", 4, 2, 1});
    s2.save_episode(0, episode(3, 20));
    s2.save_label(0, 2);
    const Trajectory t = s2.load_episode(0);
    CHECK(t.reward == 0.5f);  // what the learner trains on
    CHECK_FALSE(t.success);
    fs::remove_all(d2);
  }
  store.published();
  CHECK_FALSE(store.pending());
  CHECK(fs::exists(dir / "published/robot0-v3-1/group.json"));
  fs::remove_all(dir);
}

TEST_CASE("a camera reads a video file the test makes; missing sources are named errors") {
  const fs::path dir = temp_dir("camera");
  const std::string path = (dir / "cam.mp4").string();
  {
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 20, cv::Size(160, 120));
    REQUIRE(w.isOpened());
    for (int i = 0; i < 20; ++i) {
      cv::Mat f(120, 160, CV_8UC3, cv::Scalar(0, 0, 0));
      cv::rectangle(f, cv::Rect(70, 50, 20, 20), cv::Scalar(0, 0, 255), cv::FILLED);  // red square, centre
      w.write(f);
    }
  }
  {
    Camera cam({"third_person", path, 2.0, 5.0});
    const cv::Mat sq = cam.square(64);
    CHECK(sq.cols == 64);
    CHECK(sq.rows == 64);
    const cv::Vec3b centre = sq.at<cv::Vec3b>(32, 32);
    CHECK(centre[2] > 150);  // red (BGR) survives crop and resize
    CHECK(centre[0] < 80);
    const std::vector<uint8_t> rgb = rgb_bytes(sq);
    CHECK(rgb.size() == 64u * 64 * 3);
    CHECK(rgb[(32 * 64 + 32) * 3] > 150);  // R first
    std::this_thread::sleep_for(1500ms);   // past the file's 1 s: it loops, frames keep coming
    CHECK_NOTHROW(cam.latest());
    CHECK(cam.frames() > 20);
  }
  CHECK_THROWS_WITH(Camera({"wrist", (dir / "none.mp4").string(), 1.0, 1.0}),
                    Catch::Contains("camera 'wrist'") && Catch::Contains("no such file"));
  CHECK_THROWS_WITH(Camera({"wrist", "97", 1.0, 1.0}), Catch::Contains("no device /dev/video97"));
  std::ofstream(dir / "garbage.mp4") << "not a video at all";
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH(Camera({"wrist", (dir / "garbage.mp4").string(), 1.0, 1.0}), Catch::Contains("camera 'wrist'"));
  CHECK(std::chrono::steady_clock::now() - t0 < 10s);  // an error, not a hang
  fs::remove_all(dir);
}

TEST_CASE("an unplugged camera (its stream stops) is an error naming it within the stale limit, never a hang") {
  // An MJPEG stream over HTTP, as IP cameras serve them; "unplugging" ends it mid-run.
  httplib::Server server;
  std::atomic<bool> plugged{true};
  server.Get("/cam.mjpg", [&](const httplib::Request&, httplib::Response& res) {
    res.set_chunked_content_provider("multipart/x-mixed-replace; boundary=frame", [&](size_t, httplib::DataSink& sink) {
      if (!plugged) return false;
      const cv::Mat f(120, 160, CV_8UC3, cv::Scalar(0, 0, 255));
      std::vector<uint8_t> jpg;
      cv::imencode(".jpg", f, jpg);
      const std::string head =
          "--frame\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(jpg.size()) + "\r\n\r\n";
      sink.write(head.data(), head.size());
      sink.write(reinterpret_cast<const char*>(jpg.data()), jpg.size());
      sink.write("\r\n", 2);
      std::this_thread::sleep_for(50ms);
      return true;
    });
  });
  const int port = server.bind_to_any_port("127.0.0.1");
  std::thread serve([&] { server.listen_after_bind(); });
  {
    Camera cam({"wrist", "http://127.0.0.1:" + std::to_string(port) + "/cam.mjpg", 1.0, 10.0});
    CHECK_NOTHROW(cam.latest());
    plugged = false;
    const auto t0 = std::chrono::steady_clock::now();
    bool failed = false;
    while (!failed && std::chrono::steady_clock::now() - t0 < 10s) {
      std::this_thread::sleep_for(100ms);
      try {
        cam.latest();
      } catch (const Error& e) {
        failed = true;
        CHECK_THAT(e.what(), Catch::Contains("camera 'wrist'"));
      }
    }
    CHECK(failed);
    CHECK(std::chrono::steady_clock::now() - t0 < 5s);  // about the stale limit (1 s), not a hang
  }
  server.stop();
  serve.join();
}

namespace {

const tasks::Suite& compose_hard() {
  static const tasks::Suite suite =
      tasks::load_suite(tasks::suite_path("heldout_compose_hard"), actor::Env::tabletop_vocabulary());
  return suite;
}

// The person's side of a test, on its own thread: Catch2's assertions are not thread-safe, so
// it notes what failed and the test's thread asserts that after joining it.
struct Person {
  Desk& desk;
  std::mutex mutex;
  std::vector<std::string> failed;
  void expect(bool ok, const std::string& what) {
    std::lock_guard lock(mutex);
    if (!ok) failed.push_back(what);
  }
  void expect_refused(const std::string& refusal, const std::string& containing, const std::string& what) {
    expect(refusal.find(containing) != std::string::npos, what + ": refused with '" + refusal + "'");
  }
  // Waits (generously) for the desk to reach `phase`.
  nlohmann::json await(const std::string& phase) {
    for (int i = 0; i < 6000; ++i) {
      const nlohmann::json s = desk.state();
      if (s["phase"] == phase) return s;
      std::this_thread::sleep_for(5ms);
    }
    expect(false, "the desk never reached " + phase + " (now " + desk.state()["phase"].get<std::string>() + ")");
    return desk.state();
  }
};

}  // namespace

TEST_CASE("the sim robot moves as commanded only inside an episode, and paces from the episode's start") {
  const actor::Tabletop scene = actor::load_tabletop();
  const tasks::Suite& suite = compose_hard();
  SimRobot robot(scene, actor::EnvSpec{}, suite, suite.tasks[0], {0.0, 12});
  CHECK(robot.at_home());  // the day starts with the arm home
  Command c;
  c.delta = {0.0, 0.0, -0.03};  // down, from the start pose near the top of the box
  CHECK(robot.command(c) == "no episode is running");
  CHECK(robot.moves() == 0);
  REQUIRE(robot.begin_episode().empty());
  const RobotState s0 = robot.state();
  CHECK(s0.joints.size() == 7);
  for (int i = 0; i < 5; ++i) CHECK(robot.command(c).empty());
  CHECK(robot.moves() == 5);
  const RobotState s1 = robot.state();
  CHECK(s1.ee_position[2] < s0.ee_position[2] - 0.05);
  CHECK(std::abs(s1.ee_position[0] - s0.ee_position[0]) < (s0.ee_position[2] - s1.ee_position[2]) / 2);  // mostly down
  std::unique_ptr<View> third = robot.view("third_person"), wrist = robot.view("wrist");
  const cv::Mat a = third->square(64), b = wrist->square(64);
  CHECK(a.cols == 64);
  CHECK(cv::norm(a, b) > 0);  // two different cameras
  CHECK_THROWS_WITH(robot.view("ceiling"), Catch::Contains("no simulated camera 'ceiling'"));
  robot.stop();
  CHECK(robot.command(c) == "halted");
  CHECK_FALSE(robot.state().moving_allowed);
  CHECK(robot.moves() == 5);
  // Away from home: an episode starts only after the person's Move home.
  CHECK_THAT(robot.begin_episode(), Catch::Contains("move it home first"));
  int ticks = 0;
  CHECK(robot.home([&] { ++ticks; }).empty());
  CHECK(ticks > 0);
  CHECK(robot.moves() == 5u + ticks);
  CHECK(robot.at_home());
  REQUIRE(robot.begin_episode().empty());
  CHECK(robot.state().ee_position[2] == Approx(s0.ee_position[2]).margin(0.002));  // where it started
  for (int i = 0; i < 12; ++i) robot.command({});
  CHECK(robot.command({}) == "the episode's time is up");

  // The live view (another thread's renderer) shows what the episode loop's camera shows.
  std::unique_ptr<View> live = robot.live_view("third_person");
  cv::Mat seen;
  std::thread([&] { seen = live->square(64); }).join();
  CHECK(cv::norm(seen, third->square(64)) < 1e-6 * 64 * 64);

  // A person arranging the scene for a while after homing does not shorten the episode: its
  // clock starts at begin_episode (it started at the previous reset).
  SimRobot paced(scene, actor::EnvSpec{}, suite, suite.tasks[0], {2.0, 50});  // 10 Hz at twice real time
  std::this_thread::sleep_for(400ms);
  REQUIRE(paced.begin_episode().empty());
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 6; ++i) paced.command({});
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(took >= 0.29);  // 6 periods of 50 ms
}

TEST_CASE("the sim robot holds still after a stop or a fault until the person acts; homing stops like an episode") {
  const actor::Tabletop scene = actor::load_tabletop();
  const tasks::Suite& suite = compose_hard();
  SimRobot robot(scene, actor::EnvSpec{}, suite, suite.tasks[0], {0.0, 40});
  REQUIRE(robot.begin_episode().empty());
  Command c;
  c.delta = {0.03, 0.0, -0.03};
  for (int i = 0; i < 8; ++i) REQUIRE(robot.command(c).empty());
  robot.hold();  // the episode is over
  CHECK(robot.command(c) == "no episode is running");
  CHECK(robot.moves() == 8);

  // A stop during homing (at its second period, from the tick) leaves the arm where it stopped.
  int ticks = 0;
  CHECK(robot.home([&] {
    if (++ticks == 2) robot.stop();
  }) == "halted");
  CHECK(robot.moves() == 10);
  CHECK_FALSE(robot.at_home());
  CHECK(robot.command(c) == "halted");

  // A reflex: nothing moves, homing and episodes refused, until recover() (which moves nothing).
  robot.inject_fault("cartesian_reflex");
  CHECK(robot.fault() == "cartesian_reflex");
  CHECK_THAT(robot.home([] {}), Catch::Contains("recover first"));
  CHECK_THAT(robot.begin_episode(), Catch::Contains("recover first"));
  CHECK(robot.moves() == 10);
  CHECK(robot.recover().empty());
  CHECK(robot.fault().empty());
  CHECK(robot.moves() == 10);
  CHECK(robot.command(c) == "halted");  // recovered, still held: the person's next action moves it

  // The watchdog trips when homing stalls (a tick 300 ms late against 50 ms): halted like an episode.
  {
    Watchdog watchdog(50ms, [&] { robot.stop(); });
    watchdog.arm();
    int n = 0;
    CHECK(robot.home([&] {
      if (++n == 1) std::this_thread::sleep_for(300ms);
      watchdog.feed();
    }) == "halted");
    CHECK(watchdog.tripped());
    watchdog.disarm();
  }
  CHECK(robot.home([] {}).empty());
  CHECK(robot.at_home());
}

TEST_CASE(
    "through the desk, an emergency stop holds the arm until Move home or Reset done, and a reward never moves it") {
  const actor::Tabletop scene = actor::load_tabletop();
  const tasks::Suite& suite = compose_hard();
  SimRobot robot(scene, actor::EnvSpec{}, suite, suite.tasks[0], {0.0, 8});
  std::unique_ptr<View> eye = robot.view("third_person");
  auto policy = policy::Inference::from_checkpoint(std::string(LFH_SOURCE_DIR) + "/data/base_policy");
  Desk desk([&] { robot.stop(); });
  desk.begin_group("g", suite.tasks[0].instruction, {-1});
  Watchdog watchdog(5s, [&] { robot.stop(); });
  EpisodeSpec spec;
  spec.steps = 8;
  spec.view_size = 64;
  spec.relabel_every = 0;
  SafetyLimits limits;
  limits.watchdog_s = 5;
  std::atomic<uint64_t> at_estop{0}, at_end{0};

  Person p{desk};
  std::thread person([&] {
    p.await("waiting_reset");
    const std::string first = desk.press_reset_done();
    p.expect(first.empty(), "Reset done at home: " + first);
    p.await("running");  // the actor's episode presses the stop itself, at a known period
    nlohmann::json s = p.await("waiting_reset");
    p.expect(s["estop"] == true, "the stop is engaged after the abort");
    p.expect(robot.moves() == at_estop, "nothing moved the arm after the stop (homing included)");
    p.expect(s["arm"]["at_home"] == false, "the arm stays where the stop left it");
    p.expect_refused(desk.press_move_home(true), "emergency stop", "Move home while stopped");
    p.expect(desk.press_release().empty(), "release");
    p.expect_refused(desk.press_reset_done(), "Move home first", "Reset done away from home");
    p.expect_refused(desk.press_move_home(false), "confirmation", "Move home unconfirmed");
    p.expect(robot.moves() == at_estop, "released and refused: still nothing moved");
    p.expect(desk.press_move_home(true).empty(), "Move home, confirmed");
    for (int i = 0; i < 6000; ++i) {
      s = desk.state();
      if (s["phase"] == "waiting_reset" && s["arm"]["at_home"] == true) break;
      std::this_thread::sleep_for(5ms);
    }
    p.expect(s["arm"]["at_home"] == true, "home after Move home");
    p.expect(robot.moves() > at_estop, "Move home moved the arm");
    p.expect(desk.press_reset_done().empty(), "Reset done after homing");
    p.await("waiting_reward");
    at_end = robot.moves();
    p.expect(desk.press_reward(0, true).empty(), "the reward");
    s = p.await("waiting_reset");  // the next episode's scene
    p.expect(s["arm"]["at_home"] == false, "the arm stays where the episode ended");
    p.expect(robot.moves() == at_end, "the reward click moved nothing");
    desk.stop();
  });

  // The actor's side; a failed step stops the desk, so the person's waits end too.
  const auto require = [&](bool ok, const char* what) {
    if (ok) return;
    desk.stop();
    person.join();
    for (const std::string& f : p.failed) FAIL_CHECK(f);
    FAIL(what);
  };
  require(prepare_scene(robot, desk, watchdog, 0), "the first scene was never ready");
  desk.running(0, 0.8);
  int periods = 0;
  const EpisodeResult stopped =
      run_episode(robot, *eye, *policy, suite.tasks[0].instruction, spec, limits, watchdog, desk, [&] {
        if (++periods == 3) {
          desk.press_estop("test");
          at_estop = robot.moves();
        }
        return false;
      });
  CHECK(stopped.aborted);
  CHECK(stopped.why == "emergency stop");
  require(prepare_scene(robot, desk, watchdog, 0), "the scene after the stop was never ready");
  desk.running(0, 0.8);
  const EpisodeResult done =
      run_episode(robot, *eye, *policy, suite.tasks[0].instruction, spec, limits, watchdog, desk, [] { return false; });
  CHECK_FALSE(done.aborted);
  CHECK(done.trajectory.steps.size() == 8);
  CHECK(desk.wait_reward(0, "/nowhere.mp4") == std::optional<bool>(true));
  CHECK_FALSE(prepare_scene(robot, desk, watchdog, 1));  // the person stopped the desk there
  person.join();
  for (const std::string& f : p.failed) FAIL_CHECK(f);
}

TEST_CASE("on the sim backend the Safety layer holds whatever the policy does, and the watchdog aborts") {
  const actor::Tabletop scene = actor::load_tabletop();
  const tasks::Suite& suite = compose_hard();
  SimRobot robot(scene, actor::EnvSpec{}, suite, suite.tasks[0], {0.0, 40});
  std::unique_ptr<View> eye = robot.view("third_person");
  auto policy = policy::Inference::from_checkpoint(std::string(LFH_SOURCE_DIR) + "/data/base_policy");
  Desk desk([&] { robot.stop(); });
  EpisodeSpec spec;
  spec.steps = 40;
  spec.view_size = 64;
  spec.relabel_every = 0;
  SafetyLimits box;  // a box below the start pose (z 0.5): the arm must come down into it and stay
  box.workspace_min = {-0.2, -0.25, 0.05};
  box.workspace_max = {0.2, 0.25, 0.3};
  box.max_step_m = 0.01;
  box.watchdog_s = 5;
  {
    Watchdog watchdog(std::chrono::duration<double>(box.watchdog_s), [&] { robot.stop(); });
    REQUIRE(robot.begin_episode().empty());
    double z_before = robot.state().ee_position[2];
    // A step-by-step check on what the robot reports: wrap the episode's view to sample the state.
    struct Probe : View {
      SimRobot& r;
      View& inner;
      std::vector<RobotState> seen;
      Probe(SimRobot& r, View& v) : r(r), inner(v) {}
      std::string name() const override { return inner.name(); }
      cv::Mat square(int size) override {
        seen.push_back(r.state());
        return inner.square(size);
      }
    } probe(robot, *eye);
    const EpisodeResult e =
        run_episode(robot, probe, *policy, suite.tasks[0].instruction, spec, box, watchdog, desk, [] { return false; });
    CHECK_FALSE(e.aborted);
    CHECK(e.trajectory.steps.size() == 40);
    CHECK(e.safety_clips > 0);  // the policy asked for more than the box and the step limit allow
    bool entered = false;
    for (const RobotState& s : probe.seen) {
      // Never more than the step limit (+ the controller's tracking) per period, never back up
      // out of the box once in it.
      CHECK(z_before - s.ee_position[2] < box.max_step_m + 0.01);
      z_before = s.ee_position[2];
      const bool inside = s.ee_position[2] <= box.workspace_max[2] + 0.01;
      if (entered) CHECK(inside);
      entered = entered || s.ee_position[2] <= box.workspace_max[2];
    }
    CHECK(entered);
  }
  {
    // A policy slower than the watchdog (its limit below one control period's inference here).
    SafetyLimits quick = box;
    quick.watchdog_s = 0.0001;
    Watchdog watchdog(std::chrono::duration<double>(quick.watchdog_s), [&] { robot.stop(); });
    REQUIRE(robot.home([] {}).empty());
    REQUIRE(robot.begin_episode().empty());
    const EpisodeResult e = run_episode(robot, *eye, *policy, suite.tasks[0].instruction, spec, quick, watchdog, desk,
                                        [] { return false; });
    CHECK(e.aborted);
    CHECK_THAT(e.why, Catch::Contains("watchdog"));
    CHECK(e.trajectory.steps.size() < 40);
  }
}

TEST_CASE("robot config: limits, backends and the franka backend's absence are named") {
  CHECK_THROWS_WITH(parse_config("robot: {safety: {workspace_min: [0, 0, 0.6]}}", "r.yaml"),
                    Catch::Contains("robot.safety.workspace_min"));
  CHECK_THROWS_WITH(parse_config("robot: {safety: {workspace_min: [0, 0]}}", "r.yaml"),
                    Catch::Contains("a list of 3 numbers"));
  CHECK_THROWS_WITH(parse_config("robot: {control_hz: 20}", "r.yaml"), Catch::Contains("10 Hz"));
  CHECK_THROWS_WITH(parse_config("robot: {backend: franka}", "r.yaml"), Catch::Contains("robot.scene_objects"));
  CHECK_THROWS_WITH(parse_config("robot: {k: 1}", "r.yaml"), Catch::Contains("robot.k"));
  const Config c = parse_config("robot: {backend: franka, scene_objects: [red cube], control_hz: 20}", "r.yaml");
  CHECK(c.robot.control_hz == 20);
  CHECK(parse_config(dump_config(c), "dump").robot.scene_objects == std::vector<std::string>{"red cube"});
  if (!have_franka())
    CHECK_THROWS_WITH(make_franka_robot({}), Catch::Contains("no libfranka") && Catch::Contains("Franka_DIR"));
}

TEST_CASE("a person who takes over drives the arm through the Safety layer; their steps are marked human",
          "[robot][hil]") {
  const actor::Tabletop scene = actor::load_tabletop();
  const tasks::Suite& suite = compose_hard();
  SimRobot robot(scene, actor::EnvSpec{}, suite, suite.tasks[0], {0.0, 12});
  std::unique_ptr<View> eye = robot.view("third_person");
  auto policy = policy::Inference::from_checkpoint(std::string(LFH_SOURCE_DIR) + "/data/base_policy");
  Desk desk([&] { robot.stop(); });
  desk.begin_group("g", suite.tasks[0].instruction, {-1});
  EpisodeSpec spec;
  spec.steps = 12;
  spec.view_size = 64;
  spec.relabel_every = 0;
  SafetyLimits limits;
  limits.watchdog_s = 5;
  Watchdog watchdog(5s, [&] { robot.stop(); });
  CHECK_THAT(desk.press_take_over(true), Catch::Contains("running episode"));  // not before an episode
  REQUIRE(robot.begin_episode().empty());
  desk.running(0, 1.2);
  int period = 0;
  // Periods 4-7: the person drives up (+z) with the gripper closed; from period 8 they give it back.
  const EpisodeResult e =
      run_episode(robot, *eye, *policy, suite.tasks[0].instruction, spec, limits, watchdog, desk, [&] {
        ++period;
        if (period == 4) CHECK(desk.press_take_over(true).empty());
        if (period >= 4 && period < 8) desk.human_command({{0.f, 0.f, 1.f}, true, "test"});
        if (period == 8) CHECK(desk.press_take_over(false).empty());
        return false;
      });
  REQUIRE(e.trajectory.steps.size() == 12);
  CHECK(e.human_steps == 4);
  for (int i = 0; i < 12; ++i) {
    const Step& s = e.trajectory.steps[i];
    INFO("step " << i);
    CHECK(s.human == (i >= 3 && i < 7));  // the callback runs before each period's decision
    CHECK(std::isfinite(s.logprob));
    if (s.human) CHECK(s.action == std::vector<float>{0.f, 0.f, 1.f, -1.f});
  }
  // The policy's density of a command far from its mean is lower than of its own samples.
  CHECK(e.trajectory.steps[4].logprob < e.trajectory.steps[1].logprob);
  // A person whose commands stop coming holds the arm still.
  REQUIRE(robot.home([] {}).empty());
  REQUIRE(robot.begin_episode().empty());
  desk.running(0, 1.2);
  CHECK(desk.press_take_over(true).empty());
  desk.human_command({{1.f, 0.f, 0.f}, false, "test"});
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(Desk::kHumanHoldS * 1000) + 100));
  const auto held = desk.intervention();
  REQUIRE(held);
  CHECK(held->delta == std::array<float, 3>{0.f, 0.f, 0.f});
}

TEST_CASE("a gamepad's events (evdev) take over, drive and give back", "[robot][hil]") {
  const fs::path dir = temp_dir("teleop");
  const std::string fifo = (dir / "event0").string();
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  Desk desk([] {});
  desk.begin_group("g", "pick up the red cube", {-1});
  desk.running(0, 10);
  Teleop pad(desk, {fifo});
  const int w = ::open(fifo.c_str(), O_WRONLY);
  REQUIRE(w >= 0);
  const auto send = [&](uint16_t type, uint16_t code, int32_t value) {
    input_event ev{};
    ev.type = type;
    ev.code = code;
    ev.value = value;
    REQUIRE(::write(w, &ev, sizeof ev) == static_cast<ssize_t>(sizeof ev));
  };
  const auto until = [&](auto ok) {
    for (int i = 0; i < 400 && !ok(); ++i) std::this_thread::sleep_for(5ms);
    return ok();
  };
  send(EV_KEY, BTN_SOUTH, 1);  // button 1: take over
  CHECK(until([&] { return desk.state()["intervening"] == true; }));
  send(EV_ABS, ABS_Y, -32768);  // the stick pushed fully up: forward (+x)
  send(EV_ABS, ABS_X, 0);       // centred left-right (inside the dead zone)
  send(EV_KEY, BTN_EAST, 1);    // button 2: close the gripper
  CHECK(until([&] {
    const auto c = desk.intervention();
    return c && c->delta[0] > 0.9f && c->close_gripper;
  }));
  const auto c = desk.intervention();
  REQUIRE(c);
  CHECK(std::abs(c->delta[1]) < 0.01f);
  CHECK(c->source == "gamepad");
  send(EV_KEY, BTN_SOUTH, 1);  // give it back
  CHECK(until([&] { return desk.state()["intervening"] == false; }));
  CHECK_FALSE(desk.intervention());
  CHECK(pad.events() >= 5);
  ::close(w);
  CHECK_THROWS_WITH(Teleop(desk, {(dir / "none").string()}),
                    Catch::Contains("robot.teleop_device") && Catch::Contains("cannot open"));
  fs::remove_all(dir);
}
