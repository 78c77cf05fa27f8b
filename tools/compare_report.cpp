#include "tools/compare_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>
#include <set>

#include "common/error.hpp"
#include "common/plot.hpp"
#include "tasks/grammar.hpp"

namespace fs = std::filesystem;

namespace lfh::compare {
namespace {

std::string f3(double x) { return std::isfinite(x) ? fmt::format("{:.3f}", x) : "-"; }

// "0.250 ± 0.071", or with one seed "0.250 (1 seed)": a spread needs two.
std::string pm(const MeanSe& m) {
  if (m.n == 0 || !std::isfinite(m.mean)) return "-";
  return m.n < 2 ? fmt::format("{:.3f} (1 seed)", m.mean) : fmt::format("{:.3f} ± {:.3f}", m.mean, m.se);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : s) {
    if (ch == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

bool has_runs(const Comparison& c, const std::string& m) {
  const MethodData* d = c.find(m);
  return d && !d->runs.empty();
}

std::vector<SeedRun> seed_runs(const MethodData& d) {
  std::vector<SeedRun> v;
  for (const auto& r : d.runs) v.push_back(r.run);
  return v;
}

// The last step any run of the report was evaluated at: a run evaluated there is finished.
int last_step(const Comparison& c) {
  int s = 0;
  for (const auto& d : c.methods)
    for (const auto& r : d.runs) s = std::max(s, r.run.evals.rbegin()->first);
  return s;
}

std::vector<SeedRun> finished(const MethodData* d, int last) {
  std::vector<SeedRun> v;
  if (!d) return v;
  for (const auto& r : d->runs)
    if (r.run.evals.rbegin()->first == last) v.push_back(r.run);
  return v;
}

// The area under a seed-mean curve: the mean success over every evaluation after step 0.
double area(const std::vector<SeedRun>& runs) {
  double s = 0;
  int n = 0;
  for (const auto& [step, m] : mean_curve(runs))
    if (step > 0) {
      s += m;
      ++n;
    }
  return n ? s / n : NAN;
}

double mean_kept(const MethodData& d) {
  double s = 0;
  int n = 0;
  for (const auto& r : d.runs)
    for (const auto& [step, k] : r.kept) {
      s += k;
      ++n;
    }
  return n ? s / n : NAN;
}

// The goals of the suite, parsed, by task id.
std::map<std::string, tasks::Goal> suite_goals(const Comparison& c) {
  std::map<std::string, tasks::Goal> g;
  for (const auto& t : c.suite.tasks) g[t.id] = t.goal;
  return g;
}

std::optional<tasks::Goal> parsed(const std::string& instruction, const tasks::SceneVocabulary& scene) {
  try {
    return tasks::parse(instruction, scene);
  } catch (const Error&) {
    return std::nullopt;  // a free-text relabel (a VLM's) names no goal of the grammar
  }
}

std::string relabels_in_suite(const Comparison& c, const MethodData& d) {
  const auto goals = suite_goals(c);
  int all = 0, inside = 0;
  for (const auto& r : d.runs)
    for (const auto& g : r.relabels) {
      ++all;
      const auto p = parsed(g, c.scene);
      if (p && std::any_of(goals.begin(), goals.end(), [&](const auto& kv) { return kv.second == *p; })) ++inside;
    }
  return all ? fmt::format("{}/{} ({:.0f} %)", inside, all, 100.0 * inside / all) : "-";
}

std::string ratio_quantiles(const MethodData& d) {
  std::array<std::vector<double>, 3> q;
  for (const auto& r : d.runs)
    for (const auto& s : r.ratio_q)
      for (int i = 0; i < 3; ++i) q[i].push_back(s[i]);
  if (q[0].empty()) return "-";
  std::string out;
  for (int i = 0; i < 3; ++i) {
    auto& v = q[i];
    std::sort(v.begin(), v.end());
    out += fmt::format("{}{:.2f}", i ? " / " : "", v[v.size() / 2]);  // the median over the steps
  }
  return out;
}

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

double rate(std::pair<int, int> kn) { return kn.second ? double(kn.first) / kn.second : NAN; }

// Successes and episodes of initial-policy evaluations (by seed), of all tasks or one.
std::pair<int, int> pooled_init(const std::map<int, Eval>& init, const std::string& task = "") {
  int k = 0, n = 0;
  for (const auto& [seed, e] : init) {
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

std::pair<int, int> init_of(const Comparison& c, const std::string& task = "") { return pooled_init(c.init, task); }

// One method's figures, every one of them by the definitions at the top of the summary.
struct Row {
  std::string method, reference;
  MeanSe final;
  double area = NAN, kept = NAN;
  Paired paired;
  Efficiency eff;
  bool against_ref = false;
  std::vector<std::string> unpaired;  // "s2 (build a / build b)": seeds left out of the pairing
};

// The runs of `method` and `reference` that may be set against each other: a seed whose two runs
// were trained by different builds is left out of both (a seed does not reproduce across builds),
// and said in `unpaired`. Runs without a recorded build pair with each other only.
void same_build(std::vector<SeedRun>& method, std::vector<SeedRun>& reference, std::vector<std::string>& unpaired) {
  std::map<int, std::string> ref_build;
  for (const auto& r : reference) ref_build[r.seed] = r.build;
  std::set<int> drop;
  for (const auto& r : method) {
    const auto it = ref_build.find(r.seed);
    if (it != ref_build.end() && it->second != r.build) {
      drop.insert(r.seed);
      unpaired.push_back(fmt::format("s{} (build {} / {})", r.seed, r.build.empty() ? "unrecorded" : r.build,
                                     it->second.empty() ? "unrecorded" : it->second));
    }
  }
  const auto gone = [&](const SeedRun& r) { return drop.count(r.seed) > 0; };
  method.erase(std::remove_if(method.begin(), method.end(), gone), method.end());
  reference.erase(std::remove_if(reference.begin(), reference.end(), gone), reference.end());
}

Row row_of(const Comparison& c, const ReportOptions& o, const std::string& m, int last) {
  Row r;
  r.method = m;
  r.reference = reference_for(m, c);
  const auto runs = finished(c.find(m), last);
  std::vector<double> finals;
  for (const auto& s : runs) finals.push_back(final_success(s, o.last));
  r.final = mean_se(finals);
  r.area = area(runs);
  r.kept = mean_kept(*c.find(m));
  auto ref = finished(c.find(r.reference), last);
  if (r.reference != m && !ref.empty()) {
    auto mine = runs;
    same_build(mine, ref, r.unpaired);
    r.against_ref = !mine.empty() && !ref.empty();
    if (r.against_ref) {
      r.paired = paired_difference(mine, ref, o.last);
      r.eff = efficiency(mine, ref, o.last, o.resamples, 1, o.redraw);
    }
  }
  return r;
}

std::string ratio_text(const Efficiency& e) {
  if (e.t_ref <= 0)
    return e.target > 0 ? "undefined (the reference never reached its own final)" : "undefined (reference final 0)";
  std::string s = e.reached ? fmt::format("{:.2f} ({} / {})", e.ratio, e.t_ref, e.t_method)
                            : fmt::format("never reaches {:.3f}", e.target);
  if (e.resamples) s += fmt::format(" [{:.2f}–{:.2f}; never {:.0f} %]", e.q05, e.q95, 100 * e.never_frac);
  return s;
}

std::string paired_text(const Paired& p) {
  if (p.d.n == 0) return "-";
  if (p.d.n < 2) return fmt::format("{:+.3f} (1 seed)", p.d.mean);
  return fmt::format("{:+.3f} ± {:.3f} [{:+.3f}, {:+.3f}]", p.d.mean, p.d.se, p.ci.lo, p.ci.hi);
}

std::string per_seed_text(const Paired& p) {
  std::string s;
  for (size_t i = 0; i < p.seeds.size(); ++i) s += fmt::format("{}s{}: {:+.3f}", i ? ", " : "", p.seeds[i], p.diffs[i]);
  return s.empty() ? "-" : s;
}

std::string headline(const Comparison& c, const ReportOptions& o, const std::vector<Row>& rows) {
  const std::string h = headline_method(o);
  const auto it = std::find_if(rows.begin(), rows.end(), [&](const Row& r) { return r.method == h; });
  if (it == rows.end()) return "**Headline**: no finished run of " + h + " yet.";
  const Row& r = *it;
  if (!r.against_ref)
    return "**Headline**: " + h + ": final success " + pm(r.final) + "; no " + r.reference + " run " +
           (r.unpaired.empty() ? "to set it against yet." : "of the same build to set it against.");
  const auto ref_row = std::find_if(rows.begin(), rows.end(), [&](const Row& x) { return x.method == r.reference; });
  int above = 0;
  for (double d : r.paired.diffs) above += d > 0;
  std::string s = fmt::format(
      "**Headline**: {} against {}, {} seed(s): sample-efficiency ratio {}; final success {} against {} (paired Δ {}, "
      "{} of {} seeds above).",
      h, r.reference, r.final.n, ratio_text(r.eff), pm(r.final), ref_row != rows.end() ? pm(ref_row->final) : "-",
      paired_text(r.paired), above, r.paired.d.n);
  if (r.final.n < 2)
    s += " With one seed the interval is the evaluation's noise alone, not the spread over seeds, and says nothing "
         "of how another seed would come out; the multi-seed result of this comparison is in docs/RESULTS.md.";
  (void)c;
  return s;
}

// Where the evaluations started: the states runs train from, others, or a mix (which is said).
std::string states_text(const Comparison& c) {
  if (c.states == std::set<std::string>{"held-out"})
    return "seeded initial states no run trains from (the suite's after its first initial_states)";
  if (c.states.size() > 1)
    return "a mix of initial states (some evaluations from the ones runs train from, some not: their figures are "
           "not alike)";
  return "the suite's seeded initial states, the ones runs also train from";
}

std::string definitions(const Comparison& c, const ReportOptions& o) {
  int per_task = 0;
  for (const auto& d : c.methods)
    for (const auto& r : d.runs)
      for (const auto& [step, e] : r.run.evals)
        if (step > 0 && !e.tasks.empty()) per_task = e.tasks.begin()->second.second;
  return fmt::format(
      "How every figure below is defined (lfh-compare computes them all):\n\n"
      "- Evaluation: the frozen policy's mean action, {} episode(s) per task from {}.\n"
      "- A run's final success: the mean of its last {} evaluations after step 0 (fewer where it has fewer).\n"
      "- A method's final success: the mean over its seeds ± the standard error over seeds (a spread needs two "
      "seeds: one seed says so). Only runs evaluated at the last step any run reached count; runs in progress are "
      "in the per-step table.\n"
      "- Reference: GRPO with the method's dual-clip and noise options when that is in the report (like for like), "
      "else plain grpo.\n"
      "- Paired Δ: per seed the method's final minus its reference's (the methods share actor seeds), mean ± SE "
      "and the 95 % t interval.\n"
      "- Sample-efficiency ratio: t_ref / t, where t is the first evaluated step at which a seed-mean curve "
      "reaches the reference's final success; the 5–95 % range of a paired bootstrap over seeds ({} resamples{}); "
      "a resample where the method never reaches it counts 0.\n"
      "- Area: the mean of the seed-mean curve over every evaluation after step 0.\n"
      "- Groups kept: the share of a step's groups with a reward spread (the ones GRPO learns from), mean over "
      "steps and seeds.\n"
      "- Relabels naming a goal of the suite: of every hindsight instruction the relabeler gave, those that parse "
      "to a goal of the suite.\n"
      "- Hindsight r~ q10 / q50 / q90: the hindsight ratio's quantiles, each the median over the steps with "
      "hindsight groups.\n",
      per_task, states_text(c), o.last, o.resamples,
      o.redraw ? ", each also redrawing every evaluation's per-task successes from a binomial at the measured rate"
               : "");
}

std::string main_table(const Comparison& c, const ReportOptions& o, const std::vector<Row>& rows, int last) {
  std::string s =
      "| method | seeds | final success | area | groups kept | reference | paired Δ vs reference [95 % t] | per-seed "
      "Δ | ratio t_ref / t [bootstrap 5–95 %] | relabels naming a suite goal | hindsight r~ q10 / q50 / q90 |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    const MethodData& d = *c.find(r.method);
    s += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", r.method, r.final.n, pm(r.final),
                     f3(r.area), std::isfinite(r.kept) ? fmt::format("{:.2f}", r.kept) : "-", r.reference,
                     r.against_ref ? paired_text(r.paired) : "-", r.against_ref ? per_seed_text(r.paired) : "-",
                     r.against_ref ? ratio_text(r.eff) : "-", relabels_in_suite(c, d), ratio_quantiles(d));
  }
  std::set<std::string> refs;
  for (const Row& r : rows) refs.insert(r.reference);
  s += "\n";
  for (const Row& r : rows) {
    if (r.unpaired.empty()) continue;
    s += r.method + ": not paired with " + r.reference +
         " where the two runs of a seed were trained by different "
         "builds (a seed does not reproduce across builds):";
    for (const auto& u : r.unpaired) s += " " + u;
    s += ".\n";
  }
  for (const auto& ref : refs) {
    const auto runs = finished(c.find(ref), last);
    if (runs.empty()) {
      s += "No finished " + ref + " run yet: no reference for the methods set against it.\n";
      continue;
    }
    std::vector<double> finals;
    for (const auto& r : runs) finals.push_back(final_success(r, o.last));
    const double target = mean_se(finals).mean;
    const int t = target > 0 ? first_reach(mean_curve(runs), target) : -1;
    s += t > 0 ? fmt::format("{}'s final success {:.4f}, first reached by its seed-mean curve at step {}.\n", ref,
                             target, t)
               : fmt::format("{}'s final success is {:.4f}: the ratio against it is undefined.\n", ref, target);
  }
  return s;
}

std::string resolution(const Comparison& c, const std::string& ref, int last) {
  const auto [k, n] = pooled_last(finished(c.find(ref), last));
  if (n == 0) return "";
  const double p = rate({k, n});
  return fmt::format(
      "Resolution: with {} episodes per method at the last evaluation and success near {:.2f}, the 95 % half-width "
      "of a difference of two pooled rates is ±{:.3f} (the episodes' noise alone; the seeds' spread is in the "
      "paired column).\n",
      n, p, 1.96 * std::sqrt(2 * p * (1 - p) / n));
}

std::string task_table(const Comparison& c, int last) {
  std::string s =
      "Success per task at each seed's last evaluation (pooled over seeds), the initial policy first:\n\n| method |";
  for (const auto& t : c.suite.tasks) s += " " + t.id + " |";
  s += "\n|---|";
  for (size_t i = 0; i < c.suite.tasks.size(); ++i) s += "---|";
  s += "\n";
  if (!c.init.empty()) {
    s += "| initial policy |";
    for (const auto& t : c.suite.tasks) s += " " + f3(rate(init_of(c, t.id))) + " |";
    s += "\n";
  }
  for (const auto& d : c.methods) {
    const auto runs = finished(&d, last);
    if (runs.empty()) continue;
    s += "| " + d.name + " |";
    for (const auto& t : c.suite.tasks) s += " " + f3(rate(pooled_last(runs, t.id))) + " |";
    s += "\n";
  }
  return s;
}

// The runs of `d` finished at `last` that were also evaluated on the retention suite after step 0.
std::vector<SeedRun> retained(const MethodData* d, int last) {
  std::vector<SeedRun> out;
  if (!d) return out;
  for (const auto& r : d->runs)
    if (r.run.evals.count(last) && r.retain.evals.size() > (r.retain.evals.count(0) ? 1u : 0u)) out.push_back(r.retain);
  return out;
}

MeanSe retention_final(const MethodData* d, int last, int n_last) {
  std::vector<double> finals;
  for (const auto& r : retained(d, last)) finals.push_back(final_success(r, n_last));
  return mean_se(finals);
}

// A sentence for the headline: the headline method's and its reference's retention.
std::string retention_headline(const Comparison& c, const ReportOptions& o, int last) {
  if (c.retain_suite.empty()) return "";
  const std::string h = headline_method(o), ref = reference_for(h, c);
  const MeanSe mh = retention_final(c.find(h), last, o.last), mr = retention_final(c.find(ref), last, o.last);
  if (mh.n == 0) return "";
  const auto [k, n] = pooled_init(c.retain_init);
  return fmt::format(" Retention on {} (pretrained goals): {} {}{}, the initial policy {}.", c.retain_suite, h, pm(mh),
                     mr.n && ref != h ? fmt::format(" against {} {}", ref, pm(mr)) : "", f3(rate({k, n})));
}

// What each method kept of the pretrained goals: final success on the retention suite (the same
// definition as the suite's), its change from the initial policy, per task at the last evaluation.
std::string retention_table(const Comparison& c, const ReportOptions& o, int last) {
  if (c.retain_suite.empty()) return "";
  std::set<std::string> task_ids;
  for (const auto& [seed, e] : c.retain_init)
    for (const auto& [id, kn] : e.tasks) task_ids.insert(id);
  const auto [ik, in] = pooled_init(c.retain_init);
  std::string s = fmt::format(
      "Retention on {} (pretrained goals evaluated beside every checkpoint: what the update keeps; a method that "
      "learns the held-out goals by erasing these has not won). Initial policy {} ({}/{}):\n\n"
      "| method | seeds | final retention | Δ vs initial | paired Δ vs reference |",
      c.retain_suite, f3(rate({ik, in})), ik, in);
  for (const auto& t : task_ids) s += " " + t + " |";
  s += "\n|---|---|---|---|---|";
  for (size_t i = 0; i < task_ids.size(); ++i) s += "---|";
  s += "\n";
  bool any = false;
  for (const auto& m : o.methods) {
    const MethodData* d = c.find(m);
    const auto runs = retained(d, last);
    if (runs.empty()) continue;
    any = true;
    const MeanSe f = retention_final(d, last, o.last);
    const std::string ref = reference_for(m, c);
    auto ref_runs = retained(c.find(ref), last), mine = runs;
    std::vector<std::string> unpaired;
    same_build(mine, ref_runs, unpaired);
    const std::string paired =
        ref != m && !ref_runs.empty() && !mine.empty() ? paired_text(paired_difference(mine, ref_runs, o.last)) : "-";
    s += fmt::format("| {} | {} | {} | {} | {} |", m, f.n, pm(f),
                     in ? fmt::format("{:+.3f}", f.mean - rate({ik, in})) : "-", paired);
    for (const auto& t : task_ids) s += " " + f3(rate(pooled_last(runs, t))) + " |";
    s += "\n";
  }
  return any ? s : "";
}

std::string step_table(const Comparison& c) {
  std::set<int> steps;
  std::map<std::string, std::map<int, MeanSe>> per;
  for (const auto& d : c.methods) {
    if (d.runs.empty()) continue;
    per[d.name] = step_stats(seed_runs(d));
    for (const auto& [s, x] : per[d.name]) steps.insert(s);
  }
  std::string s = "Success per evaluated step, mean ± SE over seeds (n):\n\n| step |";
  for (const auto& d : c.methods)
    if (per.count(d.name)) s += " " + d.name + " |";
  s += "\n|---|";
  for (const auto& d : c.methods)
    if (per.count(d.name)) s += "---|";
  s += "\n";
  for (int step : steps) {
    s += fmt::format("| {} |", step);
    for (const auto& d : c.methods) {
      if (!per.count(d.name)) continue;
      const MeanSe x = per[d.name].count(step) ? per[d.name].at(step) : mean_se({});
      s += " " + (x.n ? fmt::format("{} ± {} ({})", f3(x.mean), x.n > 1 ? f3(x.se) : "-", x.n) : std::string("-")) +
           " |";
    }
    s += "\n";
  }
  return s;
}

// Held-out goals the relabels named, and those never named that share two parts (verb and
// object, or verb and relation) or one with a named goal: where transfer across language shows.
std::string transfer_table(const Comparison& c, int last) {
  std::string s =
      "What the relabels reach (success at the last evaluation pooled over seeds, minus the initial policy's; a "
      "goal of the suite counts as named when any seed's relabels named it; shared parts by tasks::shared_parts):\n\n"
      "| method | relabels | unsure share of hindsight rewards | goals named | Δ on them | never named, sharing 2 "
      "parts with a named one | Δ on them | sharing 1 part | Δ on them |\n|---|---|---|---|---|---|---|---|---|\n";
  bool any = false;
  for (const auto& d : c.methods) {
    const auto runs = finished(&d, last);
    std::vector<tasks::Goal> named_goals;
    int relabels = 0, unsure = 0, rewards = 0;
    for (const auto& r : d.runs) {
      relabels += static_cast<int>(r.relabels.size());
      unsure += r.unsure;
      rewards += r.relabeled_rewards;
      for (const auto& g : r.relabels)
        if (const auto p = parsed(g, c.scene)) named_goals.push_back(*p);
    }
    if (runs.empty() || relabels == 0) continue;
    any = true;
    std::vector<std::string> named, two, one;
    for (const auto& t : c.suite.tasks) {  // in the suite's order
      const std::string& id = t.id;
      const tasks::Goal& goal = t.goal;
      int most = -1;
      for (const auto& n : named_goals) most = std::max(most, n == goal ? 3 : tasks::shared_parts(n, goal).count());
      if (most == 3)
        named.push_back(id);
      else if (most == 2)
        two.push_back(id);
      else if (most == 1)
        one.push_back(id);
    }
    const auto delta = [&](const std::vector<std::string>& ids) {
      if (ids.empty()) return std::string("-");
      int k = 0, n = 0, k0 = 0, n0 = 0;
      for (const auto& id : ids) {
        const auto [a, b] = pooled_last(runs, id);
        k += a;
        n += b;
        const auto [x, y] = init_of(c, id);
        k0 += x;
        n0 += y;
      }
      if (n == 0 || n0 == 0) return std::string("not evaluated");
      return fmt::format("{:+.3f}", rate({k, n}) - rate({k0, n0}));
    };
    const auto list = [](const std::vector<std::string>& ids) {
      std::string l;
      for (const auto& i : ids) l += (l.empty() ? "" : ", ") + i;
      return l.empty() ? std::string("none") : l;
    };
    s += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", d.name, relabels,
                     rewards ? fmt::format("{:.3f}", double(unsure) / rewards) : "-", list(named), delta(named),
                     list(two), delta(two), list(one), delta(one));
  }
  return any ? s : "";
}

// Why hindsight pays early and stops : per learner step, seed means
// of the original groups kept, the hindsight gradient's cosine with the original one's, and the
// share of that step's relabels that name a goal of the suite or share two parts with one (what
// can carry to it). Every `every`-th step, for methods with hindsight.
std::string why_table(const Comparison& c, const ReportOptions& o, int every = 5) {
  std::string s;
  for (const auto& m : o.methods) {
    const MethodData* d = c.find(m);
    if (!d) continue;
    std::map<int, std::vector<double>> kept, cosv, near;
    for (const auto& r : d->runs) {
      for (const auto& [step, k] : r.kept) kept[step].push_back(k);
      for (const auto& [step, v] : r.grad_cosine) cosv[step].push_back(v);
      for (const auto& [step, labels] : r.relabels_at) {
        if (labels.empty()) continue;
        int n = 0;
        for (const auto& l : labels) {
          const auto g = parsed(l, c.scene);
          bool close = false;
          for (const auto& t : c.suite.tasks)
            if (g && (*g == t.goal || tasks::shared_parts(*g, t.goal).count() >= 2)) close = true;
          n += close;
        }
        near[step].push_back(double(n) / labels.size());
      }
    }
    if (cosv.empty()) continue;
    if (s.empty())
      s = "Why hindsight pays or stops, per learner step (seed means): the share of groups GRPO learns from, "
          "cos(∇ original term, ∇ hindsight term) on the step's first micro batch (1: the same pull, 0: unrelated, "
          "−1: against), and the share of the step's relabels that name a goal of the suite or share two parts "
          "(verb and object, or verb and relation) with one:\n\n"
          "| method | step | groups kept | gradient cosine | relabels near the suite |\n|---|---|---|---|---|\n";
    const auto mean = [](const std::vector<double>& v) {
      return v.empty() ? std::string("-") : fmt::format("{:.2f}", mean_se(v).mean);
    };
    for (const auto& [step, v] : cosv) {
      if (step != cosv.begin()->first && step % every != 0 && step != cosv.rbegin()->first) continue;
      s += fmt::format("| {} | {} | {} | {} | {} |\n", m, step, kept.count(step) ? mean(kept[step]) : "-", mean(v),
                       near.count(step) ? mean(near[step]) : "-");
    }
  }
  return s;
}

}  // namespace

std::string reference_for(const std::string& method, const Comparison& c) {
  if (method.rfind("grpo", 0) == 0) return method;
  std::string cand = "grpo";
  static const std::regex like("^(dual|std)[0-9.]+$");
  const auto parts = split(method, '-');
  for (size_t i = 1; i < parts.size(); ++i)
    if (std::regex_match(parts[i], like)) cand += "-" + parts[i];
  return cand != "grpo" && has_runs(c, cand) ? cand : "grpo";
}

std::string headline_method(const ReportOptions& o) {
  if (!o.headline.empty()) return o.headline;
  for (const auto& m : o.methods)
    if (m.rfind("lfh", 0) == 0) return m;
  return o.methods.size() > 1 ? o.methods[1] : o.methods.front();
}

std::string summary(const Comparison& c, const ReportOptions& o) {
  const int last = last_step(c);
  std::vector<Row> rows;
  int in_progress = 0;
  for (const auto& m : o.methods) {
    const MethodData* d = c.find(m);
    if (!d || d->runs.empty()) continue;
    in_progress += static_cast<int>(d->runs.size() - finished(d, last).size());
    if (!finished(d, last).empty()) rows.push_back(row_of(c, o, m, last));
  }
  const auto [ik, in] = init_of(c);
  std::string s = "# " + fs::path(c.run_dir).filename().string() + " / " + c.suite_name + "\n\n";
  s += headline(c, o, rows) + retention_headline(c, o, last) + "\n\n" + definitions(c, o) + "\n";
  s += in ? fmt::format("Initial policy on {}: {:.3f} ({}/{} episodes).\n\n", c.suite_name, rate({ik, in}), ik, in)
          : "No evaluation of the initial policy yet.\n\n";
  if (in_progress)
    s += fmt::format(
        "{} run(s) not yet evaluated at step {}, the last step reached, are left out of the tables of "
        "final figures.\n\n",
        in_progress, last);
  s += main_table(c, o, rows, last) + "\n";
  const std::string ref = headline_method(o) == "" ? "grpo" : reference_for(headline_method(o), c);
  if (const std::string r = resolution(c, ref, last); !r.empty()) s += r + "\n";
  s += task_table(c, last) + "\n" + step_table(c);
  if (const std::string t = retention_table(c, o, last); !t.empty()) s += "\n" + t;
  if (const std::string t = transfer_table(c, last); !t.empty()) s += "\n" + t;
  if (const std::string t = why_table(c, o); !t.empty()) s += "\n" + t;
  s += "\nPlots: success.png (against rollouts, min–max over seeds), success_se.png (against the learner step, ± SE), "
       "groups_kept.png.\n";
  return s;
}

void plots(const Comparison& c, const ReportOptions& o) {
  const fs::path sdir = fs::path(c.run_dir) / c.suite_name;
  std::vector<std::pair<std::string, std::string>> rollout_blocks, step_blocks, kept_blocks;
  const auto [ik, in] = init_of(c);
  double top = in ? rate({ik, in}) : 0;
  for (const auto& m : o.methods) {
    const MethodData* d = c.find(m);
    if (!d || d->runs.empty()) continue;
    const auto runs = seed_runs(*d);
    std::string by_rollouts, by_step, kept;
    for (const auto& [step, x] : step_stats(runs)) {
      double lo = 1, hi = 0, rollouts = 0;
      int n = 0;
      for (const auto& r : d->runs)
        if (r.run.evals.count(step)) {
          const double v = r.run.evals.at(step).rate();
          lo = std::min(lo, v);
          hi = std::max(hi, v);
          if (r.rollouts.count(step)) rollouts += static_cast<double>(r.rollouts.at(step));
          ++n;
        }
      by_rollouts += fmt::format("{} {} {} {}\n", n ? rollouts / n : 0, x.mean, lo, hi);
      by_step += fmt::format("{} {} {} {}\n", step, x.mean, x.mean - x.se, x.mean + x.se);
      top = std::max(top, hi);
    }
    std::map<int, std::pair<double, int>> k;
    for (const auto& r : d->runs)
      for (const auto& [step, v] : r.kept) {
        k[step].first += v;
        ++k[step].second;
      }
    for (const auto& [step, sv] : k) kept += fmt::format("{} {}\n", step, sv.first / sv.second);
    rollout_blocks.emplace_back(m, by_rollouts);
    step_blocks.emplace_back(m, by_step);
    kept_blocks.emplace_back(m, kept);
  }
  if (rollout_blocks.empty()) return;
  const double ytop = std::clamp(1.1 * top, 0.1, 1.05);
  const auto plot_all = [&](const std::string& file, const std::string& head,
                            const std::vector<std::pair<std::string, std::string>>& blocks, const std::string& with) {
    std::vector<std::pair<std::string, std::string>> data;
    std::string cmd;
    for (size_t i = 0; i < blocks.size(); ++i) {
      data.emplace_back("D" + std::to_string(i), blocks[i].second);
      cmd += fmt::format("{}$D{} {} lw 2 title '{}'", i ? ", " : "", i, with, blocks[i].first);
    }
    plot::gnuplot((sdir / file).string(), head + "set grid\nset key outside right top\nplot " + cmd + "\n", data);
  };
  const std::string init_line =
      in ? fmt::format(
               "set arrow from graph 0, first {0} to graph 1, first {0} nohead dt 2 lw 2 lc rgb 'gray'\n"
               "set label 'initial policy' at graph 0.02, first {0} offset 0,0.7\n",
               rate({ik, in}))
         : "";
  plot_all("success.png",
           fmt::format("set title '{}: frozen-policy success (mean over seeds, min-max bars)'\nset xlabel 'rollouts "
                       "collected'\nset ylabel 'success rate'\nset yrange [0:{:.3f}]\n{}",
                       c.suite_name, ytop, init_line),
           rollout_blocks, "using 1:2:3:4 with yerrorlines");
  plot_all("success_se.png",
           fmt::format("set title '{}: frozen-policy success (mean ± standard error over seeds)'\nset xlabel 'learner "
                       "step'\nset ylabel 'success rate'\nset yrange [0:{:.3f}]\n",
                       c.suite_name, ytop),
           step_blocks, "using 1:2:3:4 with yerrorlines");
  plot_all("groups_kept.png",
           fmt::format("set title '{}: groups that give gradient (mean over seeds)'\nset xlabel 'learner step'\nset "
                       "ylabel 'fraction of groups kept'\nset yrange [0:1.05]\n",
                       c.suite_name),
           kept_blocks, "using 1:2 with linespoints");
}

}  // namespace lfh::compare
