// lfh-robot-actor: the lab actor. One arm (a Franka FR3, or the simulated tabletop behind the
// same interface) rolls K episodes of one instruction one after another with the learner's
// newest weights, a person judges each episode on the page or the terminal, and the K episodes
// are published as one TrajectoryGroup (no privileged state). Every episode and reward is on
// disk as soon as it exists (robot.dir), so a restart resumes the group where it was. The arm
// moves only when the person says so (robot.hpp): Reset done, or Move home / Recover.
#include <spdlog/spdlog.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "actor/env.hpp"
#include "actor/learner_verdict.hpp"
#include "actor/policy_source.hpp"
#include "actor/robot/episode.hpp"
#include "actor/robot/episode_store.hpp"
#include "actor/robot/franka_robot.hpp"
#include "actor/robot/live_views.hpp"
#include "actor/robot/page.hpp"
#include "actor/robot/sim_robot.hpp"
#include "actor/robot/teleop.hpp"
#include "actor/robot/terminal.hpp"
#include "common/config_check.hpp"
#include "common/dds.hpp"
#include "common/error.hpp"
#include "common/file_io.hpp"
#include "common/heartbeat.hpp"
#include "common/peer_watch.hpp"
#include "common/process.hpp"
#include "common/shutdown.hpp"
#include "common/topics.hpp"
#include "common/video.hpp"

namespace {

using namespace lfh;
using namespace std::chrono_literals;

struct Options {
  ProcessOptions process;
  int groups = 0;
  std::string checkpoint;
  bool sim_privileged = false;
};

robot::SafetyLimits safety_limits(const RobotConfig& r, double max_delta) {
  robot::SafetyLimits l;
  for (int k = 0; k < 3; ++k) {
    l.workspace_min[k] = r.safety.workspace_min[k];
    l.workspace_max[k] = r.safety.workspace_max[k];
  }
  l.max_delta_m = max_delta;
  l.max_step_m = r.safety.max_step_m;
  l.joint_margin_rad = r.safety.joint_margin_rad;
  l.watchdog_s = r.safety.watchdog_s;
  robot::check_limits(l);
  return l;
}

// A camera both the episode loop and the live views read (robot::Camera is thread-safe).
class SharedView : public robot::View {
 public:
  explicit SharedView(robot::View& v) : v_(v) {}
  std::string name() const override { return v_.name(); }
  cv::Mat square(int size) override { return v_.square(size); }

