// The experiment config: one YAML file per experiment, read by every process, validated on
// load (unknown keys, wrong types and out-of-range values are errors naming file, line and key).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lfh {

// How a process joins the DDS domain.
struct TransportConfig {
  uint32_t domain_id = 0;
  // "" : the built-in config generated from the fields below (loopback, explicit peers);
  // "env": whatever CYCLONEDDS_URI says; anything else: a path to a Cyclone XML file.
  std::string cyclone_config;
  std::string interface = "127.0.0.1";          // address or name of the network interface
  std::vector<std::string> peers = {"127.0.0.1"};  // unicast discovery peers (no multicast)
  int max_participant_index = 64;                // processes per host and domain
  int64_t max_message_size = 65500;              // UDP payload, bytes
  int64_t fragment_size = 64000;                 // DDSI fragment, bytes
  int64_t whc_high = 64 << 20;                   // writer history high-water mark, bytes
  int64_t socket_receive_buffer = 8 << 20;       // requested SO_RCVBUF, bytes
};

struct LoggingConfig {
  std::string level = "info";
  std::string dir;  // "" : stderr only
};

struct Config {
  std::string experiment = "default";
  TransportConfig transport;
  LoggingConfig logging;
  std::string source;  // the file it came from, or "<defaults>"
};

// Loads and validates `path`; throws config::ConfigError.
Config load_config(const std::string& path);
// Validates YAML text (`name` stands for the file in messages).
Config parse_config(const std::string& text, const std::string& name);

// An experiment id becomes a DDS partition: letters, digits, '_', '-', '.' only.
void check_experiment_id(const std::string& id);

}  // namespace lfh
