// lfh-bench intake: how many TrajectoryGroups per second one learner takes in. N writer
// processes publish full-size groups (K rollouts x T steps of S x S raw frames with proprio,
// actions, privileged state and JPEG-sized relabel frames, as an actor makes them) as fast as
// reliable flow control lets them. The receiver is the learner's own Inbox (decoding, the
// policy's shape check, its pending map), emptied as fast as it fills. Baseline, same run, same
// writers: a bare typed Reader that only decodes. Ratio = Inbox / bare (the cost of the
// learner's intake beyond the transport). With --recording the writers publish recorded groups
// (e.g. lfh-record of a sim actor) instead, at the recording's frame size.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <regex>
#include <thread>

#include "bench/bench.hpp"
#include "common/config.hpp"
#include "common/dds.hpp"
#include "common/error.hpp"
#include "common/log.hpp"
#include "common/process.hpp"
#include "common/read_recording.hpp"
#include "common/shutdown.hpp"
#include "common/subprocess.hpp"
#include "common/topics.hpp"
#include "learner/eval_book.hpp"
#include "learner/inbox.hpp"

namespace lfh::bench {
namespace {

using namespace std::chrono_literals;

struct Options {
  std::vector<int> writers = {1, 2, 4};
  std::vector<int> image_sizes = {64, 128};
  int k = 8;
  int steps = 40;
  double seconds = 6;
  std::string recording;  // publish these groups instead of synthetic ones
  int domain = 184;
  bool peer = false;  // internal: run as writer `id`
  int id = 0;
  int image_size = 64;  // the peer's
};

TransportConfig transport_on(int domain) {
  TransportConfig t;
  t.domain_id = static_cast<uint32_t>(domain);
  return t;
}

// One actor's group as the main job's actor makes it (sizes, not values, matter here).
TrajectoryGroup actor_sized_group(int k, int steps, int s) {
  std::mt19937 rng(7);
  const auto bytes = [&](size_t n) {
    std::vector<uint8_t> v(n);
    for (auto& b : v) b = static_cast<uint8_t>(rng());
    return v;
  };
  TrajectoryGroup g;
  g.experiment = "bench.intake";
  g.kind = GroupKind::Train;
  g.task_id = "heldout_compose/put_red_on_plate";
  g.instruction = "put the red cube on the plate";
  g.scene_objects = {"red cube", "green cube", "blue cube", "plate", "bowl"};
  for (int i = 0; i < k; ++i) {
    Trajectory t;
    for (int j = 0; j < steps; ++j) {
      Step st;
      st.frame = {static_cast<uint16_t>(s), static_cast<uint16_t>(s), 3, ImageEncoding::RawRgb8,
                  bytes(size_t(s) * s * 3)};
      st.proprio = {0.1f, 0.2f, 0.3f, 0.04f};
      st.action = {0.1f, -0.2f, 0.3f, 1.f};
      st.logprob = -1.5f;
      st.state.object_pose.assign(7 * g.scene_objects.size(), 0.5f);
      st.state.touching.assign(g.scene_objects.size(), 0);
      t.steps.push_back(std::move(st));
      if (j % 5 == 0) {  // the relabeler's frames: 128 px JPEG, ~6 KB each
        t.relabel_frames.push_back({128, 128, 3, ImageEncoding::Jpeg, bytes(6000)});
        t.relabel_frame_steps.push_back(static_cast<uint32_t>(j));
      }
    }
    t.termination = "timeout";
    t.final_state = t.steps.back().state;
    g.trajectories.push_back(std::move(t));
  }
  return g;
}

// What the writers publish: the recording's TrajectoryGroups (any kind, as TRAIN groups of this
// bench's experiment) or one synthetic actor-sized group.
std::vector<TrajectoryGroup> groups_to_send(const Options& o, int s) {
  if (o.recording.empty()) return {actor_sized_group(o.k, o.steps, s)};
  ReadFilter f;
  f.hindsight = false;
  Recorded r = read_recording(o.recording, f);
  if (r.groups.empty()) throw Error("bench intake: " + o.recording + " holds no TrajectoryGroup");
  for (auto& g : r.groups) {
    g.experiment = "bench.intake";
    g.kind = GroupKind::Train;
    g.policy_version = 0;  // the Inbox takes groups of its (version 0) policy only
  }
  return std::move(r.groups);
}

// The recording's policy frame size (every group of it must share one).
int recorded_frame_size(const std::vector<TrajectoryGroup>& groups) {
  for (const auto& g : groups)
    for (const auto& t : g.trajectories)
      if (!t.steps.empty()) return t.steps[0].frame.width;
  throw Error("bench intake: the recording's groups have no steps");
}

size_t mean_bytes(const std::vector<TrajectoryGroup>& groups) {
  size_t sum = 0;
  for (const auto& g : groups) sum += payload_bytes(g);
  return sum / groups.size();
}

// A writer: its groups in turn under fresh ids until SIGTERM.
int run_peer(const Options& o) {
  Domain d(transport_on(o.domain));
  Participant p(d, "bench.intake");
  Writer<TrajectoryGroup> w(p);
  std::vector<TrajectoryGroup> groups = groups_to_send(o, o.image_size);
  for (auto& g : groups) g.actor_id = "actor" + std::to_string(o.id);
  std::printf("ready %zu bytes per group\n", mean_bytes(groups));
  std::fflush(stdout);
  if (!w.wait_for_readers(1, 20s)) return 2;
  for (uint64_t n = 0; !shutdown::requested(); ++n) {
    TrajectoryGroup& g = groups[n % groups.size()];
    g.group_id = g.actor_id + "-" + std::to_string(n);
    try {
      w.write(g);
    } catch (const DdsError&) {
      if (!shutdown::requested()) throw;
    }
  }
  return 0;
}

struct Rate {
  double groups_s = 0, mb_s = 0;
};

// Counts what `take` delivers over o.seconds after the first group.
template <class Take>
Rate count(const Options& o, size_t group_bytes, Take&& take) {
  size_t n = 0;
  bool started = false;
  Clock::time_point first{}, deadline{};
  const auto give_up = Clock::now() + 30s;
  while (!shutdown::requested() && Clock::now() < give_up) {
    const size_t got = take();
    if (got && !started) {  // the first delivery opens the interval
      started = true;
      first = Clock::now();
      deadline = first + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
      continue;
    }
    n += got;
    if (started && Clock::now() >= deadline) break;
  }
  const double dt = std::chrono::duration<double>(Clock::now() - first).count();
  if (n == 0 || dt <= 0) throw Error("bench intake: no groups arrived within 30 s");
  return {n / dt, n * group_bytes / dt / 1e6};
}

Rate measure(const Options& o, int writers, int s, bool inbox, const std::string& self, const std::string& logs) {
  Domain d(transport_on(o.domain));
  Participant p(d, "bench.intake");
  Config c;
  c.experiment = "bench.intake";
  c.learner.max_version_lag = 1 << 30;
  policy::Architecture arch;
  arch.image_size = s;
  learner::EvalBook eval(0, 0, "");
  std::unique_ptr<learner::Inbox> box;
  std::unique_ptr<Reader<TrajectoryGroup>> bare;
  if (inbox)
    box = std::make_unique<learner::Inbox>(p, c, arch, eval);
  else
    bare = std::make_unique<Reader<TrajectoryGroup>>(p);
  std::vector<std::unique_ptr<Subprocess>> peers;
  for (int i = 0; i < writers; ++i) {
    std::vector<std::string> args{self,
                                  "intake",
                                  "--peer",
                                  "--id",
                                  std::to_string(i),
                                  "--domain",
                                  std::to_string(o.domain),
                                  "--image-size",
                                  std::to_string(s),
                                  "--k",
                                  std::to_string(o.k),
                                  "--steps",
                                  std::to_string(o.steps)};
    if (!o.recording.empty()) args.insert(args.end(), {"--recording", o.recording});
    peers.push_back(std::make_unique<Subprocess>(args, logs));
  }
  const size_t group_bytes = mean_bytes(groups_to_send(o, s));
  const Rate r = count(o, group_bytes, [&]() -> size_t {
    if (bare) return bare->take(100ms, 8).size();
    box->poll(0, 100ms);
    return box->take_groups(1 << 20).size();
  });
  for (auto& q : peers) q->signal(SIGTERM);
  for (auto& q : peers) q->wait(20s);
  return r;
}

int run(const Options& o) {
  log::init({"bench", "0", "warn", ""});
  shutdown::install_handlers();
  tune_allocator_for_large_samples();
  if (o.peer) return run_peer(o);
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string logs = std::filesystem::temp_directory_path() / ("lfh-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(logs);
  std::vector<int> sizes = o.image_sizes;
  if (o.recording.empty()) {
    std::printf(
        "lfh-bench intake: TrajectoryGroups/s into one learner's Inbox from N writer processes, vs a bare "
        "reader (same writers, same run); synthetic groups of K=%d, %d steps\n",
        o.k, o.steps);
  } else {
    const auto recorded = groups_to_send(o, 0);
    sizes = {recorded_frame_size(recorded)};
    std::printf(
        "lfh-bench intake: TrajectoryGroups/s into one learner's Inbox from N writer processes, vs a bare "
        "reader (same writers, same run); the %zu groups of %s (K=%zu)\n",
        recorded.size(), o.recording.c_str(), recorded[0].trajectories.size());
  }
  std::printf("%-6s %-8s %10s | %12s %10s | %12s %10s | %6s\n", "frame", "writers", "MB/group", "inbox grp/s", "MB/s",
              "bare grp/s", "MB/s", "ratio");
  for (int s : sizes)
    for (int w : o.writers) {
      if (shutdown::requested()) return 130;
      const double mb = mean_bytes(groups_to_send(o, s)) / 1e6;
      const Rate in = measure(o, w, s, true, self, logs);
      const Rate bare = measure(o, w, s, false, self, logs);
      std::printf("%-6d %-8d %10.2f | %12.1f %10.0f | %12.1f %10.0f | %6.2f\n", s, w, mb, in.groups_s, in.mb_s,
                  bare.groups_s, bare.mb_s, in.groups_s / bare.groups_s);
      std::fflush(stdout);
    }
  std::printf("ratio = inbox / bare reader (1.0: the learner's intake costs nothing beyond decoding)\n");
  return 0;
}

}  // namespace

void add_intake(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* c = app.add_subcommand("intake", "TrajectoryGroups/s one learner takes in from N writers, vs a bare reader");
  c->add_option("--writers", o->writers, "writer process counts")->delimiter(',');
  c->add_option("--image-sizes", o->image_sizes, "policy frame sizes")->delimiter(',');
  c->add_option("--k", o->k, "rollouts per group");
  c->add_option("--steps", o->steps, "control steps per rollout");
  c->add_option("--seconds", o->seconds, "measured interval per point");
  c->add_option("--recording", o->recording, "publish the TrajectoryGroups of this MCAP recording (its frame size)");
  c->add_option("--domain", o->domain, "DDS domain");
  c->add_flag("--peer", o->peer, "(internal) run as a writer");
  c->add_option("--id", o->id, "(internal) writer id");
  c->add_option("--image-size", o->image_size, "(internal) the writer's frame size");
  c->callback([o] {
    const int rc = run(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace lfh::bench
