#include "common/dds.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <thread>

#include "common/error.hpp"
#include "common/topics.hpp"

namespace lfh {

Entity& Entity::operator=(Entity&& o) noexcept {
  if (this != &o) {
    reset();
    handle_ = o.handle_;
    o.handle_ = 0;
  }
  return *this;
}

void Entity::reset() {
  // A parent deleted first has deleted this entity already: ALREADY_DELETED is not an error.
  if (handle_ > 0) dds_delete(handle_);
  handle_ = 0;
}

namespace {

// transport.security's files: each given one, else make_pki.sh's name in `pki` for the identity.
struct SecurityFiles {
  std::string identity_ca, certificate, private_key, permissions_ca, governance, permissions;
};

SecurityFiles security_files(const SecurityConfig& s);

}  // namespace

void check_security_files(const SecurityConfig& s) { security_files(s); }

namespace {

SecurityFiles security_files(const SecurityConfig& s) {
  const auto pick = [&](const std::string& given, const std::string& in_pki, const char* key) {
    const std::string path = given.empty() ? s.pki + "/" + in_pki : given;
    if (!std::filesystem::is_regular_file(path))
      throw Error("transport.security." + std::string(key) + ": '" + path + "' is not a file" +
                  (given.empty() ? " (from transport.security.pki; make one with launch_scripts/make_pki.sh)" : ""));
    return std::filesystem::absolute(path).string();
  };
  const std::string& id = s.identity;
  return {pick(s.identity_ca, "identity_ca.pem", "identity_ca"),
          pick(s.certificate, id + ".pem", "certificate"),
          pick(s.private_key, id + ".key", "private_key"),
          pick(s.permissions_ca, "permissions_ca.pem", "permissions_ca"),
          pick(s.governance, "governance.p7s", "governance"),
          pick(s.permissions, "permissions_" + id + ".p7s", "permissions")};
}

// Cyclone's three builtin plugins (Debian's libddsc finds them in its own folder).
std::string security_xml(const SecurityFiles& f) {
  std::ostringstream x;
  x << "<Security><Authentication>"
    << "<Library initFunction=\"init_authentication\" finalizeFunction=\"finalize_authentication\" "
       "path=\"dds_security_auth\"/>"
    << "<IdentityCA>file:" << f.identity_ca << "</IdentityCA>"
    << "<IdentityCertificate>file:" << f.certificate << "</IdentityCertificate>"
    << "<PrivateKey>file:" << f.private_key << "</PrivateKey></Authentication>"
    << "<AccessControl><Library initFunction=\"init_access_control\" finalizeFunction=\"finalize_access_control\" "
       "path=\"dds_security_ac\"/>"
    << "<PermissionsCA>file:" << f.permissions_ca << "</PermissionsCA>"
    << "<Governance>file:" << f.governance << "</Governance>"
    << "<Permissions>file:" << f.permissions << "</Permissions></AccessControl>"
    << "<Cryptographic><Library initFunction=\"init_crypto\" finalizeFunction=\"finalize_crypto\" "
       "path=\"dds_security_crypto\"/></Cryptographic></Security>";
  return x.str();
}

// The built-in config with `security` (the <Security> element of transport.security, or "").
std::string cyclone_xml_with(const TransportConfig& t, const std::string& security) {
  std::ostringstream x;
  const bool is_address = t.interface.find_first_not_of("0123456789.:") == std::string::npos;
  x << "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\">"
    << "<General><Interfaces><NetworkInterface " << (is_address ? "address" : "name") << "=\""
    << t.interface << "\"/></Interfaces>"
    << "<AllowMulticast>false</AllowMulticast>"
    << "<MaxMessageSize>" << t.max_message_size << "B</MaxMessageSize>"
    << "<FragmentSize>" << t.fragment_size << "B</FragmentSize></General>"
    << "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    << "<MaxAutoParticipantIndex>" << t.max_participant_index << "</MaxAutoParticipantIndex><Peers>";
  for (const auto& p : t.peers) x << "<Peer address=\"" << p << "\"/>";
  x << "</Peers></Discovery>"
    << "<Internal><Watermarks><WhcHigh>" << t.whc_high << "B</WhcHigh></Watermarks>";
  if (t.socket_receive_buffer > 0)
    x << "<SocketReceiveBufferSize min=\"default\" max=\"" << t.socket_receive_buffer << "B\"/>";
  x << "</Internal>" << security << "</Domain></CycloneDDS>";
  return x.str();
}

}  // namespace

std::string cyclone_xml(const TransportConfig& t) { return cyclone_xml_with(t, ""); }

std::string route_source(const std::string& host) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  if (const int rc = getaddrinfo(host.c_str(), "7400", &hints, &res); rc != 0)
    throw Error("transport: cannot resolve host '" + host + "': " + gai_strerror(rc));
  std::string out, why = "no address";
  for (addrinfo* a = res; a && out.empty(); a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype, 0);
    if (fd < 0) continue;
    sockaddr_storage local{};
    socklen_t len = sizeof(local);
    char text[INET6_ADDRSTRLEN] = {0};
    if (connect(fd, a->ai_addr, a->ai_addrlen) != 0) {
      why = std::strerror(errno);
    } else if (getsockname(fd, reinterpret_cast<sockaddr*>(&local), &len) == 0) {
      const void* at = local.ss_family == AF_INET
                           ? static_cast<const void*>(&reinterpret_cast<sockaddr_in*>(&local)->sin_addr)
                           : static_cast<const void*>(&reinterpret_cast<sockaddr_in6*>(&local)->sin6_addr);
      if (inet_ntop(local.ss_family, at, text, sizeof(text))) out = text;
    }
    close(fd);
  }
  freeaddrinfo(res);
  if (out.empty()) throw Error("transport: no route to host '" + host + "' (" + why + ")");
  return out;
}

