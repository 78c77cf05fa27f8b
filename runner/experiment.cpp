#include "runner/experiment.hpp"

#include <fmt/format.h>

#include <atomic>
#include <deque>
#include <mutex>
#include <thread>

#include "common/error.hpp"
#include "common/shutdown.hpp"
#include "runner/console.hpp"
#include "runner/stages.hpp"
#include "runner/train_run.hpp"

namespace lfh::runner {
namespace {

// A lane's unit of work: a run (trained, then its checkpoints evaluated) or the initial
// policy's evaluation on a suite.
struct Job {
  std::optional<Cell> run;
  std::string suite;  // an initial evaluation
  int seed = 0;
  std::string label() const {
    return run ? run->label : "the initial policy on " + suite + (seed ? " (seed " + std::to_string(seed) + ")" : "");
  }
};

class Queue {
 public:
  explicit Queue(std::deque<Job> jobs) : jobs_(std::move(jobs)) {}
  std::optional<Job> next() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (jobs_.empty() || shutdown::requested()) return std::nullopt;
    Job j = jobs_.front();
    jobs_.pop_front();
    return j;
  }
  void failed(const std::string& what) {
    std::lock_guard<std::mutex> lock(mutex_);
    failed_.push_back(what);
  }
  std::vector<std::string> failures() {
    std::lock_guard<std::mutex> lock(mutex_);
    return failed_;
  }

 private:
  std::mutex mutex_;
  std::deque<Job> jobs_;
  std::vector<std::string> failed_;
};

void do_job(const Context& ctx, const Job& j) {
  if (!j.run) {
    evaluate_init(ctx, j.suite, j.seed);
    return;
  }
  say(fmt::format("[{}/{}] {}", j.run->index + 1, cells(ctx.plan).size(), j.run->label));
  train_run(ctx, *j.run, ctx.inits.at(j.run->seed));
  if (ctx.plan.evaluate) evaluate_checkpoints(ctx, *j.run);
}

void lane(const Context& ctx, Queue& q) {
  while (const auto j = q.next()) {
    try {
      do_job(ctx, *j);
    } catch (const Interrupted&) {
      return;
    } catch (const std::exception& e) {
      say_warning(j->label() + " failed: " + e.what());
      q.failed(j->label());
    }
  }
}

// The jobs in the order lanes take them: with L lanes, the first L - 1 runs, then the initial
// evaluations (so that one lane evaluates while the others train), then the other runs.
std::deque<Job> jobs_of(const Context& ctx, const std::vector<Cell>& runs, bool initial) {
  std::deque<Job> inits, out;
  if (initial && ctx.plan.evaluate)
    for (const auto& suite : ctx.plan.suites) {
      if (ctx.plan.init == InitKind::Scratch)
        for (int seed : ctx.plan.seeds) inits.push_back({std::nullopt, suite, seed});
      else
        inits.push_back({std::nullopt, suite, 0});
    }
  const size_t before = std::min<size_t>(runs.size(), static_cast<size_t>(ctx.plan.lanes - 1));
  for (size_t i = 0; i < before; ++i) out.push_back({runs[i], "", 0});
  out.insert(out.end(), inits.begin(), inits.end());
  for (size_t i = before; i < runs.size(); ++i) out.push_back({runs[i], "", 0});
  return out;
}

}  // namespace

int run_experiment(Context& ctx, const RunOptions& o) {
  std::vector<Cell> runs = cells(ctx.plan);
  if (o.cell) {
    if (*o.cell >= runs.size())
      throw Error(fmt::format("run {} is past the plan's {} runs (0 … {}; lfh-experiment cells lists them)", *o.cell,
                              runs.size(), runs.size() - 1));
    runs = {runs[*o.cell]};
  }
  const int lanes = std::max(1, std::min<int>(ctx.plan.lanes, static_cast<int>(runs.size())));
  say(fmt::format("{} run(s), {} side by side", runs.size(), lanes));
  // The shared initial checkpoints first: every lane needs them.
  try {
    for (int seed : ctx.plan.seeds) ctx.inits[seed] = prepare_init(ctx, seed);
  } catch (const Interrupted&) {
    say("interrupted, stopping every process");
    return 130;
  }
  Queue q(jobs_of(ctx, runs, !o.cell));
  std::atomic<int> active{lanes};
  std::vector<std::thread> threads;
  for (int i = 0; i < lanes; ++i)
    threads.emplace_back([&] {
      lane(ctx, q);
      --active;
    });
  // The lanes stop their processes on a signal; this says so once, when it comes.
  bool said = false;
  while (active > 0) {
    if (shutdown::requested() && !said) {
      say("interrupted, stopping every process (the learners checkpoint)");
      said = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (auto& t : threads) t.join();
  if (shutdown::requested()) {
    if (!said) say("interrupted, stopping every process (the learners checkpoint)");
    return 130;
  }
  const auto failed = q.failures();
  if (o.report && !o.cell && !ctx.plan.methods.empty())
    for (const auto& suite : ctx.plan.suites) {
      try {
        report(ctx, suite);
      } catch (const Interrupted&) {
        return 130;
      }
    }
  if (!failed.empty()) {
    std::string list;
    for (const auto& f : failed) list += (list.empty() ? "" : ", ") + f;
    say_warning(list + " failed (their runs resume when the plan is started again); see " + ctx.run_dir +
                "/<suite>/summary.md for the rest");
    return 1;
  }
  if (o.cell)
    say("done: " + runs.front().label);
  else if (ctx.plan.methods.empty())
    say("done; the initial policy is " + ctx.inits.begin()->second);
  else
    say("done; see " + ctx.run_dir + "/" + ctx.plan.suites.front() + "/summary.md");
  return 0;
}

}  // namespace lfh::runner
