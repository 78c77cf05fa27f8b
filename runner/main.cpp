// lfh-experiment: an experiment plan run, listed, or its method names explained.
//   lfh-experiment run PLAN [--experiment NAME] [--config FILE] [--runs DIR] [--set KEY=VALUE ...] [--run I]
//   lfh-experiment runs PLAN ...      the plan's runs, one per line (index, suite, method, seed)
//   lfh-experiment method [--sets] NAME ...   the settings a method name stands for, and where each comes from
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/error.hpp"
#include "common/process.hpp"
#include "common/shutdown.hpp"
#include "runner/console.hpp"
#include "runner/experiment.hpp"

namespace lfh::runner {
namespace {

namespace fs = std::filesystem;

struct PlanOptions {
  std::string plan, experiment, config, runs;
  int domain = -1;
  std::vector<std::string> sets;
};

void add_plan_options(CLI::App& c, PlanOptions& o) {
  c.add_option("plan", o.plan, "the plan: a YAML file (experiments/*.yaml)")->required()->check(CLI::ExistingFile);
  c.add_option("--experiment", o.experiment, "the experiment's name (default: the plan's, or its file name)");
  c.add_option("--config", o.config, "the experiment config every run starts from (default: the plan's)");
  c.add_option("--runs", o.runs, "the folder of experiment folders (default: the plan's, runs/)");
  c.add_option("--domain", o.domain, "overrides transport.domain_id for every process")->check(CLI::Range(0, 232));
  c.add_option("--set", o.sets, "KEY=VALUE on the plan (seeds=[1,2], lanes=1, settings.learner.steps=6)");
}

Plan plan_of(const PlanOptions& o, const MethodBook& book) {
  Plan p = load_plan(o.plan, o.sets, book, o.experiment, o.config);
  if (!o.runs.empty()) p.runs = o.runs;
  if (o.domain >= 0) p.domain = o.domain;
  return p;
}

std::string own_folder() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("lfh-experiment: cannot find its own binary (/proc/self/exe): " + ec.message());
  return exe.parent_path().string();
}

// The experiment folder: its config as the runs read it (before their own settings), the plan
// as given, the runner's own log.
void set_up(Context& ctx) {
  ctx.run_dir = ctx.plan.runs + "/" + ctx.plan.experiment;
  fs::create_directories(ctx.run_dir + "/logs");
  console_log_to(ctx.run_dir + "/logs/experiment.log");
  std::vector<Assignment> base = ctx.plan.settings;
  base.push_back({"experiment=" + ctx.plan.experiment, ctx.plan.file});
  if (ctx.plan.domain >= 0)
    base.push_back({"transport.domain_id=" + std::to_string(ctx.plan.domain), ctx.plan.file + ": domain"});
  const Config c = load_config(ctx.plan.config, base);
  ctx.config = ctx.run_dir + "/config.yaml";
  std::ofstream(ctx.config) << dump_config(c);
  fs::copy_file(ctx.plan.file, ctx.run_dir + "/plan.yaml", fs::copy_options::overwrite_existing);
  ctx.bin = own_folder();
  ctx.build = build_id(ctx.bin);
  say("build " + ctx.build + " (" + ctx.bin + ")");
  const bool side_by_side = ctx.plan.lanes > 1 && cells(ctx.plan).size() > 1;
  ctx.torch_threads = ctx.plan.torch_threads > 0 ? ctx.plan.torch_threads : side_by_side ? 1 : 2;
  ctx.domain = std::make_unique<Domain>(c.transport);
}

int body(int argc, char** argv) {
  CLI::App app{"lfh-experiment: run an experiment plan (experiments/*.yaml), list its runs, explain a method name"};
  app.require_subcommand(1);
  PlanOptions po;
  RunOptions ro;
  auto* run = app.add_subcommand("run", "run the plan: its runs side by side, supervised, evaluated, reported");
  add_plan_options(*run, po);
  int only = -1;
  run->add_option("--run", only, "only this run (its index in `lfh-experiment runs`; a Slurm array task)")
      ->check(CLI::NonNegativeNumber);
  bool no_report = false;
  run->add_flag("--no-report", no_report, "leave the reports out");
  PlanOptions lo;
  auto* list = app.add_subcommand("runs", "the plan's runs, one per line: index, suite, method, seed");
  add_plan_options(*list, lo);
  std::vector<std::string> names;
  auto* method = app.add_subcommand("method", "the settings each method name stands for");
  method->add_option("name", names, "method names (lfh-dec-fade-eta0.1)")->required();
  bool as_sets = false;
  method->add_flag("--sets", as_sets, "print only the KEY=VALUE assignments, one per line (for scripts)");
  CLI11_PARSE(app, argc, argv);

  const MethodBook book = MethodBook::load_default();
  if (method->parsed()) {
    for (const auto& n : names) {
      const Method m = book.resolve(n);
      if (as_sets) {
        for (const auto& s : m.sets) std::printf("%s\n", s.text.c_str());
        continue;
      }
      std::printf("%s:\n", n.c_str());
      for (const auto& s : m.sets) std::printf("  %-40s # %s\n", s.text.c_str(), s.origin.c_str());
    }
    return 0;
  }
  if (list->parsed()) {
    const Plan p = plan_of(lo, book);
    for (const auto& c : cells(p))
      std::printf("%zu\t%s\t%s\t%d\n", c.index, c.suite.c_str(), c.method_name.c_str(), c.seed);
    return 0;
  }
  shutdown::install_handlers();
  Context ctx;
  ctx.plan = plan_of(po, book);
  if (only >= 0) ro.cell = static_cast<size_t>(only);
  ro.report = !no_report;
  set_up(ctx);
  return run_experiment(ctx, ro);
}

}  // namespace
}  // namespace lfh::runner

int main(int argc, char** argv) {
  try {
    return lfh::runner::body(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lfh-experiment: %s\n", e.what());
    return 2;
  }
}