Domain::Domain(const TransportConfig& given) : id_(given.domain_id) {
  TransportConfig t = given;
  if (t.interface == "auto" && t.cyclone_config.empty()) {
    t.interface = route_source(t.hosts.at(0));
    spdlog::info("transport: interface {} (the route to {}, the first of transport.hosts)", t.interface, t.hosts[0]);
  }
  if (t.security.enabled() && !t.cyclone_config.empty())
    throw Error("transport.security works with lfh's built-in Cyclone config; with transport.cyclone_config '" +
                t.cyclone_config + "' put the Security element in that config instead");
  if (t.cyclone_config == "env") {
    const char* uri = std::getenv("CYCLONEDDS_URI");
    config_uri_ = uri ? uri : "";
    return;
  }
  std::string config, security;
  if (t.security.enabled()) {
    const SecurityFiles f = security_files(t.security);
    security = security_xml(f);
    security_identity_ = t.security.identity.empty() ? "(from " + f.certificate + ")" : t.security.identity;
    permissions_file_ = f.permissions;
  }
  if (t.cyclone_config.empty()) {
    config = cyclone_xml_with(t, security);
    config_uri_ = config;
  } else {
    if (!std::filesystem::exists(t.cyclone_config))
      throw Error("transport.cyclone_config: file '" + t.cyclone_config + "' does not exist");
    config = "file://" + std::filesystem::absolute(t.cyclone_config).string();
    config_uri_ = config;
  }
  const dds_entity_t d = dds_create_domain(t.domain_id, config.c_str());
  if (d == DDS_RETCODE_PRECONDITION_NOT_MET)
    throw Error("dds_create_domain(" + std::to_string(t.domain_id) +
                "): the domain already exists in this process (one lfh::Domain per domain id)");
  domain_ = dds_check(d, "dds_create_domain(" + std::to_string(t.domain_id) + ")");
}

Domain::~Domain() {
  if (domain_ > 0) dds_delete(domain_);
}

Qos::Qos() : q_(dds_create_qos()) {}
Qos::~Qos() { dds_delete_qos(q_); }
Qos::Qos(const Qos& o) : q_(dds_create_qos()) { dds_copy_qos(q_, o.q_); }

