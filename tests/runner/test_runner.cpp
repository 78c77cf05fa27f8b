// The experiment runner: method names resolved from experiments/methods.yaml into the settings
// they stand for (and refused with the reason), plans read with errors that name where, the
// order of a plan's runs, run folders two runners take turns on, evaluations made once and
// never taken from another suite, and a training run whose actor dies stopped with it named.
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <thread>

#include "common/config.hpp"
#include "common/config_node.hpp"
#include "common/dds.hpp"
#include "common/error.hpp"
#include "runner/context.hpp"
#include "runner/methods.hpp"
#include "runner/plan.hpp"
#include "runner/stages.hpp"
#include "runner/train_run.hpp"
#include "tests/support/process.hpp"

using namespace lfh;
using namespace lfh::runner;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

const MethodBook& book() {
  static const MethodBook b = MethodBook::load_default();
  return b;
}

// A method's settings as one line: "k=v k=v".
std::string sets_of(const std::string& name) {
  std::string out;
  for (const auto& a : book().resolve(name).sets) out += (out.empty() ? "" : " ") + a.text;
  return out;
}

std::string refusal(const std::string& name) {
  try {
    book().resolve(name);
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = test::scratch_dir() + "/" + name;
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
  return path;
}

void write_script(const std::string& path, const std::string& body) {
  std::ofstream(path) << "#!/usr/bin/env bash\n" << body;
  ::chmod(path.c_str(), 0755);
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::string plan_error(const std::string& text, const std::vector<std::string>& sets = {}) {
  const std::string path = write("plan_error.yaml", text);
  try {
    load_plan(path, sets, book());
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}

const std::string kBase = std::string(LFH_SOURCE_DIR) + "/data/base_policy";

}  // namespace

TEST_CASE("method names become the settings they stand for, options in the order written", "[runner]") {
  CHECK(sets_of("grpo") == "learner.algorithm=grpo");
  CHECK(sets_of("reward-only") == "learner.algorithm=lfh relabeler.mode=reward-only");
  CHECK(sets_of("lfh-lam0.5-dual3-eta0.5") ==
        "learner.algorithm=lfh relabeler.mode=lfh learner.hindsight_lambda=0.5 learner.auto_lambda=false "
        "learner.dual_clip=3 relabeler.selection=threshold relabeler.eta=0.5");
  CHECK(sets_of("grpo-std0.5-dual3") == "learner.algorithm=grpo learner.exploration_std=0.5 learner.dual_clip=3");
  CHECK(sets_of("lfh-std0.5-all-autocap") ==
        "learner.algorithm=lfh relabeler.mode=lfh learner.exploration_std=0.5 relabeler.selection=all "
        "learner.auto_cap=true");
  CHECK(sets_of("grpo-dense") == "learner.algorithm=grpo actor.reward=progress");
  CHECK(sets_of("lfh-random0.7-dec-wcap2-kl0.001-nounsure") ==
        "learner.algorithm=lfh relabeler.mode=lfh relabeler.selection=random relabeler.fraction=0.7 "
        "learner.hindsight_ratio=decoupled learner.hindsight_weight_cap=2 learner.kl_beta=0.001 "
        "learner.kl_hindsight=true relabeler.prompt.unsure=false");
  CHECK(sets_of("lfh-dec-fade") ==
        "learner.algorithm=lfh relabeler.mode=lfh learner.hindsight_ratio=decoupled learner.hindsight_fade=true");
  CHECK(sets_of("ppo-ep4-dense") == "learner.algorithm=ppo learner.epochs=4 actor.reward=progress");
  // (ppo after lfh: the algorithm set again, the later value taking effect)
  CHECK(sets_of("lfh-ppo-dec-fade") ==
        "learner.algorithm=lfh relabeler.mode=lfh learner.algorithm=lfh-ppo "
        "learner.hindsight_ratio=decoupled learner.hindsight_fade=true");
  CHECK(sets_of("lfh-ppo-dec-fade-pull0.25") ==
        "learner.algorithm=lfh relabeler.mode=lfh learner.algorithm=lfh-ppo learner.hindsight_ratio=decoupled "
        "learner.hindsight_fade=true learner.auto_lambda=true learner.hindsight_pull=0.25");
  CHECK(sets_of("rephrase-only-dec-fade") ==
        "learner.algorithm=lfh relabeler.mode=rephrase-only "
        "learner.hindsight_ratio=decoupled learner.hindsight_fade=true");
  CHECK(sets_of("grpo-lr0.0001") == "learner.algorithm=grpo learner.lr=0.0001");
  CHECK(sets_of("lfh-dec-fade-err0.005-nounsure") ==
        "learner.algorithm=lfh relabeler.mode=lfh learner.hindsight_ratio=decoupled learner.hindsight_fade=true "
        "relabeler.oracle.error_scale=0.005 relabeler.prompt.unsure=false");
  CHECK(sets_of("grpo-ep8") == "learner.algorithm=grpo learner.epochs=8");
  // Each assignment names the line of methods.yaml it came from.
  for (const auto& a : book().resolve("lfh-dec-fade").sets) CHECK_THAT(a.origin, Contains("methods.yaml:"));
}

TEST_CASE("a bad method name is refused with the reason", "[runner]") {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"ppox", "unknown method 'ppox'"},
      {"grpox", "unknown method 'grpox'"},
      {"rephrase-onlyx", "unknown method 'rephrase-onlyx'"},
      {"ppo-fade",
       "'fade' in method 'ppo-fade' is an option of lfh, rephrase-only, reward-only, random-reward, "
       "not of ppo"},
      {"grpo-ppo", "'ppo' in method 'grpo-ppo' is an option of lfh, not of grpo"},
      {"grpo-lam0.5", "'lam0.5' in method 'grpo-lam0.5' is an option of lfh"},
      {"grpo-autocap", "'autocap' in method 'grpo-autocap' is an option of lfh"},
      {"grpo-dec", "'dec' in method 'grpo-dec' is an option of lfh"},
      {"ppo-pull0.5", "'pull0.5' in method 'ppo-pull0.5' is an option of lfh"},
      {"grpo-err0.005", "'err0.005' in method 'grpo-err0.005' is an option of lfh"},
      {"lfh-ep2.5", "'ep2.5' in method 'lfh-ep2.5': 'ep' takes a whole number right after its name (e.g. ep4)"},
      {"lfh-lamx", "'lamx' in method 'lfh-lamx': 'lam' takes a number right after its name"},
      {"grpo-lr1e", "'lr1e' in method 'grpo-lr1e': 'lr' takes a number right after its name"},
      {"lfh-eta", "'eta' in method 'lfh-eta' needs a number (e.g. eta0.5)"},
      {"grpo-std", "'std' in method 'grpo-std' needs a number (e.g. std0.5)"},
      {"lfh-wcap", "'wcap' in method 'lfh-wcap' needs a number (e.g. wcap0.5)"},
      {"lfh-pull", "'pull' in method 'lfh-pull' needs a number (e.g. pull0.5)"},
      {"lfh-err", "'err' in method 'lfh-err' needs a number (e.g. err0.5)"},
      {"lfh-fast", "'fast' in method 'lfh-fast' is no option"},
      {"reward-only-fast", "'fast' in method 'reward-only-fast' is no option"},
      {"lfh-lam0.5-pull0.25", "method 'lfh-lam0.5-pull0.25' has both 'lam' and 'pull', which exclude each other"},
  };
  for (const auto& [name, want] : bad) {
    INFO(name);
    CHECK_THAT(refusal(name), Contains(want));
  }
  // A number out of its setting's range is the config's to refuse, naming methods.yaml's line.
  const std::string cfg = write("range.yaml", "learner: {steps: 3}\n");
  CHECK_THROWS_WITH(load_config(cfg, book().resolve("lfh-random2").sets),
                    Contains("relabeler.fraction") && Contains("methods.yaml:"));
  CHECK_THROWS_WITH(load_config(cfg, book().resolve("grpo-ep0").sets),
                    Contains("learner.epochs") && Contains("methods.yaml:"));
}

