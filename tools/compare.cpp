// lfh-compare: a comparison's summary.md and plots from its run folder (run_comparison.sh's
// layout, tools/compare_load.hpp): the one place every figure of a comparison is computed, each
// with the one definition the summary states at its top, and the headline said as such.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>

#include "common/error.hpp"
#include "common/file_io.hpp"
#include "common/process.hpp"
#include "tools/compare_load.hpp"
#include "tools/compare_report.hpp"

namespace {

using namespace lfh;

struct Options {
  std::string run_dir, suite;
  compare::ReportOptions report;
  bool seeds_only = false, no_plots = false;
};

int body(int argc, char** argv) {
  CLI::App app{"lfh-compare: a comparison's summary.md and plots for one suite (also printed)"};
  Options o;
  app.add_option("--run-dir", o.run_dir, "the comparison's folder (runs/<experiment>)")->required();
  app.add_option("--suite", o.suite, "the suite (a folder of the run)")->required();
  app.add_option("--methods", o.report.methods, "methods to report, in this order")->required();
  app.add_option("--headline", o.report.headline, "the method the headline is about (default: the first lfh* one)");
  app.add_option("--last", o.report.last, "evaluations averaged into a run's final success")->check(CLI::Range(1, 100));
  app.add_option("--resamples", o.report.resamples, "bootstrap resamples")->check(CLI::Range(0, 100000));
  app.add_flag("--seeds-only", o.seeds_only,
               "bootstrap the seeds only (default: each resample also redraws every evaluation's per-task successes)");
  app.add_flag("--no-plots", o.no_plots, "write summary.md only");
  CLI11_PARSE(app, argc, argv);
  o.report.redraw = !o.seeds_only;

  const compare::Comparison c = compare::load_comparison(o.run_dir, o.suite, o.report.methods);
  const std::string md = compare::summary(c, o.report);
  const std::string dir = (std::filesystem::path(o.run_dir) / o.suite).string();
  std::filesystem::create_directories(dir);
  write_file_atomic(dir + "/summary.md", md, "lfh-compare");
  if (!o.no_plots) compare::plots(c, o.report);
  std::fputs(md.c_str(), stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-compare", body, argc, argv); }
