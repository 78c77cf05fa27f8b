#include "actor/robot/episode_store.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstring>
#include <filesystem>

#include "common/error.hpp"
#include "common/file_io.hpp"

namespace fs = std::filesystem;

namespace lfh::robot {
namespace {

// 02: a byte per step after its state, 1 where a person drove it (an intervention). 01 (earlier
// builds, no such byte) is still read, so their pending episodes resume.
constexpr char kMagic[8] = {'L', 'F', 'H', 'E', 'P', 'I', '0', '2'};
constexpr char kMagic01[8] = {'L', 'F', 'H', 'E', 'P', 'I', '0', '1'};

void write_atomic(const std::string& path, const std::string& bytes) {
  write_file_atomic(path, bytes, "episode store");
}

std::string read_all(const std::string& path) { return read_file(path, "episode store"); }

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

class Cursor {
 public:
  Cursor(const std::string& bytes, std::string path) : b_(bytes), path_(std::move(path)) {}
  template <class T>
  T get() {
    T v;
    need(sizeof v);
    std::memcpy(&v, b_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  void bytes(void* out, size_t n) {
    need(n);
    std::memcpy(out, b_.data() + at_, n);
    at_ += n;
  }
  // A count read from the file, bounded by what the rest of the file can hold.
  uint32_t count(size_t each) {
    const uint32_t n = get<uint32_t>();
    if (each > 0 && n > (b_.size() - at_) / each) fail("a count of " + std::to_string(n) + " the file cannot hold");
    return n;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error("episode store: " + path_ + " is damaged at byte " + std::to_string(at_) + ": " + what);
  }
  bool done() const { return at_ == b_.size(); }

 private:
  void need(size_t n) const {
    if (b_.size() - at_ < n) fail("it ends early");
  }
  const std::string& b_;
  std::string path_;
  size_t at_ = 0;
};

void put_floats(std::string& out, const std::vector<float>& v) {
  put(out, static_cast<uint32_t>(v.size()));
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
}

void put_state(std::string& out, const PrivilegedState& p) {
  put_floats(out, p.object_pose);
  put_floats(out, p.fixture_qpos);
  put(out, static_cast<uint32_t>(p.touching.size()));
  out.append(reinterpret_cast<const char*>(p.touching.data()), p.touching.size());
}

std::vector<float> get_floats(Cursor& c) {
  std::vector<float> v(c.count(sizeof(float)));
  c.bytes(v.data(), v.size() * sizeof(float));
  return v;
}

PrivilegedState get_state(Cursor& c) {
  PrivilegedState p;
  p.object_pose = get_floats(c);
  p.fixture_qpos = get_floats(c);
  p.touching.resize(c.count(1));
  c.bytes(p.touching.data(), p.touching.size());
  return p;
}

std::string encode_steps(const std::vector<Step>& steps, const PrivilegedState& final_state) {
  std::string out(kMagic, sizeof kMagic);
  put(out, static_cast<uint32_t>(steps.size()));
  for (const Step& s : steps) {
    put(out, s.frame.width);
    put(out, s.frame.height);
    put(out, s.frame.channels);
    put(out, static_cast<int32_t>(s.frame.encoding));
    put(out, static_cast<uint32_t>(s.frame.data.size()));
    out.append(reinterpret_cast<const char*>(s.frame.data.data()), s.frame.data.size());
    put(out, static_cast<uint32_t>(s.proprio.size()));
    out.append(reinterpret_cast<const char*>(s.proprio.data()), s.proprio.size() * sizeof(float));
    put(out, static_cast<uint32_t>(s.action.size()));
    out.append(reinterpret_cast<const char*>(s.action.data()), s.action.size() * sizeof(float));
    put(out, s.logprob);
    put_state(out, s.state);
    put(out, static_cast<uint8_t>(s.human));
  }
  put_state(out, final_state);
  return out;
}

std::vector<Step> decode_steps(const std::string& bytes, const std::string& path, PrivilegedState& final_state) {
  Cursor c(bytes, path);
  char magic[8];
  c.bytes(magic, sizeof magic);
  const bool v1 = std::memcmp(magic, kMagic01, sizeof magic) == 0;
  if (!v1 && std::memcmp(magic, kMagic, sizeof magic) != 0) c.fail("not an lfh episode file (magic)");
  std::vector<Step> steps(c.count(20));
  for (Step& s : steps) {
    s.frame.width = c.get<uint16_t>();
    s.frame.height = c.get<uint16_t>();
    s.frame.channels = c.get<uint16_t>();
    s.frame.encoding = static_cast<ImageEncoding>(c.get<int32_t>());
    s.frame.data.resize(c.count(1));
    c.bytes(s.frame.data.data(), s.frame.data.size());
    s.proprio.resize(c.count(sizeof(float)));
    c.bytes(s.proprio.data(), s.proprio.size() * sizeof(float));
    s.action.resize(c.count(sizeof(float)));
    c.bytes(s.action.data(), s.action.size() * sizeof(float));
    s.logprob = c.get<float>();
    s.state = get_state(c);
    s.human = !v1 && c.get<uint8_t>() != 0;
  }
  final_state = get_state(c);
  if (!c.done()) c.fail("bytes after the last step");
  return steps;
}

void write_episode_files(const std::string& d, const Trajectory& t) {
  fs::create_directories(d);
  write_atomic(d + "/steps.bin", encode_steps(t.steps, t.final_state));
  for (size_t j = 0; j < t.relabel_frames.size(); ++j) {
    const auto& f = t.relabel_frames[j].data;
    write_atomic(d + "/relabel_" + std::to_string(j) + ".jpg", std::string(f.begin(), f.end()));
  }
  nlohmann::json meta = {{"steps", t.steps.size()},
                         {"termination", t.termination},
                         {"relabel_frame_steps", t.relabel_frame_steps},
                         {"relabel_size", t.relabel_frames.empty() ? 0 : t.relabel_frames[0].width}};
  write_atomic(d + "/episode.json", meta.dump(1) + "\n");  // last: the episode is complete
}

nlohmann::json read_json(const std::string& path) {
  try {
    return nlohmann::json::parse(read_all(path));
  } catch (const nlohmann::json::exception& e) {
    throw Error("episode store: " + path + " is not valid JSON (" + e.what() + ")");
  }
}

}  // namespace

EpisodeStore::EpisodeStore(std::string dir) : dir_(std::move(dir)) { fs::create_directories(dir_ + "/pending"); }

std::optional<PendingGroup> EpisodeStore::pending() const {
  const std::string path = dir_ + "/pending/group.json";
  if (!fs::exists(path)) return std::nullopt;
  const nlohmann::json j = read_json(path);
  try {
    return PendingGroup{j.at("group_id"),       j.at("task_id"), j.at("instruction"),
                        j.at("policy_version"), j.at("k"),       j.at("initial_state")};
  } catch (const nlohmann::json::exception& e) {
    throw Error("episode store: " + path + ": " + e.what());
  }
}

void EpisodeStore::begin(const PendingGroup& g) {
  fs::remove_all(dir_ + "/pending");
  fs::create_directories(dir_ + "/pending");
  const nlohmann::json j = {{"group_id", g.group_id},
                            {"task_id", g.task_id},
                            {"instruction", g.instruction},
                            {"policy_version", g.policy_version},
                            {"k", g.k},
                            {"initial_state", g.initial_state}};
  write_atomic(dir_ + "/pending/group.json", j.dump(1) + "\n");
}

std::string EpisodeStore::episode_dir(int i) const { return dir_ + "/pending/ep" + std::to_string(i); }

int EpisodeStore::episodes() const {
  int n = 0;
  while (fs::exists(episode_dir(n) + "/episode.json")) ++n;
  return n;
}

void EpisodeStore::save_episode(int i, const Trajectory& t) { write_episode_files(episode_dir(i), t); }

Trajectory EpisodeStore::load_episode(int i) const {
  const std::string d = episode_dir(i);
  const nlohmann::json meta = read_json(d + "/episode.json");
  Trajectory t;
  t.steps = decode_steps(read_all(d + "/steps.bin"), d + "/steps.bin", t.final_state);
  try {
    t.termination = meta.at("termination");
    t.relabel_frame_steps = meta.at("relabel_frame_steps").get<std::vector<uint32_t>>();
    const uint16_t size = meta.at("relabel_size");
    for (size_t j = 0; j < t.relabel_frame_steps.size(); ++j) {
      const std::string jpg = read_all(d + "/relabel_" + std::to_string(j) + ".jpg");
      t.relabel_frames.push_back({size, size, 3, ImageEncoding::Jpeg, std::vector<uint8_t>(jpg.begin(), jpg.end())});
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error("episode store: " + d + "/episode.json: " + e.what());
  }
  if (t.steps.size() != meta.value("steps", size_t{0}))
    throw Error("episode store: " + d + " holds " + std::to_string(t.steps.size()) + " steps, its episode.json says " +
                meta.value("steps", std::string("?")));
  if (const auto l = label(i)) {
    t.success = *l == 1;
    t.reward = *l == 1 ? 1.f : *l == 2 ? 0.5f : 0.f;  // unsure: half, as the relabeler scores it
  }
  return t;
}

std::string EpisodeStore::video_path(int i) const { return episode_file(i, "video.mp4"); }

std::string EpisodeStore::episode_file(int i, const std::string& name) const { return episode_dir(i) + "/" + name; }

void EpisodeStore::abort_episode(int i, const Trajectory& t, const std::string& why) {
  const auto stamp = std::chrono::system_clock::now().time_since_epoch() / std::chrono::milliseconds(1);
  const std::string d = dir_ + "/aborted/" + (pending() ? pending()->group_id : "nogroup") + "-ep" + std::to_string(i) +
                        "-" + std::to_string(stamp);
  write_episode_files(d, t);
  write_atomic(d + "/aborted.txt", why + "\n");
  if (fs::exists(video_path(i))) fs::rename(video_path(i), d + "/video.mp4");
  fs::remove_all(episode_dir(i));
}

namespace {
const char* kLabels[] = {"failure", "success", "unsure"};
}

void EpisodeStore::save_label(int i, int label) {
  if (label < 0 || label > 2) throw Error("episode store: label " + std::to_string(label) + " is not 0, 1 or 2");
  const nlohmann::json j = {{"label", kLabels[label]},
                            {"success", label == 1},
                            {"time_ns", std::chrono::system_clock::now().time_since_epoch().count()}};
  write_atomic(episode_dir(i) + "/reward.json", j.dump() + "\n");
}

std::optional<int> EpisodeStore::label(int i) const {
  const std::string path = episode_dir(i) + "/reward.json";
  if (!fs::exists(path)) return std::nullopt;
  const nlohmann::json j = read_json(path);
  if (j.contains("label") && j["label"].is_string()) {  // earlier builds wrote only "success"
    for (int l = 0; l < 3; ++l)
      if (j["label"] == kLabels[l]) return l;
    throw Error("episode store: " + path + ": label '" + j["label"].get<std::string>() +
                "' is none of failure, success, unsure");
  }
  if (!j.contains("success") || !j["success"].is_boolean())
    throw Error("episode store: " + path + " has no label and no boolean 'success'");
  return j["success"].get<bool>() ? 1 : 0;
}

void EpisodeStore::published() {
  const auto g = pending();
  if (!g) return;
  fs::create_directories(dir_ + "/published");
  const std::string to = dir_ + "/published/" + g->group_id;
  fs::remove_all(to);
  fs::rename(dir_ + "/pending", to);
  fs::create_directories(dir_ + "/pending");
}

}  // namespace lfh::robot