TEST_CASE("every method's settings are ones the config code accepts", "[runner]") {
  const std::string empty = write("empty.yaml", "learner: {steps: 3}\n");
  for (const std::string m : {"grpo",
                              "grpo-std0.5-dual3",
                              "grpo-dense",
                              "lfh",
                              "lfh-lam0.5-dual3-eta0.5",
                              "lfh-std0.5-all-autocap",
                              "lfh-random",
                              "lfh-random0.7",
                              "lfh-dec-wcap2",
                              "lfh-dec-fade",
                              "lfh-ppo-dec-fade",
                              "lfh-ppo-dec-fade-pull0.25",
                              "lfh-dec-fade-lr0.001",
                              "ppo",
                              "ppo-ep8",
                              "grpo-ep1",
                              "lfh-ep4",
                              "lfh-kl0.001",
                              "lfh-nonothing",
                              "lfh-nounsure",
                              "lfh-dec-fade-err0.005",
                              "rephrase-only",
                              "reward-only",
                              "random-reward",
                              "reward-only-dec-fade",
                              "random-reward-all"}) {
    INFO(m);
    CHECK_NOTHROW(load_config(empty, book().resolve(m).sets));
  }
  const Config c = load_config(empty, book().resolve("lfh-lam0.5-dual3").sets);
  CHECK(c.learner.dual_clip == 3);
  CHECK(c.learner.hindsight_lambda == Approx(0.5));
  // lamX fixes lambda even where the config turns the auto lambda on (it would replace X otherwise).
  const std::string autol = write("auto.yaml", "learner:\n  steps: 3\n  auto_lambda: true\n");
  CHECK_FALSE(load_config(autol, book().resolve("lfh-lam0.5").sets).learner.auto_lambda);
  // The object-list ablation is one of the VLM's prompt: with the oracle it would be plain LfH.
  std::vector<Assignment> noobj = book().resolve("lfh-noobjects").sets;
  CHECK_THROWS_WITH(load_config(empty, noobj), Contains("no meaning for the oracle backend"));
  noobj.push_back({"relabeler.backend=openai", "test"});
  CHECK_NOTHROW(load_config(empty, noobj));
}

