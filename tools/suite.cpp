// lfh-suite: the blocks world's suites made by construction (tasks/split.hpp), and the split's
// properties checked on suite files.
//
//   lfh-suite split [--seed S] [--out DIR]   writes blocks_{pretrain,validation,claim,final,retain}.yaml
//   lfh-suite check PRETRAIN HELD_OUT...     word coverage and disjointness; exit 1 when violated
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "common/error.hpp"
#include "common/process.hpp"
#include "tasks/scene.hpp"
#include "tasks/split.hpp"
#include "tasks/suite.hpp"

namespace {

using namespace lfh;

int split(uint64_t seed, const std::string& out) {
  tasks::SplitSpec spec;
  spec.seed = seed;
  const tasks::Scene scene = tasks::load_scene("blocks");
  auto suites = tasks::make_split(scene, spec);
  std::filesystem::create_directories(out);
  for (auto& s : suites) {
    const std::string path = out + "/" + s.name + ".yaml";
    std::ofstream f(path);
    f << tasks::suite_yaml(s, scene.name);
    if (!f) throw Error("lfh-suite: cannot write " + path);
    std::map<std::string, int> kinds;
    for (const auto& t : s.tasks) ++kinds[t.kind];
    std::string what;
    for (const auto& [k, n] : kinds) what += fmt::format("{}{} {}", what.empty() ? "" : ", ", n, k);
    std::printf("%s: %zu tasks (%s)\n", path.c_str(), s.tasks.size(), what.c_str());
  }
  return 0;
}

int check(const std::vector<std::string>& files, int min_words) {
  std::vector<tasks::Goal> pre;
  std::vector<std::vector<tasks::Goal>> held;
  for (size_t i = 0; i < files.size(); ++i) {
    const tasks::Suite s = tasks::load_suite(tasks::suite_path(files[i]));
    std::vector<tasks::Goal> goals;
    for (const auto& t : s.tasks) goals.push_back(t.goal);
    if (i == 0)
      pre = goals;
    else
      held.push_back(goals);
    std::printf("%-20s %3zu tasks\n", s.name.c_str(), s.tasks.size());
  }
  const auto bad = tasks::check_split(pre, held, min_words);
  for (const auto& b : bad) std::printf("violated: %s\n", b.c_str());
  if (bad.empty())
    std::printf("the split holds: no held-out goal pretrained or shared, every word in >= %d tasks\n", min_words);
  return bad.empty() ? 0 : 1;
}

int body(int argc, char** argv) {
  CLI::App app{"lfh-suite: the blocks world's suites by construction, and checks of a split"};
  app.require_subcommand(1);
  uint64_t seed = 31;
  std::string out = "tasks/suites";
  auto* sp = app.add_subcommand("split", "write the blocks world's pretrain, held-out and retention suites");
  sp->add_option("--seed", seed, "the split's seed (which pairings, layouts)");
  sp->add_option("--out", out, "folder for the suite files");
  std::vector<std::string> files;
  int min_words = 3;
  auto* ck = app.add_subcommand("check", "check a split: the pretraining suite first, then the held-out suites");
  ck->add_option("suites", files, "suite names or files")->required()->expected(2, -1);
  ck->add_option("--min-words", min_words, "pretraining tasks each word of a held-out goal must be in");
  CLI11_PARSE(app, argc, argv);
  try {
    if (sp->parsed()) return split(seed, out);
    return check(files, min_words);
  } catch (const Error& e) {
    std::cerr << "lfh-suite: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-suite", body, argc, argv); }
