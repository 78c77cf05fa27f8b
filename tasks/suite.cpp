#include "tasks/suite.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "common/config_node.hpp"
#include "common/error.hpp"
#include "common/messages.hpp"
#include "tasks/scene.hpp"

namespace lfh::tasks {
namespace {

uint64_t mix(uint64_t h, uint64_t v) {  // splitmix64 step
  h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  h += 0x9e3779b97f4a7c15ull;
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}

// Three numbers from a YAML list, or a ConfigError naming the file, the key and what it holds.
std::array<double, 3> three_numbers(const std::vector<std::string>& v, const std::string& where,
                                    const std::string& meaning) {
  if (v.size() != 3) throw config::ConfigError(where + ": expected " + meaning);
  try {
    return {std::stod(v[0]), std::stod(v[1]), std::stod(v[2])};
  } catch (const std::exception&) {
    throw config::ConfigError(where + ": expected three numbers");
  }
}

// A layout mapping, object name -> [x, y, yaw]; every name must be an object of the scene.
std::map<std::string, std::array<double, 3>> read_objects(config::Node& layout, const SceneVocabulary& scene,
                                                          const std::string& path) {
  std::map<std::string, std::array<double, 3>> out;
  const std::string at = layout.path();
  for (const auto& name : layout.keys()) {
    if (std::find(scene.objects.begin(), scene.objects.end(), name) == scene.objects.end())
      throw config::ConfigError(path + ": '" + at + "." + name + "': not an object of the scene");
    out[name] = three_numbers(layout.get_string_list(name, {}), path + ": '" + at + "." + name + "'", "[x, y, yaw]");
  }
  layout.finish();
  return out;
}

}  // namespace

InitialState Suite::initial_state(const Task& task, int k) const {
  std::mt19937_64 rng(mix(mix(seed, fnv1a64(reinterpret_cast<const uint8_t*>(task.id.data()), task.id.size())),
                          static_cast<uint64_t>(k)));
  std::uniform_real_distribution<double> xy(-jitter, jitter), yaw(-yaw_jitter, yaw_jitter);
  InitialState s = layout_of(task);
  for (auto& [name, p] : s.objects) {  // map order: deterministic
    p[0] += xy(rng);
    p[1] += xy(rng);
    p[2] += yaw(rng);
  }
  return s;
}

Suite load_suite(const std::string& path, const SceneVocabulary& scene) {
  config::Node root = config::Node::load_file(path);
  Suite s;
  s.file = path;
  s.name = root.get_string("suite", "");
  if (s.name.empty()) throw config::ConfigError(path + ": 'suite': a name is required");
  root.get_string("description", "");
  s.max_steps = static_cast<int>(root.get_int("max_steps", s.max_steps, 1, 1000));
  s.initial_states = static_cast<int>(root.get_int("initial_states", s.initial_states, 1, 100000));
  s.seed = static_cast<uint64_t>(root.get_int("seed", 0, 0, INT64_MAX));
  s.jitter = root.get_double("jitter", s.jitter, 0, 0.2);
  s.yaw_jitter = root.get_double("yaw_jitter", s.yaw_jitter, 0, 3.2);

  s.scene = root.get_string("scene", s.scene);
  config::Node layout = root.section("layout");
  s.layout.objects = read_objects(layout, scene, path);
  const auto gripper = root.get_string_list("gripper", {});
  if (!gripper.empty()) {
    const auto g = three_numbers(gripper, path + ": 'gripper'", "[x, y, z] of the grip site");
    if (g[2] < 0.01 || g[2] > 0.5)
      throw config::ConfigError(path + ": 'gripper': z must be in [0.01, 0.5] m above the table");
    s.layout.gripper = g;
  }
  s.layout.gripper_closed = root.get_bool("gripper_closed", false);
  config::Node fixtures = root.section("fixtures");
  for (const auto& name : fixtures.keys()) {
    if (std::find(scene.fixtures.begin(), scene.fixtures.end(), name) == scene.fixtures.end())
      throw config::ConfigError(path + ": 'fixtures." + name + "': not a fixture of the scene");
    s.layout.fixtures[name] = fixtures.get_double(name, 0, -10, 10);
  }
  fixtures.finish();

  config::Node tasks = root.section("tasks");
  for (const auto& id : tasks.keys()) {
    config::Node t = tasks.section(id);
    Task task;
    task.id = id;
    task.instruction = t.get_string("instruction", "");
    task.max_steps = static_cast<int>(t.get_int("max_steps", s.max_steps, 1, 1000));
    if (t.has("layout")) {
      config::Node tl = t.section("layout");
      InitialState own = s.layout;  // the gripper and fixtures stay the suite's
      own.objects = read_objects(tl, scene, path);
      task.layout = own;
    }
    t.finish();
    try {
      task.goal = parse(task.instruction, scene);
    } catch (const Error& e) {
      throw config::ConfigError(path + ": task '" + id + "': " + e.what());
    }
    s.tasks.push_back(task);
  }
  tasks.finish();
  root.finish();
  if (s.tasks.empty()) throw config::ConfigError(path + ": 'tasks': the suite has no task");
  return s;
}

namespace {
void check_objects(const InitialState& layout, double jitter, const std::map<std::string, double>& footprints,
                   const std::string& where) {
  const double slack = 2 * std::sqrt(2.0) * jitter;  // two objects jittered toward each other
  for (auto a = layout.objects.begin(); a != layout.objects.end(); ++a)
    for (auto b = std::next(a); b != layout.objects.end(); ++b) {
      const double d = std::hypot(a->second[0] - b->second[0], a->second[1] - b->second[1]);
      const double need = footprints.at(a->first) + footprints.at(b->first) + slack;
      if (d < need)
        throw config::ConfigError(where + ": the " + a->first + " and the " + b->first + " are " + std::to_string(d) +
                                  " m apart; with jitter " + std::to_string(jitter) + " they need " +
                                  std::to_string(need) + " m");
    }
}
}  // namespace

void check_layout(const Suite& suite, const std::map<std::string, double>& footprints) {
  check_objects(suite.layout, suite.jitter, footprints, suite.file + ": 'layout'");
  for (const auto& t : suite.tasks)
    if (t.layout) check_objects(*t.layout, suite.jitter, footprints, suite.file + ": 'tasks." + t.id + ".layout'");
}

Suite load_suite(const std::string& path) { return load_suite(path, load_scene(suite_scene(path)).vocabulary()); }

std::string suite_path(const std::string& s) { return tasks_data_file(s, "suites", "suite"); }

}  // namespace lfh::tasks