TEST_CASE("a plan is read, checked whole, and its runs ordered seed, suite, method", "[runner]") {
  const std::string cfg = write("tiny.yaml", "learner: {steps: 3}\nactor: {suite: heldout_push}\n");
  const std::string path = write("plan.yaml", "config: " + cfg + "\ninit: " + kBase +
                                                  "\nsuites: [heldout_push, heldout_position]\nseeds: [1, 2]\n"
                                                  "methods: [grpo, lfh-dec-fade]\n"
                                                  "define: {lfh-slow: {from: lfh, set: {learner.lr: 1.0e-5}}}\n");
  Plan p = load_plan(path, {"methods=[grpo, lfh-dec-fade, lfh-slow]", "settings.learner.epochs=2"}, book());
  CHECK(p.experiment == "plan");  // the file's name when it names none
  const std::vector<Cell> c = cells(p);
  REQUIRE(c.size() == 12);
  CHECK(c[0].label == "heldout_push/grpo/seed1");
  CHECK(c[2].label == "heldout_push/lfh-slow/seed1");
  CHECK(c[3].label == "heldout_position/grpo/seed1");
  CHECK(c[6].label == "heldout_push/grpo/seed2");
  CHECK(c[11].index == 11);
  const Config run = run_config(p, c[2]);
  CHECK(run.learner.lr == Approx(1e-5));
  CHECK(run.learner.epochs == 2);
  CHECK(run.learner.algorithm == "lfh");
  CHECK(run.learner.seed == 1);
  CHECK(run.actor.suite == "heldout_push");
  CHECK(run.experiment == "plan.heldout_push.lfh-slow.s1");
  CHECK(partition(p, c[11]) == "plan.heldout_position.lfh-slow.s2");
}

