// lfh-config: the experiment config as every process reads it (the file, then the --set
// assignments), validated the same way. The launchers read settings through `get` instead of
// parsing YAML themselves.
//
//   lfh-config --config F [--set k=v ...] get learner.steps     prints one value
//   lfh-config --config F [--set k=v ...] dump                  prints every setting as YAML
//   lfh-config --config F [--set k=v ...] check [--role R,...]  validates, prints nothing
//
// check also refuses what a process of each role would refuse at start on this build (a
// franka robot backend without libfranka); --role limits that to the roles this host runs
// (learner, actor, relabeler, robot; default: all of them).
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "common/config_check.hpp"
#include "common/config_node.hpp"
#include "common/error.hpp"
#include "common/process.hpp"

namespace {

int body(int argc, char** argv) {
  CLI::App app{"lfh-config: read and validate an experiment config with its --set overrides"};
  app.require_subcommand(1);
  lfh::ProcessOptions po;
  lfh::add_process_options(app, po);
  std::string key;
  auto* get = app.add_subcommand("get", "print one setting (key path, e.g. learner.steps; a list as [a, b])");
  get->add_option("key", key, "the setting's key path")->required();
  auto* dump = app.add_subcommand("dump", "print every setting, defaults included, as YAML");
  auto* check = app.add_subcommand("check", "validate the config and the --set assignments; exit 0 when they are good");
  std::vector<std::string> roles = {"learner", "actor", "relabeler", "robot"};
  check->add_option("--role", roles, "the roles this host runs (learner, actor, relabeler, robot); default all")
      ->delimiter(',')
      ->check(CLI::IsMember({"learner", "actor", "relabeler", "robot"}));
  CLI11_PARSE(app, argc, argv);

  lfh::Config c;
  try {
    c = po.config_path.empty() ? lfh::parse_config("", "<defaults>", po.sets)
                               : lfh::load_config(po.config_path, po.sets);
    if (!po.experiment.empty()) {
      lfh::check_experiment_id(po.experiment);
      c.experiment = po.experiment;
    }
    if (po.domain_id >= 0) c.transport.domain_id = static_cast<uint32_t>(po.domain_id);
    if (get->parsed()) std::printf("%s\n", lfh::config_value(c, key).c_str());
    if (dump->parsed()) std::fputs(lfh::dump_config(c).c_str(), stdout);
    if (check->parsed()) lfh::check_for_roles(c, roles);
    const bool robot = std::find(roles.begin(), roles.end(), "robot") != roles.end();
    if (check->parsed() && robot && c.robot.backend == "franka" && !LFH_HAVE_FRANKA)
      throw lfh::Error(c.source + ": 'robot.backend: franka', but this build of lfh has no libfranka, so " +
                       "lfh-robot-actor would refuse at start (docs/LAB.md: configure with -DFranka_DIR=...). " +
                       "On a host that runs no robot actor: lfh-config check --role learner,relabeler");
  } catch (const lfh::Error& e) {
    std::cerr << "lfh-config: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-config", body, argc, argv); }
