// lfh-compare: the statistics of a run_comparison.sh suite folder as a markdown section (and a
// seed-mean +- standard-error curve per method for the plots). What it reads:
//   RUN_DIR/SUITE/eval/init*.json                      the initial policy's evaluation (step 0)
//   RUN_DIR/SUITE/METHOD/seedK/eval/step_NNNNNN.json   frozen evaluations of each checkpoint
//   RUN_DIR/SUITE/METHOD/seedK/metrics.jsonl           what the relabels named (hindsight[])
// and the suite's instructions from its YAML (SUITE a name in tasks/suites, or a path).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "common/error.hpp"
#include "common/process.hpp"
#include "tools/compare_stats.hpp"

namespace fs = std::filesystem;
using namespace lfh;
using namespace lfh::compare;

namespace {

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw Error("lfh-compare: cannot read " + p.string());
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error("lfh-compare: " + p.string() + ": " + e.what());
  }
}

Eval eval_of(const fs::path& p) {
  const auto j = read_json(p);
  Eval e;
  try {
    for (const auto& [id, t] : j.at("result").at("tasks").items()) {
      const int k = t.at("successes").get<int>(), n = t.at("episodes").get<int>();
      e.tasks[id] = {k, n};
      e.successes += k;
      e.episodes += n;
    }
  } catch (const nlohmann::json::exception& ex) {
    throw Error("lfh-compare: " + p.string() + ": not an lfh-eval result: " + ex.what());
  }
  return e;
}

// step_000040.json -> 40
int step_of(const fs::path& p) {
  const std::string s = p.stem().string();
  if (s.rfind("step_", 0) != 0) return -1;
  try {
    return std::stoi(s.substr(5));
  } catch (const std::exception&) {
    return -1;
  }
}

struct MethodRuns {
  std::vector<SeedRun> runs;
  std::map<std::string, int> named;  // hindsight instruction -> times named (all seeds)
  int relabeled_rewards = 0, unsure = 0;
};

MethodRuns load_method(const fs::path& mdir, const std::map<int, Eval>& init) {
  MethodRuns m;
  if (!fs::is_directory(mdir)) return m;
  std::vector<fs::path> seeds;
  for (const auto& d : fs::directory_iterator(mdir))
    if (d.is_directory() && d.path().filename().string().rfind("seed", 0) == 0) seeds.push_back(d.path());
  std::sort(seeds.begin(), seeds.end());
  for (const auto& sd : seeds) {
    SeedRun r;
    r.seed = std::stoi(sd.filename().string().substr(4));
    const auto i = init.count(r.seed) ? init.find(r.seed) : init.find(-1);
    if (i != init.end()) r.evals[0] = i->second;
    if (fs::is_directory(sd / "eval"))
      for (const auto& f : fs::directory_iterator(sd / "eval"))
        if (f.path().extension() == ".json" && step_of(f.path()) > 0 && fs::file_size(f.path()) > 0)
          r.evals[step_of(f.path())] = eval_of(f.path());
    if (r.evals.size() > 1) m.runs.push_back(std::move(r));
    std::ifstream in(sd / "metrics.jsonl");
    int k = 0;
    if (fs::exists(sd / "config.yaml")) k = YAML::LoadFile((sd / "config.yaml").string())["actor"]["k"].as<int>(0);
    for (std::string line; std::getline(in, line);) {
      if (line.empty()) continue;
      const auto j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.contains("hindsight")) continue;
      for (const auto& h : j["hindsight"]) {
        ++m.named[h.value("hindsight", "")];
        m.unsure += h.value("unsure", 0);
        m.relabeled_rewards += k;
      }
    }
  }
  return m;
}

std::map<std::string, std::string> suite_instructions(const std::string& suite, const std::string& tasks_dir) {
  const std::string path = fs::exists(suite) ? suite : tasks_dir + "/suites/" + suite + ".yaml";
  std::map<std::string, std::string> out;
  try {
    const YAML::Node y = YAML::LoadFile(path);
    for (const auto& t : y["tasks"]) out[t.first.as<std::string>()] = t.second["instruction"].as<std::string>();
  } catch (const YAML::Exception& e) {
    throw Error("lfh-compare: suite " + path + ": " + e.what());
  }
  return out;
}