TEST_CASE("a bad plan is refused naming the file, the line or the --set", "[runner]") {
  const std::string cfg = write("ok.yaml", "learner: {steps: 3}\nactor: {suite: heldout_push}\n");
  const std::string head = "config: " + cfg + "\ninit: " + kBase + "\n";
  CHECK_THAT(plan_error(head + "methods: [grpo]\nlanes: two\n"), Contains("plan_error.yaml:4") && Contains("lanes"));
  CHECK_THAT(plan_error(head + "methods: [grpo]\nlanez: 2\n"), Contains("plan_error.yaml") && Contains("lanez"));
  CHECK_THAT(plan_error(head + "methods: [grpo]\n", {"seeds=[x]"}), Contains("--set") && Contains("seeds"));
  CHECK_THAT(plan_error(head + "methods: [grpo, trpo]\n"),
             Contains("plan_error.yaml") && Contains("unknown method 'trpo'"));
  CHECK_THAT(plan_error(head + "methods: [grpo, grpo]\n"), Contains("method 'grpo' is named twice"));
  CHECK_THAT(plan_error(head + "methods: []\n"), Contains("'methods' is empty and 'init' a checkpoint"));
  CHECK_THAT(plan_error("init: " + kBase + "\nmethods: [grpo]\n"), Contains("'config' is missing"));
  CHECK_THAT(plan_error("config: " + cfg + "\ninit: nowhere\nmethods: [grpo]\n"),
             Contains("'init' is 'nowhere': neither sft, scratch nor a checkpoint folder"));
  CHECK_THAT(plan_error(head + "methods: [grpo]\nsuites: [heldout_push, heldout_push]\n"), Contains("named twice"));
  CHECK_THAT(plan_error("config: " + cfg + "\ninit: sft\nmethods: [grpo]\nsuites: [train]\n"),
             Contains("suite 'train' is the demonstrations'"));
  // A method setting that the config refuses stops the plan before anything runs, naming the run.
  CHECK_THAT(plan_error(head + "methods: [bad]\ndefine: {bad: {from: grpo, set: {learner.epochz: 2}}}\n"),
             Contains("learner.epochz") && Contains("method 'bad'"));
  const std::string nosteps = write("nosteps.yaml", "actor: {suite: heldout_push}\n");
  CHECK_THAT(plan_error("config: " + nosteps + "\ninit: " + kBase + "\nmethods: [grpo]\n"),
             Contains("learner.steps is 0"));
  CHECK_THAT(plan_error(head + "methods: [grpo]\nsuites: [nosuch_suite]\n"), Contains("nosuch_suite"));
}

TEST_CASE("two holders of a run folder's lock take turns", "[runner]") {
  const std::string lock = test::scratch_dir() + "/turns.lock";
  std::vector<std::string> order;
  std::mutex m;
  auto note = [&](const std::string& s) {
    std::lock_guard<std::mutex> g(m);
    order.push_back(s);
  };
  std::promise<void> held;
  std::thread first([&] {
    FileLock l(lock);
    held.set_value();
    note("first");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    note("first-done");
  });
  held.get_future().wait();
  {
    FileLock l(lock);
    note("second");
  }
  first.join();
  CHECK(order == std::vector<std::string>{"first", "first-done", "second"});
}

