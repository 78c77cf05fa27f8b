// What every stage of an experiment shares: the plan, where the binaries and the run folder
// are, the DDS domain the runner watches its processes' heartbeats on, and what its
// processes get in their environment.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/topics.hpp"
#include "runner/plan.hpp"

namespace lfh::runner {

struct Context {
  Plan plan;
  std::string bin;      // the lfh binaries (the runner's own folder)
  std::string run_dir;  // RUNS/EXPERIMENT
  std::string config;   // RUN_DIR/config.yaml: the plan's config with its settings (demos, SFT, init)
  int torch_threads = 2;
  std::unique_ptr<Domain> domain;
  std::map<int, std::string> inits;  // by seed: the initial checkpoint, made before the lanes start
  // The build a run is trained by: a hash of the binaries its processes run (build_id). A run
  // records it (RUN/build.json); one trained by another build is not continued, and lfh-compare
  // pairs only runs of one build.
  std::string build;

  std::string tool(const std::string& name) const { return bin + "/" + name; }
  // The environment of every process: its torch threads, and one thread for OpenMP and
  // llvmpipe (several libtorch processes and the renderer share the cores).
  std::vector<std::string> env() const;
};

// A hash (FNV-1a, 64 bits, hex) of the contents of lfh-learner, lfh-actor, lfh-relabeler and
// lfh-eval in `bin`: two runs with the same id ran the same code. Throws lfh::Error naming a
// binary it cannot read.
std::string build_id(const std::string& bin);

// Thrown by a stage that stopped because SIGINT/SIGTERM asked the runner to (its processes
// stopped cleanly first).
struct Interrupted {};

// An exclusive flock(2) on a file, held for the object's life: two runners working on one
// experiment folder take turns on a run, an evaluation or the shared initial policy.
class FileLock {
 public:
  explicit FileLock(const std::string& path);  // waits (saying so) while another holds it; throws Interrupted
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace lfh::runner
