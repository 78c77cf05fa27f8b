#include "common/process.hpp"

#include <malloc.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "common/config_check.hpp"
#include "common/log.hpp"
#include "common/shutdown.hpp"

namespace lfh {

void add_process_options(CLI::App& app, ProcessOptions& o) {
  app.add_option("--config", o.config_path, "experiment config (YAML)");
  app.add_option("--experiment", o.experiment, "experiment id (the DDS partition); overrides the config");
  app.add_option("--domain", o.domain_id, "DDS domain id; overrides transport.domain_id")->check(CLI::Range(0, 230));
  app.add_option("--id", o.id, "this process's id within its role");
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error");
  app.add_option("--log-file", o.log_file, "also append the log to this file");
  // Triggered as parsed, so --set and the flags that are shorthands for one apply in the order
  // they stand on the command line: the later of two wins.
  app.add_option_function<std::string>(
         "--set", [&o](const std::string& v) { o.sets.push_back(v); },
         "key.path=value on top of the config (repeatable; the later wins), e.g. --set learner.lr=1e-4")
      ->trigger_on_parse()
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

CLI::Option* add_config_flag(CLI::App& app, ProcessOptions& o, const std::string& flag, const std::string& key,
                             const std::string& help) {
  return app
      .add_option_function<std::string>(
          flag, [&o, key](const std::string& v) { o.sets.push_back(key + "=" + v); }, help + " (--set " + key + "=...)")
      ->trigger_on_parse()
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

Config start_process(const std::string& role, const ProcessOptions& o) {
  Config c = o.config_path.empty() ? parse_config("", "<defaults>", o.sets) : load_config(o.config_path, o.sets);
  if (!o.experiment.empty()) {
    check_experiment_id(o.experiment);
    c.experiment = o.experiment;
  }
  if (o.domain_id >= 0) c.transport.domain_id = static_cast<uint32_t>(o.domain_id);
  if (!o.log_level.empty()) c.logging.level = o.log_level;
  if (c.transport.security.enabled() && c.transport.security.identity.empty())
    c.transport.security.identity = security_identity_for(role);
  check_for_role(c, role);  // what lfh-config check --role refuses, before anything starts
  log::Options lo{role, o.id, c.logging.level, o.log_file};
  if (lo.file.empty() && !c.logging.dir.empty()) {
    std::filesystem::create_directories(c.logging.dir);
    lo.file = c.logging.dir + "/" + role + "-" + o.id + ".log";
  }
  log::init(lo);
  shutdown::install_handlers();
  tune_allocator_for_large_samples();
  return c;
}

void tune_allocator_for_large_samples() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);  // blocks below 256 MiB come from the heap
  mallopt(M_TRIM_THRESHOLD, 1 << 30);    // and freed ones stay there for reuse
  mallopt(M_TOP_PAD, 64 << 20);
}

int run_main(const std::string& role, int (*body)(int, char**), int argc, char** argv) {
  try {
    return body(argc, argv);
  } catch (const std::exception& e) {
    if (spdlog::default_logger()->name() != "") {
      spdlog::critical("{}", e.what());
      spdlog::default_logger()->flush();
    } else {
      std::cerr << role << ": " << e.what() << "\n";
    }
    return 1;
  }
}

}  // namespace lfh