TEST_CASE("an evaluation is made once, never taken from another suite, and a failing one leaves nothing", "[runner]") {
  const std::string bin = test::scratch_dir() + "/evalbin";
  fs::create_directories(bin);
  // A stand-in lfh-eval: counts its calls, takes a while, writes its --out.
  write_script(bin + "/lfh-eval", R"SH(out=""; suite=""; states=""
while [ $# -gt 0 ]; do case "$1" in --out) out="$2"; shift;; --suite) suite="$2"; shift;; --states) states="$2"; shift;; esac; shift; done
echo "run $states" >> "$(dirname "$0")/calls"
echo "[eval:0] task_a: 1/1 (100 %)" >&2
[ -e "$(dirname "$0")/fail" ] && { echo "lfh-eval: the checkpoint is unreadable" >&2; exit 4; }
sleep 0.5
echo "success 0.500 (1/2) on $suite"
echo "{\"suite\": \"$suite\", \"states\": \"$states\", \"result\": {\"success_rate\": 0.5}}" > "$out"
)SH");
  const std::string cfg = write("ev.yaml", "learner: {steps: 3}\nactor: {suite: heldout_push}\n");
  Context ctx;
  ctx.plan =
      load_plan(write("ev_plan.yaml", "config: " + cfg + "\ninit: " + kBase + "\nmethods: [grpo]\n"), {}, book());
  ctx.bin = bin;
  ctx.run_dir = test::scratch_dir() + "/ev_run";
  fs::create_directories(ctx.run_dir + "/logs");
  const std::string out = ctx.run_dir + "/eval/a.json", log = ctx.run_dir + "/logs/eval.log";
  auto other = std::async(std::launch::async, [&] { evaluate(ctx, kBase, "heldout_push", out, log); });
  evaluate(ctx, kBase, "heldout_push", out, log);
  other.get();
  CHECK(read(bin + "/calls") == "run held-out\n");  // once, from states no actor trains from
  CHECK_THAT(read(out), Contains("\"success_rate\": 0.5"));
  CHECK_THAT(read(log), Contains("task_a: 1/1"));  // the per-task progress goes to the log
  CHECK_FALSE(fs::exists(out + ".out"));
  CHECK_THROWS_WITH(evaluate(ctx, kBase, "heldout_position", out, log),
                    Contains("is an evaluation on 'heldout_push', not on 'heldout_position'"));
  // One made from other initial states is not taken for the plan's either.
  Context training = {ctx.plan, ctx.bin, ctx.run_dir};
  training.plan.eval_states = "training";
  CHECK_THROWS_WITH(evaluate(training, kBase, "heldout_push", out, log),
                    Contains("is an evaluation from held-out initial states, and the plan's are training"));
  std::ofstream(bin + "/fail") << "";
  const std::string out_b = ctx.run_dir + "/eval/b.json";
  CHECK_THROWS_WITH(evaluate(ctx, kBase, "heldout_push", out_b, log),
                    Contains("exited with code 4") && Contains("the checkpoint is unreadable"));
  CHECK_FALSE(fs::exists(out_b));
}

TEST_CASE("a training run whose actor dies stops, naming it, and leaves its folder free", "[runner]") {
  const std::string bin = test::scratch_dir() + "/trainbin";
  fs::create_directories(bin);
  write_script(bin + "/lfh-actor", "echo 'actor: cannot open the scene' >&2; exit 3\n");
  // The learner stand-in keeps running until it is stopped (SIGINT), as the real one would.
  write_script(bin + "/lfh-learner",
               "trap 'echo stopped >> \"$(dirname \"$0\")/learner_stopped\"; exit 0' INT\n"
               "echo \"$@\" > \"$(dirname \"$0\")/learner_args\"\n"
               "while :; do sleep 0.1; done\n");
  const std::string cfg = write("tr.yaml", "learner: {steps: 3}\nactor: {suite: heldout_push}\n");
  Context ctx;
  ctx.plan =
      load_plan(write("tr_plan.yaml", "config: " + cfg + "\ninit: " + kBase + "\nmethods: [grpo]\n"), {}, book());
  ctx.bin = bin;
  ctx.run_dir = test::scratch_dir() + "/tr_run";
  ctx.domain = std::make_unique<Domain>(test::on_domain(69));
  const Cell cell = cells(ctx.plan).at(0);
  CHECK_THROWS_WITH(train_run(ctx, cell, kBase),
                    Contains("lfh-actor exited with code 3") && Contains("cannot open the scene"));
  const std::string rdir = ctx.run_dir + "/" + cell.label;
  CHECK(read(bin + "/learner_stopped") == "stopped\n");  // stopped, not left running
  CHECK_THAT(read(bin + "/learner_args"), Contains("train --init " + kBase));
  // The run's config is the one its processes read: the plan's, the method's, the run's own.
  const Config written = load_config(rdir + "/config.yaml");
  CHECK(written.learner.algorithm == "grpo");
  CHECK(written.experiment == partition(ctx.plan, cell));
  // The lock is released: another runner takes the run at once.
  const int fd = ::open((rdir + "/.lock").c_str(), O_RDWR);
  REQUIRE(fd >= 0);
  CHECK(flock(fd, LOCK_EX | LOCK_NB) == 0);
  ::close(fd);
}

TEST_CASE("with a retention suite every checkpoint is also evaluated on the pretrained goals", "[runner]") {
  const std::string cfg = write("rt.yaml", "learner: {steps: 3}\nactor: {suite: heldout_push}\n");
  const std::string head = "config: " + cfg + "\ninit: " + kBase + "\nmethods: [grpo]\n";
  CHECK_THAT(plan_error(head + "retention: nosuch\n"), Contains("'retention' is 'nosuch': neither a suite"));
  CHECK_THAT(plan_error(head + "retention: heldout_push\n"), Contains("one of the suites trained on"));
  CHECK_THAT(plan_error(head + "eval_states: all\n"), Contains("'eval_states' is 'all': held-out or training"));
  const std::string bin = test::scratch_dir() + "/rtbin";
  fs::create_directories(bin);
  write_script(bin + "/lfh-eval", R"SH(out=""; suite=""; n=""; states=""
while [ $# -gt 0 ]; do case "$1" in --out) out="$2"; shift;; --suite) suite="$2"; shift;; --episodes) n="$2"; shift;; --states) states="$2"; shift;; esac; shift; done
echo "$suite $n" >> "$(dirname "$0")/calls"
echo "{\"suite\": \"$suite\", \"states\": \"$states\", \"result\": {\"success_rate\": 0.5}}" > "$out"
)SH");
  Context ctx;
  ctx.plan = load_plan(write("rt_plan.yaml", head + "retention: retain\nretention_episodes: 3\neval_episodes: 5\n"), {},
                       book());
  CHECK(ctx.plan.retention == "retain");
  ctx.bin = bin;
  ctx.run_dir = test::scratch_dir() + "/rt_run";
  const Cell cell = cells(ctx.plan).at(0);
  const std::string rdir = ctx.run_dir + "/" + cell.label;
  for (const char* step : {"step_000001", "step_000002"}) {
    fs::create_directories(rdir + "/checkpoints/" + step);
    std::ofstream(rdir + "/checkpoints/" + step + "/meta.json") << "{}";
  }
  fs::create_directories(ctx.run_dir + "/logs");
  fs::create_directories(rdir + "/logs");  // (train_run makes it)
  ctx.inits[1] = kBase;
  evaluate_init(ctx, "heldout_push", 1);
  evaluate_checkpoints(ctx, cell);
  CHECK(read(bin + "/calls") == "heldout_push 5\nretain 3\nheldout_push 5\nretain 3\nheldout_push 5\nretain 3\n");
  CHECK_THAT(read(ctx.run_dir + "/heldout_push/eval/retain/init.json"), Contains("\"suite\": \"retain\""));
  CHECK_THAT(read(rdir + "/eval/retain/step_000002.json"), Contains("\"suite\": \"retain\""));
  CHECK_THAT(read(rdir + "/eval/step_000002.json"), Contains("\"suite\": \"heldout_push\""));
  // Made once: a second pass evaluates nothing.
  evaluate_checkpoints(ctx, cell);
  const std::string calls = read(bin + "/calls");
  CHECK(std::count(calls.begin(), calls.end(), '\n') == 6);
}

TEST_CASE("a run is continued only by the build that trained it", "[runner]") {
  const std::string bin = test::scratch_dir() + "/buildbin";
  fs::create_directories(bin);
  for (const char* b : {"lfh-learner", "lfh-actor", "lfh-relabeler", "lfh-eval"})
    write_script(bin + "/" + b, "exit 0\n");
  const std::string id = build_id(bin);
  CHECK(id.size() == 16);
  CHECK(build_id(bin) == id);
  write_script(bin + "/lfh-relabeler", "exit 1\n");  // one binary changed: another build
  CHECK(build_id(bin) != id);
  fs::remove(bin + "/lfh-eval");
  CHECK_THROWS_WITH(build_id(bin), Contains(bin + "/lfh-eval"));

  const std::string cfg = write("bd.yaml", "learner: {steps: 3}\nactor: {suite: heldout_push}\n");
  Context ctx;
  ctx.plan =
      load_plan(write("bd_plan.yaml", "config: " + cfg + "\ninit: " + kBase + "\nmethods: [grpo]\n"), {}, book());
  ctx.bin = bin;
  ctx.build = "00000000000000aa";
  ctx.run_dir = test::scratch_dir() + "/bd_run";
  ctx.domain = std::make_unique<Domain>(test::on_domain(69));
  const Cell cell = cells(ctx.plan).at(0);
  const std::string rdir = ctx.run_dir + "/" + cell.label;
  fs::create_directories(rdir);
  std::ofstream(rdir + "/metrics.jsonl") << "{\"step\": 1}\n";
  std::ofstream(rdir + "/build.json") << "{\"build\": \"00000000000000bb\"}\n";
  CHECK_THROWS_WITH(train_run(ctx, cell, kBase),
                    Contains("was trained to step 1 by build 00000000000000bb; these binaries are build "
                             "00000000000000aa") &&
                        Contains("LFH_BIN"));
  CHECK_THAT(read(rdir + "/build.json"), Contains("00000000000000bb"));  // the record is left as it was
}
