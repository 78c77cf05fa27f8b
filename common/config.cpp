#include "common/config.hpp"

#include "common/config_node.hpp"

namespace lfh {
namespace {

TransportConfig parse_transport(config::Node n) {
  TransportConfig t;
  t.domain_id = static_cast<uint32_t>(n.get_int("domain_id", t.domain_id, 0, 230));
  t.cyclone_config = n.get_string("cyclone_config", t.cyclone_config);
  t.interface = n.get_string("interface", t.interface);
  t.peers = n.get_string_list("peers", t.peers);
  t.max_participant_index = static_cast<int>(n.get_int("max_participant_index", t.max_participant_index, 1, 120));
  t.max_message_size = n.get_int("max_message_size", t.max_message_size, 1400, 65500);
  t.fragment_size = n.get_int("fragment_size", t.fragment_size, 1025, 64000);
  t.whc_high = n.get_int("whc_high", t.whc_high, 1 << 16, int64_t{1} << 32);
  t.socket_receive_buffer = n.get_int("socket_receive_buffer", t.socket_receive_buffer, 0, int64_t{1} << 30);
  n.finish();
  if (t.fragment_size > t.max_message_size - 256)
    throw config::ConfigError(n.file() + ": 'transport.fragment_size' (" + std::to_string(t.fragment_size) +
                              ") must be at least 256 bytes below 'transport.max_message_size' (" +
                              std::to_string(t.max_message_size) + ")");
  return t;
}

LoggingConfig parse_logging(config::Node n) {
  LoggingConfig l;
  l.level = n.get_enum("level", l.level, {"trace", "debug", "info", "warn", "error"});
  l.dir = n.get_string("dir", l.dir);
  n.finish();
  return l;
}

Config parse(config::Node root) {
  Config c;
  c.source = root.file();
  c.experiment = root.get_string("experiment", c.experiment);
  try {
    check_experiment_id(c.experiment);
  } catch (const Error& e) {
    throw config::ConfigError(root.file() + ": 'experiment': " + e.what());
  }
  c.transport = parse_transport(root.section("transport"));
  c.logging = parse_logging(root.section("logging"));
  root.finish();
  return c;
}

}  // namespace

Config load_config(const std::string& path) { return parse(config::Node::load_file(path)); }

Config parse_config(const std::string& text, const std::string& name) {
  return parse(config::Node::parse(text, name));
}

void check_experiment_id(const std::string& id) {
  if (id.empty() || id.size() > 100) throw Error("experiment id must be 1 to 100 characters long");
  for (char ch : id) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                    ch == '-' || ch == '.';
    if (!ok) throw Error("experiment id '" + id + "' may only hold letters, digits, '_', '-' and '.'");
  }
}

}  // namespace lfh
