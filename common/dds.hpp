// RAII over Cyclone DDS's C API: the domain (with lfh's Cyclone config), the participant of one
// experiment (its partition), and the QoS object. Every failed call throws lfh::DdsError naming
// the call and the return code.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <map>
#include <string>

#include "common/config.hpp"

namespace lfh {

enum class TopicId;

// Owns one dds_entity_t and deletes it (with its children) on destruction.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity() { reset(); }
  Entity(Entity&& o) noexcept : handle_(o.handle_) { o.handle_ = 0; }
  Entity& operator=(Entity&& o) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const { return handle_; }
  void reset();

 private:
  dds_entity_t handle_ = 0;
};

// The built-in Cyclone XML for a transport config: one interface, unicast discovery through
// explicit peers (no multicast), and limits that carry samples of tens of MiB.
std::string cyclone_xml(const TransportConfig& t);

// Throws lfh::Error naming the key when a file of transport.security (for s.identity) is not
// there: what joining the domain would refuse.
void check_security_files(const SecurityConfig& s);

// The local address this host would send from to reach `host` (an address or a name): a UDP
// socket connected there asks the routing table without sending anything. Throws lfh::Error
// naming the host when it cannot be resolved or reached by any route.
std::string route_source(const std::string& host);

// The DDS domain of this process. With transport.cyclone_config = "env" it defers to
// CYCLONEDDS_URI; otherwise it creates the domain with lfh's config (built-in or from a file).
class Domain {
 public:
  explicit Domain(const TransportConfig& t);
  ~Domain();
  Domain(const Domain&) = delete;
  Domain& operator=(const Domain&) = delete;
  uint32_t id() const { return id_; }
  // What the domain was configured with, in the form CYCLONEDDS_URI takes (for ddsperf, logs).
  const std::string& config_uri() const { return config_uri_; }
  // With transport.security: the identity and its permissions file, for errors; else "".
  const std::string& security_identity() const { return security_identity_; }
  const std::string& permissions_file() const { return permissions_file_; }

 private:
  uint32_t id_;
  std::string config_uri_;
  std::string security_identity_, permissions_file_;
  dds_entity_t domain_ = 0;  // 0 when deferring to CYCLONEDDS_URI
};

// A QoS object, created, set and deleted in one place.
class Qos {
 public:
  Qos();
  ~Qos();
  Qos(const Qos& o);
  Qos& operator=(const Qos&) = delete;
  dds_qos_t* get() const { return q_; }

 private:
  dds_qos_t* q_;
};

// One participant in one experiment's partition, with its publisher and subscriber, and the
// topics created on first use.
class Participant {
 public:
  Participant(const Domain& domain, const std::string& partition);
  dds_entity_t handle() const { return participant_.get(); }
  dds_entity_t publisher() const { return publisher_.get(); }
  dds_entity_t subscriber() const { return subscriber_.get(); }
  dds_entity_t topic(TopicId id);
  const std::string& partition() const { return partition_; }
  // A writer on `id` in this participant's partition. Throws lfh::Error; under DDS Security one
  // this identity's permissions do not allow says so, naming the topic and the permissions file.
  dds_entity_t create_writer(TopicId id, const dds_qos_t* qos, const std::string& what);

 private:
  std::string partition_;
  std::string security_identity_, permissions_file_;
  Entity participant_;  // owns the publisher, subscriber and topics
  Entity publisher_;
  Entity subscriber_;
  std::map<int, dds_entity_t> topics_;
};

// Blocks until `reader_or_writer` has at least n matches or the timeout passes.
bool wait_for_matches(dds_entity_t reader_or_writer, size_t n, std::chrono::milliseconds timeout);
size_t matched_count(dds_entity_t reader_or_writer);

}  // namespace lfh
