// lfh-relabeler: answers every TRAIN group of its experiment with one HindsightGroup (serve,
// the default), or measures a backend against the sim's privileged-state truth on a
// recording (evaluate).
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "common/data_files.hpp"
#include "common/video.hpp"
#include "common/dds.hpp"
#include "common/error.hpp"
#include "common/heartbeat.hpp"
#include "common/process.hpp"
#include "common/read_recording.hpp"
#include "common/shutdown.hpp"
#include "common/topics.hpp"
#include "relabeler/evaluate.hpp"
#include "relabeler/openai.hpp"
#include "relabeler/oracle.hpp"
#include "relabeler/rules.hpp"
#include "relabeler/service.hpp"

namespace {

using namespace lfh;
using namespace std::chrono_literals;

std::unique_ptr<relabeler::Backend> make_backend(const Config& c) {
  if (c.relabeler.backend == "oracle")
    return std::make_unique<relabeler::OracleBackend>(
        tasks::load_thresholds(data_dir(DataKind::Tasks) + "/predicates.yaml"), c.relabeler.oracle, c.relabeler.seed,
        c.relabeler.prompt);
  if (c.relabeler.backend == "openai")
    return std::make_unique<relabeler::OpenAiBackend>(c.relabeler.openai, c.relabeler.prompt);
  throw Error("relabeler: unknown backend '" + c.relabeler.backend + "'");
}

void log_stats(const relabeler::ServiceStats& s, Heartbeat& hb) {
  std::string outcomes;
  for (const auto& [k, v] : s.outcomes) {
    outcomes += (outcomes.empty() ? "" : ", ") + k + " " + std::to_string(v);
    hb.set_counter(k, static_cast<double>(v));
  }
  hb.set_counter("groups", static_cast<double>(s.submitted));
  hb.set_counter("queue_depth", static_cast<double>(s.queue_depth));
  hb.set_counter("dropped", static_cast<double>(s.dropped));
  hb.set_counter("queries", static_cast<double>(s.queries));
  hb.set_counter("latency_p50_s", s.latency_p50);
  hb.set_counter("latency_p90_s", s.latency_p90);
  spdlog::info(
      "groups {} answered {} | {} | queue {} in flight {} dropped {} | latency p50 {:.3f} p90 {:.3f} p99 "
      "{:.3f} s | queries {}",
      s.submitted, s.answered, outcomes.empty() ? "-" : outcomes, s.queue_depth, s.in_flight, s.dropped, s.latency_p50,
      s.latency_p90, s.latency_p99, s.queries);
}

// The anchor's rollout captioned with g and g' (and both rewards), like the paper's figure.
void write_hindsight_video(const std::string& dir, const HindsightGroup& h, const TrajectoryGroup& g) {
  if (h.anchor_index < 0 || h.anchor_index >= static_cast<int>(g.trajectories.size())) return;
  const auto& t = g.trajectories[h.anchor_index];
  char r[64];
  std::snprintf(r, sizeof r, "R = %.0f, hindsight R = %.1f", t.reward, h.rewards.at(h.anchor_index));
  try {
    video::write_video(dir + "/" + g.group_id + ".mp4", t, {"g:  " + g.instruction, "g': " + h.instruction, r});
  } catch (const std::exception& e) {
    spdlog::warn("hindsight video for {}: {}", g.group_id, e.what());
  }
}

int serve(const Config& config, const std::string& id, int video_every, const std::string& video_dir) {
  auto backend = make_backend(config);
  const relabeler::Rules rules = relabeler::rules_from(config.relabeler);
  Domain domain(config.transport);
  Participant participant(domain, config.experiment);
  Heartbeat heartbeat(participant, config.experiment, "relabeler", id);
  Reader<TrajectoryGroup> groups(participant);
  Writer<HindsightGroup> answers(participant);
  std::atomic<int> relabeled{0};
  if (video_every > 0) std::filesystem::create_directories(video_dir);
  relabeler::Service service(
      *backend, rules, config.relabeler.concurrency, config.relabeler.queue, "relabeler" + id,
      [&](const HindsightGroup& h, const TrajectoryGroup& g) {
        answers.write(h);
        if (video_every > 0 && h.status == HindsightStatus::Relabeled && relabeled++ % video_every == 0)
          write_hindsight_video(video_dir, h, g);
      });
  spdlog::info("relabeling TRAIN groups of experiment '{}': mode {}, selection {} (eta {}), backend {}, concurrency {}",
               config.experiment, config.relabeler.mode, config.relabeler.selection, config.relabeler.eta,
               backend->name(), config.relabeler.concurrency);
  heartbeat.set_state(ProcessState::Running);
  auto last = std::chrono::steady_clock::now();
  uint64_t last_answered = 0, foreign = 0;
  while (!shutdown::requested()) {
    for (auto& g : groups.take(200ms, 16)) {
      if (g.experiment != config.experiment) {
        if (++foreign == 1 || foreign % 100 == 0)
          spdlog::error("group {} belongs to experiment '{}', not '{}': not relabeled (a stray publisher?); {} so far",
                        g.group_id, g.experiment, config.experiment, foreign);
        heartbeat.set_counter("foreign", static_cast<double>(foreign));
        continue;
      }
      if (g.kind == GroupKind::Train) service.submit(std::move(g));
    }
    if (std::chrono::steady_clock::now() - last > 10s) {
      const auto s = service.stats();
      if (s.answered != last_answered || s.queue_depth) log_stats(s, heartbeat);
      last_answered = s.answered;
      last = std::chrono::steady_clock::now();
    }
  }
  heartbeat.set_state(ProcessState::Stopping);
  service.stop();
  log_stats(service.stats(), heartbeat);
  answers.flush(std::chrono::seconds(10));
  return 0;
}

int body(int argc, char** argv) {
  CLI::App app{"lfh-relabeler: hindsight relabeling of low-reward rollout groups"};
  app.fallthrough();  // before the subcommands: process options (--log-file ...) also after one
  ProcessOptions po;
  add_process_options(app, po);
  app.add_subcommand("serve", "relabel the experiment's TRAIN groups over DDS (the default)");
  auto* ev = app.add_subcommand("evaluate", "score the configured backend against privileged-state truth");
  std::string recording, out;
  ev->add_option("--recording", recording, "MCAP recording of sim TrajectoryGroups")->required();
  ev->add_option("--out", out, "also write the report as JSON here");
  std::string video_dir;
  int video_every = 0;
  app.add_option("--video-every", video_every,
                 "write the anchor's rollout, captioned with g and g', every N relabeled groups");
  app.add_option("--video-dir", video_dir,
                 "where the hindsight videos go (default runs/<experiment>/hindsight_videos)");
  add_config_flag(app, po, "--mode", "relabeler.mode", "lfh, rephrase-only, reward-only or random-reward");
  add_config_flag(app, po, "--selection", "relabeler.selection", "threshold, all or random");
  add_config_flag(app, po, "--eta", "relabeler.eta", "threshold selection: groups with mean reward below eta");
  app.require_subcommand(0, 1);
  CLI11_PARSE(app, argc, argv);
  const Config config = start_process("relabeler", po);
  if (*ev) {
    auto backend = make_backend(config);
    relabeler::OracleBackend truth(tasks::load_thresholds(data_dir(DataKind::Tasks) + "/predicates.yaml"),
                                   OracleConfig{}, config.relabeler.seed);
    ReadFilter f;
    f.hindsight = false;
    Recorded r = read_recording(recording, f);
    if (r.problem) spdlog::warn("{}: {}; evaluating the {} groups before it", recording, *r.problem, r.groups.size());
    if (r.groups.empty()) throw Error(recording + ": no TrajectoryGroups: nothing to evaluate the backend on");
    const auto report = relabeler::evaluate(r.groups, *backend, truth, config.relabeler.seed);
    const auto j = relabeler::to_json(report);
    std::cout << relabeler::to_text(report);
    if (!out.empty()) {
      std::ofstream o(out);
      o << j.dump(2) << "\n";
    }
    return 0;
  }
  if (video_dir.empty()) video_dir = "runs/" + config.experiment + "/hindsight_videos";
  return serve(config, po.id, video_every, video_dir);
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-relabeler", body, argc, argv); }