std::string fmt3(double x) { return std::isnan(x) ? "-" : fmt::format("{:.3f}", x); }

// Pooled successes / episodes of every seed's last evaluation, per task or in all.
std::pair<int, int> pooled_last(const std::vector<SeedRun>& runs, const std::string& task = "") {
  int k = 0, n = 0;
  for (const auto& r : runs) {
    const Eval& e = r.evals.rbegin()->second;
    if (task.empty()) {
      k += e.successes;
      n += e.episodes;
    } else if (e.tasks.count(task)) {
      k += e.tasks.at(task).first;
      n += e.tasks.at(task).second;
    }
  }
  return {k, n};
}

std::pair<int, int> pooled_init(const std::vector<SeedRun>& runs, const std::string& task) {
  const Eval& e = runs.front().evals.begin()->second;  // one initial policy for every seed (from a checkpoint)
  return e.tasks.count(task) ? e.tasks.at(task) : std::pair<int, int>{0, 0};
}

double rate(std::pair<int, int> kn) { return kn.second ? double(kn.first) / kn.second : NAN; }

void write_curve(const fs::path& out, const std::vector<SeedRun>& runs) {
  std::ofstream o(out);
  for (const auto& [step, m] : step_stats(runs)) {
    o << step << "\t" << m.mean << "\t" << m.mean - m.se << "\t" << m.mean + m.se << "\t" << m.n << "\n";
  }
}

