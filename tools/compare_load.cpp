#include "tools/compare_load.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "common/config.hpp"
#include "common/error.hpp"
#include "common/file_io.hpp"
#include "tasks/scene.hpp"

namespace fs = std::filesystem;

namespace lfh::compare {
namespace {

nlohmann::json read_json(const fs::path& p) {
  try {
    return nlohmann::json::parse(read_file(p.string(), "lfh-compare"));
  } catch (const nlohmann::json::exception& e) {
    throw Error("lfh-compare: " + p.string() + ": " + e.what());
  }
}

// An evaluation; the initial states it started from into `states` (files of lfh-eval before
// --states: the suite's, "training").
Eval eval_of(const fs::path& p, std::set<std::string>& states, std::string* suite = nullptr) {
  const auto j = read_json(p);
  if (suite && j.is_object()) *suite = j.value("suite", "");
  Eval e;
  states.insert(j.is_object() && j.contains("states") && j["states"].is_string() ? j["states"].get<std::string>()
                                                                                 : "training");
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

// step_000040.json -> 40; -1 for another name.
int step_of(const fs::path& p) {
  const std::string s = p.stem().string();
  if (s.rfind("step_", 0) != 0) return -1;
  try {
    return std::stoi(s.substr(5));
  } catch (const std::exception&) {
    return -1;
  }
}

void read_metrics(const fs::path& path, int k, RunData& r) {
  std::ifstream in(path);
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) throw Error("lfh-compare: " + path.string() + ":" + std::to_string(line_no) + ": not JSON");
    const int step = j.value("step", 0);
    r.rollouts[step] = j.value("rollouts", int64_t{0});
    r.kept[step] = j.value("groups_kept", 0.0);
    if (j.value("groups_hindsight", 0) > 0 && j.contains("ratio_hindsight_q") && j["ratio_hindsight_q"].size() == 3)
      r.ratio_q.push_back({j["ratio_hindsight_q"][0].get<double>(), j["ratio_hindsight_q"][1].get<double>(),
                           j["ratio_hindsight_q"][2].get<double>()});
    if (j.contains("grad_cosine") && j["grad_cosine"].is_number()) r.grad_cosine[step] = j["grad_cosine"].get<double>();
    if (j.contains("hindsight"))
      for (const auto& h : j["hindsight"]) {
        r.relabels.push_back(h.value("hindsight", ""));
        r.relabels_at[step].push_back(r.relabels.back());
        r.unsure += h.value("unsure", 0);
        r.relabeled_rewards += k;
      }
  }
}

// `dir`'s step_NNNNNN.json evaluations into `run`, after its step 0 from `init` (by seed, or -1).
void load_evals(const fs::path& dir, int seed, const std::map<int, Eval>& init, SeedRun& run,
                std::set<std::string>& states) {
  run.seed = seed;
  const auto i = init.count(seed) ? init.find(seed) : init.find(-1);
  if (i != init.end()) run.evals[0] = i->second;
  if (fs::is_directory(dir))
    for (const auto& f : fs::directory_iterator(dir))
      if (f.path().extension() == ".json" && step_of(f.path()) > 0 && fs::file_size(f.path()) > 0)
        run.evals[step_of(f.path())] = eval_of(f.path(), states);
}

// `dir`'s init.json / init_seedK.json into `init`; the suite they name into `suite`.
void load_inits(const fs::path& dir, std::map<int, Eval>& init, std::set<std::string>& states,
                std::string* suite = nullptr) {
  if (!fs::is_directory(dir)) return;
  for (const auto& f : fs::directory_iterator(dir)) {
    const std::string n = f.path().stem().string();
    if (f.path().extension() != ".json" || fs::file_size(f.path()) == 0) continue;
    if (n == "init") init[-1] = eval_of(f.path(), states, suite);
    if (n.rfind("init_seed", 0) == 0) init[std::stoi(n.substr(9))] = eval_of(f.path(), states, suite);
  }
}

RunData load_run(const fs::path& sd, int seed, Comparison& c) {
  RunData r;
  load_evals(sd / "eval", seed, c.init, r.run, c.states);
  std::set<std::string> retain_states;  // (the suite's are what the definitions speak of)
  if (!c.retain_suite.empty()) load_evals(sd / "eval" / "retain", seed, c.retain_init, r.retain, retain_states);
  if (fs::exists(sd / "build.json")) {
    const auto j = read_json(sd / "build.json");
    if (!j.is_object() || !j.contains("build") || !j["build"].is_string())
      throw Error("lfh-compare: " + (sd / "build.json").string() + ": no \"build\" string in it");
    r.run.build = r.retain.build = j["build"].get<std::string>();
  }
  int k = 0;
  if (fs::exists(sd / "config.yaml")) k = load_config((sd / "config.yaml").string()).actor.k;
  if (fs::exists(sd / "metrics.jsonl")) read_metrics(sd / "metrics.jsonl", k, r);
  return r;
}

}  // namespace

const MethodData* Comparison::find(const std::string& m) const {
  for (const auto& d : methods)
    if (d.name == m) return &d;
  return nullptr;
}

Comparison load_comparison(const std::string& run_dir, const std::string& suite,
                           const std::vector<std::string>& methods) {
  Comparison c;
  c.run_dir = run_dir;
  c.suite_name = suite;
  const std::string suite_file = tasks::suite_path(suite);
  c.scene = tasks::load_scene(tasks::suite_scene(suite_file)).vocabulary();
  c.suite = tasks::load_suite(suite_file, c.scene);
  const fs::path sdir = fs::path(run_dir) / suite;
  load_inits(sdir / "eval", c.init, c.states);
  std::set<std::string> retain_states;
  load_inits(sdir / "eval" / "retain", c.retain_init, retain_states, &c.retain_suite);
  for (const auto& m : methods) {
    MethodData d;
    d.name = m;
    const fs::path mdir = sdir / m;
    std::vector<std::pair<int, fs::path>> seeds;
    if (fs::is_directory(mdir))
      for (const auto& e : fs::directory_iterator(mdir)) {
        const std::string n = e.path().filename().string();
        if (e.is_directory() && n.rfind("seed", 0) == 0 && n.size() > 4 &&
            std::all_of(n.begin() + 4, n.end(), ::isdigit))
          seeds.emplace_back(std::stoi(n.substr(4)), e.path());
      }
    std::sort(seeds.begin(), seeds.end());
    for (const auto& [seed, path] : seeds) {
      RunData r = load_run(path, seed, c);
      if (r.run.evals.size() > 1 || (r.run.evals.size() == 1 && !r.run.evals.count(0))) d.runs.push_back(std::move(r));
    }
    c.methods.push_back(std::move(d));
  }
  return c;
}

}  // namespace lfh::compare
