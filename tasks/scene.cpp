#include "tasks/scene.hpp"

#include <algorithm>
#include <filesystem>

#include "common/config_node.hpp"
#include "common/data_files.hpp"
#include "common/error.hpp"

namespace lfh::tasks {

double Scene::footprint(const std::string& object) const {
  auto it = footprints.find(object);
  if (it == footprints.end()) throw Error("scene '" + name + "': no object '" + object + "'");
  return it->second;
}

std::string tasks_data_file(const std::string& s, const std::string& folder, const std::string& kind) {
  if (std::filesystem::is_regular_file(s)) return s;
  const std::string dir = data_dir(DataKind::Tasks) + "/" + folder;
  const std::string named = dir + "/" + s + ".yaml";
  if (std::filesystem::is_regular_file(named)) return named;
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  throw config::ConfigError("unknown " + kind + " '" + s + "': no such file, and no " + named + " (" + kind +
                            "s: " + known + ")");
}

Scene load_scene(const std::string& s) {
  const std::string path = tasks_data_file(s, "scenes", "scene");
  config::Node root = config::Node::load_file(path);
  Scene scene;
  scene.file = path;
  scene.name = root.get_string("scene", "");
  if (scene.name.empty()) throw config::ConfigError(path + ": 'scene': a name is required");
  root.get_string("description", "");
  scene.model = root.get_string("model", "");
  if (scene.model.empty()) throw config::ConfigError(path + ": 'model': the MJCF file is required");
  // name: footprint, in file order: the scene order.
  config::Node objects = root.section("objects");
  for (const auto& name : objects.keys()) {
    scene.objects.push_back(name);
    scene.footprints[name] = objects.get_double(name, 0, 0.005, 0.5);
  }
  objects.finish();
  scene.fixtures = root.get_string_list("fixtures", {});
  root.finish();
  if (scene.objects.empty()) throw config::ConfigError(path + ": 'objects': the scene has no object");
  return scene;
}

std::string suite_scene(const std::string& suite_path) {
  try {
    const YAML::Node root = YAML::LoadFile(suite_path);
    if (root.IsMap() && root["scene"]) return root["scene"].as<std::string>();
  } catch (const YAML::Exception& e) {
    throw config::ConfigError(suite_path + ": " + e.what());
  }
  return "tabletop";
}

}  // namespace lfh::tasks