 private:
  robot::View& v_;
};

// The arm and its cameras: the policy camera for the episode loop, every camera for the live
// views. A "sim" camera is the simulated one (sim backend only).
struct Rig {
  std::unique_ptr<robot::Robot> arm;
  robot::SimRobot* sim = nullptr;
  std::vector<std::unique_ptr<robot::View>> cameras;
  robot::View* eye = nullptr;
  std::vector<std::unique_ptr<robot::View>> live;
  std::vector<std::string> scene_objects, fixture_joints;
};

Rig make_rig(const Config& c, const tasks::Suite& suite, const tasks::Task& task, int episode_steps) {
  Rig rig;
  const RobotConfig& r = c.robot;
  if (r.backend == "sim") {
    const actor::Tabletop scene = actor::load_tabletop(suite.scene);
    actor::EnvSpec spec;
    spec.image_size = c.policy.image_size;
    auto sim =
        std::make_unique<robot::SimRobot>(scene, spec, suite, task, robot::SimRobotOptions{r.sim_speed, episode_steps});
    rig.sim = sim.get();
    rig.scene_objects = sim->env().objects();
    rig.fixture_joints = sim->env().fixtures();
    rig.arm = std::move(sim);
  } else {
    robot::FrankaOptions f;
    f.host = r.franka.host;
    f.control_hz = r.control_hz;
    for (int k = 0; k < 3; ++k) f.base_to_table[k] = r.franka.base_to_table[k];
    rig.arm = robot::make_franka_robot(f);
    rig.scene_objects = r.scene_objects;
    rig.fixture_joints = r.fixtures;
  }
  for (const auto& [name, source] : std::vector<std::pair<std::string, std::string>>{
           {"third_person", r.cameras.third_person}, {"wrist", r.cameras.wrist}}) {
    if (source.empty()) continue;
    if (source == "sim") {
      if (!rig.sim)
        throw Error("robot.cameras." + name +
                    ": 'sim' is the simulated camera; the franka backend needs a device, URL or file");
      rig.cameras.push_back(rig.sim->view(name));
      rig.live.push_back(rig.sim->live_view(name));
    } else {
      rig.cameras.push_back(std::make_unique<robot::Camera>(robot::CameraSpec{name, source, r.cameras.stale_s, 5.0}));
      rig.live.push_back(std::make_unique<SharedView>(*rig.cameras.back()));
    }
    if (name == r.policy_camera) rig.eye = rig.cameras.back().get();
  }
  if (!rig.eye) throw Error("robot.policy_camera is '" + r.policy_camera + "', which robot.cameras does not give");
  return rig;
}

// The person's front-end: the page (its token printed and written for a launcher) or the terminal.
struct FrontEnd {
  std::unique_ptr<robot::Page> page;
  std::unique_ptr<robot::Terminal> terminal;
};

std::string page_token(const RobotConfig& rc) {
  if (rc.page_token_file.empty()) return robot::make_page_token();
  std::string t = read_file(rc.page_token_file, "robot.page_token_file");
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
  if (t.size() < 16)
    throw Error("robot.page_token_file " + rc.page_token_file + ": the token needs at least 16 characters, not " +
                std::to_string(t.size()));
  return t;
}

FrontEnd start_front_end(robot::Desk& desk, const RobotConfig& rc, const std::string& dir) {
  FrontEnd f;
  if (rc.reward != "web") {
    f.terminal = std::make_unique<robot::Terminal>(desk);
    return f;
  }
  const std::string token = page_token(rc);
  f.page = std::make_unique<robot::Page>(desk, rc.page_bind, rc.page_port, token);
  const std::vector<std::string> urls = robot::page_urls(f.page->address(), f.page->port(), token);
  for (const std::string& u : urls) spdlog::info("robot page: {}", u);
  // For a launcher or a test (port 0 takes any free one); the URL holds the token: owner only.
  std::ofstream(dir + "/page_port") << f.page->port() << "\n";
  write_file_atomic(dir + "/page_url", urls.front() + "\n", "lfh-robot-actor");
  ::chmod((dir + "/page_url").c_str(), 0600);
  return f;
}

// The person's video of an episode: the policy camera's frames, captioned.
void write_episode_video(const std::string& path, const robot::EpisodeResult& e, const std::string& instruction,
                         double hz) {
  Trajectory v;
  for (const Image& f : e.video) v.steps.push_back(Step{f, {}, {}, 0.f, {}});
  if (v.steps.empty()) return;
  video::write_video(path, v, {instruction, e.why}, static_cast<int>(std::lround(hz)), e.video[0].width);
}

int body(int argc, char** argv) {
  CLI::App app{"lfh-robot-actor: a lab arm's groups of K episodes, judged by a person, as TrajectoryGroups"};
  Options opt;
  ProcessOptions& po = opt.process;
  add_process_options(app, po);
  add_config_flag(app, po, "--backend", "robot.backend", "sim or franka");
  add_config_flag(app, po, "--reward", "robot.reward", "web (the page) or terminal (keys on stdin)");
  add_config_flag(app, po, "--port", "robot.page_port", "the page's port (0: any free one)");
  app.add_flag("--sim-privileged", opt.sim_privileged,
               "sim backend, rehearsals only: the groups carry the simulator's privileged state, so the oracle "
               "relabeler can stand in for the lab's VLM");
  app.add_option("--groups", opt.groups, "stop after this many groups (0: until SIGINT/SIGTERM)");
  app.add_option("--checkpoint", opt.checkpoint, "run this frozen checkpoint instead of the learner's weights");
  CLI11_PARSE(app, argc, argv);

  const Config config = start_process("actor", po);
  check_for_role(config, "robot");
  const RobotConfig& rc = config.robot;
  const std::string actor_id = "robot" + po.id;
  // The words a task may use: the tabletop's objects in simulation, the lab's list on a robot.
  const std::string suite_file = tasks::suite_path(config.actor.suite);
  const tasks::SceneVocabulary vocabulary = rc.backend == "sim"
                                                ? tasks::load_scene(tasks::suite_scene(suite_file)).vocabulary()
                                                : tasks::SceneVocabulary{rc.scene_objects, rc.fixtures};
  tasks::Suite suite = tasks::load_suite(suite_file, vocabulary);
  const auto it = std::find_if(suite.tasks.begin(), suite.tasks.end(),
                               [&](const tasks::Task& t) { return rc.task.empty() || t.id == rc.task; });
  if (it == suite.tasks.end()) throw Error("robot.task '" + rc.task + "' is not a task of suite '" + suite.name + "'");
  const tasks::Task task = *it;
  const int episode_steps = std::max(1, static_cast<int>(std::lround(rc.episode_s * rc.control_hz)));
  Rig rig = make_rig(config, suite, task, episode_steps);
  const robot::SafetyLimits limits = safety_limits(rc, actor::EnvSpec{}.controller.max_delta);
  const std::string dir = rc.dir.empty() ? "runs/" + config.experiment + "/robot" : rc.dir;
  robot::EpisodeStore store(dir);

  robot::Desk desk([&] { rig.arm->stop(); });
  FrontEnd front = start_front_end(desk, rc, dir);
  robot::LiveViews live(desk, std::move(rig.live), 256, rc.view_fps);
  std::unique_ptr<robot::Teleop> teleop;
  if (!rc.teleop_device.empty()) teleop = std::make_unique<robot::Teleop>(desk, robot::TeleopOptions{rc.teleop_device});
  // Every wait on the person ends when the process is asked to stop.
  std::atomic<bool> done{false};
  std::thread stopper([&] {
    while (!done && !shutdown::requested()) std::this_thread::sleep_for(100ms);
    desk.stop();
  });
  struct Join {
    std::atomic<bool>& done;
    std::thread& t;
    ~Join() {
      done = true;
      t.join();
    }
  } join_stopper{done, stopper};
  robot::Watchdog watchdog(std::chrono::duration<double>(limits.watchdog_s), [&] { rig.arm->stop(); });

  Domain domain(config.transport);
  Participant participant(domain, config.experiment);
  Heartbeat heartbeat(participant, config.experiment, "actor", actor_id);
  refuse_second_copy(participant, "actor", actor_id);
  actor::LearnerVerdict verdict(participant, actor_id);
  heartbeat.set_counter("robot", 1);  // a lab actor, one arm
  Writer<TrajectoryGroup> writer(participant);
  actor::PolicySourceOptions so{config.actor.device, opt.checkpoint, 1, 0, {}};
  so.while_waiting = [&verdict] { verdict.check(); };
  actor::PolicySource source(participant, heartbeat, so, config.experiment);
  robot::EpisodeSpec spec;
  spec.steps = episode_steps;
  spec.image_size = config.policy.image_size;
  spec.relabel_every = config.actor.relabel_every;
  spec.policy_camera = rc.policy_camera;
  if (opt.sim_privileged) {
    if (!rig.sim)
      throw Error("lfh-robot-actor: --sim-privileged is for the sim backend's rehearsals; a robot has none");
    spec.privileged = [&rig] { return rig.sim->privileged(); };
    spdlog::warn("--sim-privileged: groups carry the simulator's state (a rehearsal's oracle relabeler reads it)");
  }
  // The first render of each size makes its renderer (a simulated camera's OSMesa context):
  // now, not in the first period of the first episode, where it would trip a tight watchdog.
  for (int size : {spec.image_size, spec.view_size, spec.relabel_size}) rig.eye->square(size);
  spdlog::info("{}: task '{}' ('{}'), K={} episodes of {} periods at {} Hz, rewards by {}; episodes in {}",
               rig.arm->name(), task.id, task.instruction, rc.k, episode_steps, rc.control_hz, rc.reward, dir);

  int published = 0, episodes = 0, successes = 0, aborted = 0;
  uint64_t draw = 0;
  while ((opt.groups == 0 || published < opt.groups) && !shutdown::requested()) {
    heartbeat.set_state(ProcessState::Waiting);
    std::optional<robot::PendingGroup> g = store.pending();
    if (g && (g->task_id != suite.name + "/" + task.id || g->k != rc.k)) {
      spdlog::warn("the unfinished group {} in {} is of task {} with K={}, not this config's: set aside", g->group_id,
                   dir, g->task_id, g->k);
      store.published();
      g.reset();
    }
    desk.set_arm(robot::arm_status(*rig.arm));
    verdict.check();
    desk.idle("waiting for the learner's weights");
    if (!source.ready()) break;
    if (g) {
      // Its episodes keep their own behaviour log-probs, so the ratio stays exact when newer
      // weights roll the rest; the group keeps its first (oldest) version for the staleness rule.
      spdlog::info("resuming group {} ({} of {} episodes on disk; policy v{} now, the group's v{})", g->group_id,
                   store.episodes(), g->k, source.inference().version(), g->policy_version);
    } else {
      const uint64_t version = source.inference().version();
      g = robot::PendingGroup{actor_id + "-s" + std::to_string(config.actor.seed) + "-v" + std::to_string(version) +
                                  "-" + std::to_string(source.used()) + "-" + std::to_string(dds_time() / 1000000),
                              suite.name + "/" + task.id,
                              task.instruction,
                              version,
                              rc.k,
                              static_cast<uint64_t>(draw++ % static_cast<uint64_t>(suite.initial_states))};
      store.begin(*g);
    }
    std::vector<int> rewards(g->k, -1);
    for (int i = 0; i < store.episodes(); ++i)
      if (const auto l = store.label(i)) rewards[i] = *l;
    desk.begin_group(g->group_id, g->instruction, rewards);
    if (rig.sim) rig.sim->set_initial_state(static_cast<int>(g->initial_state));
    bool stopped = false;
    for (int i = store.episodes(); i < g->k && !stopped;) {
      if (!robot::prepare_scene(*rig.arm, desk, watchdog, i)) {
        stopped = true;
        break;
      }
      heartbeat.set_state(ProcessState::Running);
      desk.running(i, rc.episode_s);
      spec.noise_seed = std::hash<std::string>{}(g->group_id + "/" + std::to_string(i));
      robot::EpisodeResult e = run_episode(*rig.arm, *rig.eye, source.inference(), g->instruction, spec, limits,
                                           watchdog, desk, [] { return shutdown::requested(); });
      desk.set_arm(robot::arm_status(*rig.arm));
      if (e.aborted) {
        ++aborted;
        heartbeat.set_counter("episodes_aborted", aborted);
        store.abort_episode(i, e.trajectory, e.why);
        desk.note("episode " + std::to_string(i + 1) + " aborted (" + e.why + "): it is rolled again");
        spdlog::warn("episode {} of {} aborted: {}, the arm {} (kept in {}/aborted, never trained on)", i + 1,
                     g->group_id, e.why, rig.arm->at_home() ? "at its home pose" : "away from its home pose", dir);
        if (shutdown::requested()) stopped = true;
        continue;
      }
      store.save_episode(i, e.trajectory);
      write_episode_video(store.video_path(i), e, g->instruction, rc.control_hz);
      if (rig.sim)  // the rehearsal's scripted person reads the sim's verdict; no group carries it
        std::ofstream(store.episode_file(i, "sim_verdict")) << (rig.sim->verdict() ? 1 : 0) << "\n";
      spdlog::info("episode {}/{} of {} ended ({}, {} safety clips, {} steps by the person); waiting for its reward",
                   i + 1, g->k, g->group_id, e.why, e.safety_clips, e.human_steps);
      const std::optional<int> reward = desk.wait_reward(i, store.video_path(i));
      if (!reward) {
        stopped = true;
        break;
      }
      store.save_label(i, *reward);
      ++i;
    }
    if (stopped) break;
    const std::optional<std::vector<int>> final_rewards = desk.wait_publish();
    if (!final_rewards) break;
    TrajectoryGroup group;
    group.experiment = config.experiment;
    group.group_id = g->group_id;
    group.kind = GroupKind::Train;
    group.actor_id = actor_id;
    group.policy_version = g->policy_version;
    group.task_id = g->task_id;
    group.instruction = g->instruction;
    group.scene_objects = rig.scene_objects;
    group.fixture_joints = rig.fixture_joints;
    group.initial_state = g->initial_state;
    group.incarnation = process_incarnation();
    for (const auto& [k, v] : actor_shared_settings(config, true)) group.settings.push_back({k, v});
    int ok = 0;
    for (int i = 0; i < g->k; ++i) {
      store.save_label(i, (*final_rewards)[i]);  // a correction made on the page
      group.trajectories.push_back(store.load_episode(i));
      ok += group.trajectories.back().success;
    }
    group.created_ns = dds_time();
    writer.write(group);
    store.published();
    source.used_once();
    ++published;
    episodes += g->k;
    successes += ok;
    heartbeat.set_counter("groups", published);
    heartbeat.set_counter("episodes", episodes);
    heartbeat.set_counter("success_rate", double(successes) / episodes);
    spdlog::info("published group {} (policy v{}): {}/{} succeeded", group.group_id, group.policy_version, ok, g->k);
    desk.idle("published " + group.group_id);
  }
  heartbeat.set_state(ProcessState::Stopping);
  desk.stop();
  rig.arm->stop();
  writer.flush(30s);
  spdlog::info("done: {} groups published, {} episodes aborted; unfinished work stays in {}/pending", published,
               aborted, dir);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-robot-actor", body, argc, argv); }