// Cyclone says why DDS Security refused a participant only in its log: keep its errors while
// the participant is created, to put them in the exception.
namespace {
struct LogLines {
  std::mutex mutex;  // Cyclone may call the sink from several threads at once
  std::vector<std::string> errors;
};
// Everything still goes to stderr, as Cyclone's own sink would write it; errors are also kept.
void remember_log_line(void* arg, const dds_log_data_t* d) {
  std::fwrite(d->message, 1, d->size, stderr);
  if (!(d->priority & (DDS_LC_ERROR | DDS_LC_FATAL))) return;
  auto* lines = static_cast<LogLines*>(arg);
  std::lock_guard<std::mutex> lock(lines->mutex);
  lines->errors.emplace_back(d->message, d->size);
}
}  // namespace

Participant::Participant(const Domain& domain, const std::string& partition)
    : partition_(partition),
      security_identity_(domain.security_identity()),
      permissions_file_(domain.permissions_file()) {
  LogLines log;
  if (!security_identity_.empty()) dds_set_log_sink(remember_log_line, &log);
  const dds_entity_t pp = dds_create_participant(domain.id(), nullptr, nullptr);
  if (!security_identity_.empty()) dds_set_log_sink(nullptr, nullptr);
  if (pp < 0 && !security_identity_.empty()) {
    std::string why;
    for (auto& e : log.errors) why += (why.empty() ? "" : "; ") + e.substr(0, e.find_last_not_of("\n") + 1);
    if (why.empty())
      throw Error("dds_create_participant(domain " + std::to_string(domain.id()) + ") failed with DDS Security on (" +
                  dds_strretcode(pp) + "; identity '" + security_identity_ + "', permissions " + permissions_file_ +
                  ")");
    throw Error("DDS Security refused this process's identity '" + security_identity_ + "' (permissions " +
                permissions_file_ + "): " + why +
                ". A governance or permissions file changed after it was signed, a grant outside its validity, "
                "a subject that is not the certificate's, or a certificate of another CA: remake them with "
                "launch_scripts/make_pki.sh");
  }
  participant_ = Entity(dds_check(pp, "dds_create_participant(domain " + std::to_string(domain.id()) + ")"));
  Qos q;
  dds_qset_partition1(q.get(), partition.c_str());
  publisher_ = Entity(dds_check(dds_create_publisher(participant_.get(), q.get(), nullptr), "dds_create_publisher"));
  subscriber_ = Entity(dds_check(dds_create_subscriber(participant_.get(), q.get(), nullptr), "dds_create_subscriber"));
}

dds_entity_t Participant::create_writer(TopicId id, const dds_qos_t* qos, const std::string& what) {
  const dds_entity_t w = dds_create_writer(publisher_.get(), topic(id), qos, nullptr);
  if (w == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY)
    throw Error("DDS Security: identity '" + security_identity_ + "' may not publish " + topic_info(id).name +
                " (its permissions: " + permissions_file_ + ")");
  return dds_check(w, "dds_create_writer(" + what + ")");
}

dds_entity_t Participant::topic(TopicId id) {
  auto it = topics_.find(static_cast<int>(id));
  if (it != topics_.end()) return it->second;
  const TopicInfo& info = topic_info(id);
  const dds_entity_t t = dds_check(dds_create_topic(participant_.get(), info.descriptor, info.name, nullptr, nullptr),
                                   std::string("dds_create_topic(") + info.name + ")");
  topics_[static_cast<int>(id)] = t;
  return t;
}

size_t matched_count(dds_entity_t e) {
  dds_publication_matched_status_t pm;
  if (dds_get_publication_matched_status(e, &pm) == DDS_RETCODE_OK) return pm.current_count;
  dds_subscription_matched_status_t sm;
  dds_check(dds_get_subscription_matched_status(e, &sm), "dds_get_subscription_matched_status");
  return sm.current_count;
}

bool wait_for_matches(dds_entity_t e, size_t n, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matched_count(e) < n) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace lfh