int body(int argc, char** argv) {
  CLI::App app{"lfh-compare: statistics of a comparison's runs on one suite (markdown on stdout)"};
  std::string run_dir, suite, reference = "grpo", curves, tasks_dir = LFH_TASKS_DIR;
  std::vector<std::string> methods;
  int last = 3, resamples = 2000;
  app.add_option("--run-dir", run_dir, "run_comparison.sh's experiment folder")->required();
  app.add_option("--suite", suite, "the suite (a folder of the run)")->required();
  app.add_option("--methods", methods, "methods to report")->required();
  app.add_option("--reference", reference, "the method differences and ratios are taken against");
  app.add_option("--last", last, "evaluations averaged into a run's final success")->check(CLI::Range(1, 100));
  app.add_option("--resamples", resamples, "bootstrap resamples of the seeds")->check(CLI::Range(0, 100000));
  bool seeds_only = false;
  app.add_flag("--seeds-only", seeds_only,
               "bootstrap the seeds only (default: each resample also redraws every evaluation's per-task "
               "successes, the evaluation's noise)");
  app.add_option("--curves", curves, "write METHOD.se.tsv (step mean lo hi n) into this folder");
  CLI11_PARSE(app, argc, argv);

  const fs::path sdir = fs::path(run_dir) / suite;
  std::map<int, Eval> init;  // seed -> eval; -1: the one initial policy of every seed
  if (fs::is_directory(sdir / "eval"))
    for (const auto& f : fs::directory_iterator(sdir / "eval")) {
      const std::string n = f.path().stem().string();
      if (n == "init") init[-1] = eval_of(f.path());
      if (n.rfind("init_seed", 0) == 0) init[std::stoi(n.substr(9))] = eval_of(f.path());
    }
  std::map<std::string, MethodRuns> data;
  for (const auto& m : methods) data[m] = load_method(sdir / m, init);
  const auto instructions = suite_instructions(suite, tasks_dir);
  // Final figures only from finished runs: those evaluated at the last step any run reached.
  // The per-step table keeps every run.
  int last_step = 0;
  for (const auto& [m, d] : data)
    for (const auto& r : d.runs) last_step = std::max(last_step, r.evals.rbegin()->first);
  std::map<std::string, std::vector<SeedRun>> done;
  int in_progress = 0;
  for (const auto& [m, d] : data)
    for (const auto& r : d.runs) {
      if (r.evals.rbegin()->first == last_step)
        done[m].push_back(r);
      else
        ++in_progress;
    }
  const bool have_ref = !done[reference].empty();

  std::printf("## Statistics (lfh-compare)\n\n");
  std::printf(
      "Final success: per seed the mean of its last %d evaluations; mean ± standard error over seeds. "
      "Pooled: the successes of every seed's last evaluation, with the Wilson 95 %% interval. Paired: "
      "per-seed differences to %s (the methods share actor seeds), mean ± SE and the 95 %% t interval. "
      "Ratio: t_%s / t (the first step each seed-mean curve reaches %s's final success), with the "
      "5–95 %% range of a paired bootstrap over seeds (%d resamples%s; a resample where the method never "
      "reaches it counts 0).\n\n",
      last, reference.c_str(), reference.c_str(), reference.c_str(), resamples,
      seeds_only ? ""
                 : ", each also redrawing every evaluation's per-task successes from a binomial at the measured "
                   "rate: with one seed this is the evaluation's noise alone, not the spread over seeds");
  if (in_progress > 0)
    std::printf("Runs evaluated at step %d only; %d run(s) still in progress are left out of this table.\n\n",
                last_step, in_progress);
  std::printf(
      "| method | seeds | final, mean ± SE | pooled last eval (k/n, Wilson 95 %%) | paired Δ vs %s, "
      "mean ± SE [95 %% t] | per-seed Δ | ratio t_ref/t [bootstrap 5–95 %%] |\n",
      reference.c_str());
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& m : methods) {
    const auto& runs = done[m];
    if (runs.empty()) continue;
    std::vector<double> finals;
    for (const auto& r : runs) finals.push_back(final_success(r, last));
    const MeanSe f = mean_se(finals);
    const auto [k, n] = pooled_last(runs);
    const Interval w = wilson(k, n);
    std::string paired = "-", per_seed = "-", ratio = "-";
    if (have_ref && m != reference) {
      const Paired p = paired_difference(runs, done[reference], last);
      if (p.d.n > 0) {
        paired = fmt::format("{:+.3f} ± {:.3f} [{:+.3f}, {:+.3f}]", p.d.mean, p.d.se, p.ci.lo, p.ci.hi);
        per_seed.clear();
        for (size_t i = 0; i < p.seeds.size(); ++i)
          per_seed += fmt::format("{}s{}: {:+.3f}", i ? ", " : "", p.seeds[i], p.diffs[i]);
      }
      const Efficiency e = efficiency(runs, done[reference], last, resamples, 1, !seeds_only);
      if (e.t_ref > 0)
        ratio = (e.reached ? fmt::format("{:.2f} ({} / {})", e.ratio, e.t_ref, e.t_method)
                           : fmt::format("never reaches {:.3f}", e.target)) +
                (e.resamples ? fmt::format(" [{:.2f}–{:.2f}; never {:.0f} %]", e.q05, e.q95, 100 * e.never_frac) : "");
    }
    std::printf("| %s | %d | %s ± %s | %d/%d = %s [%s, %s] | %s | %s | %s |\n", m.c_str(), f.n, fmt3(f.mean).c_str(),
                fmt3(f.se).c_str(), k, n, fmt3(rate({k, n})).c_str(), fmt3(w.lo).c_str(), fmt3(w.hi).c_str(),
                paired.c_str(), per_seed.c_str(), ratio.c_str());
    if (!curves.empty()) write_curve(fs::path(curves) / (m + ".se.tsv"), runs);
  }
  // What a difference of pooled proportions can resolve at this many episodes.
  if (have_ref) {
    const auto [k, n] = pooled_last(done[reference]);
    if (n > 0) {
      const double p = rate({k, n});
      std::printf(
          "\nResolution: with %d episodes per method at the last evaluation and success near %.2f, the 95 %% "
          "half-width of a difference of two pooled rates is ±%.3f (episode noise only; the seeds' spread "
          "is in the paired column).\n",
          n, p, 1.96 * std::sqrt(2 * p * (1 - p) / n));
    }
  }

  // Per step: seed mean ± SE.
  std::set<int> steps;
  std::map<std::string, std::map<int, MeanSe>> per_step;
  for (const auto& m : methods) {
    per_step[m] = step_stats(data[m].runs);
    for (const auto& [s, x] : per_step[m]) steps.insert(s);
  }
  std::printf("\nSuccess per evaluated step, mean ± SE over seeds (n):\n\n| step |");
  for (const auto& m : methods)
    if (!data[m].runs.empty()) std::printf(" %s |", m.c_str());
  std::printf("\n|---|");
  for (const auto& m : methods)
    if (!data[m].runs.empty()) std::printf("---|");
  std::printf("\n");
  for (int s : steps) {
    std::printf("| %d |", s);
    for (const auto& m : methods) {
      if (data[m].runs.empty()) continue;
      const MeanSe x = per_step[m].count(s) ? per_step[m].at(s) : mean_se({});
      std::printf(" %s ± %s (%d) |", fmt3(x.mean).c_str(), fmt3(x.se).c_str(), x.n);
    }
    std::printf("\n");
  }

  // What transfers: held-out goals the method's relabels named, and those never named that share
  // a content word with a named one, against the reference on the same goals.
  std::printf(
      "\nWhat transfers (success at the last evaluation, pooled over seeds, against the initial policy; "
      "a goal counts as named when any seed's relabels named it):\n\n");
  std::printf(
      "| method | relabels | unsure share of hindsight rewards | goals named | Δ on named goals "
      "(method / %s) | goals never named, sharing a word | Δ on those (method / %s) |\n",
      reference.c_str(), reference.c_str());
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& m : methods) {
    const MethodRuns& d = data[m];
    if (done[m].empty() || d.named.empty()) continue;
    std::set<std::string> named_words;
    int relabels = 0;
    for (const auto& [g, c] : d.named) {
      relabels += c;
      for (const auto& w : content_words(g)) named_words.insert(w);
    }
    const auto delta = [&](const std::vector<SeedRun>& runs, const std::vector<std::string>& ids) {
      int k = 0, n = 0, k0 = 0, n0 = 0;
      for (const auto& id : ids) {
        const auto [a, b] = pooled_last(runs, id);
        k += a;
        n += b;
        const auto [c, e] = pooled_init(runs, id);
        k0 += c;
        n0 += e;
      }
      return rate({k, n}) - rate({k0, n0});
    };
    std::vector<std::string> named, sharing;
    for (const auto& [id, ins] : instructions) {
      bool is_named = false;
      for (const auto& [g, c] : d.named) is_named |= content_words(g) == content_words(ins);
      bool shares = false;
      for (const auto& w : content_words(ins)) shares |= named_words.count(w) > 0;
      if (is_named)
        named.push_back(id);
      else if (shares)
        sharing.push_back(id);
    }
    const auto both = [&](const std::vector<std::string>& ids) {
      if (ids.empty()) return std::string("-");
      return fmt::format("{:+.3f} / {}", delta(done[m], ids),
                         have_ref ? fmt::format("{:+.3f}", delta(done[reference], ids)) : "-");
    };
    const auto list = [](const std::vector<std::string>& ids) {
      std::string s;
      for (const auto& i : ids) s += (s.empty() ? "" : ", ") + i;
      return s.empty() ? std::string("none") : s;
    };
    std::printf("| %s | %d | %s | %s | %s | %s | %s |\n", m.c_str(), relabels,
                d.relabeled_rewards ? fmt::format("{:.3f}", double(d.unsure) / d.relabeled_rewards).c_str() : "-",
                list(named).c_str(), both(named).c_str(), list(sharing).c_str(), both(sharing).c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-compare", body, argc, argv); }
