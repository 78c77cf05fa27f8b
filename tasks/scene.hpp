// A scene as the grammar sees it: the MJCF model it is rendered from, its movable objects and
// articulated fixtures by the generic names instructions use, and each object's footprint on the
// table. One data file per scene (tasks/scenes/<name>.yaml), so the task library, the tools and
// the actor agree on a scene's names without loading MuJoCo.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "tasks/grammar.hpp"

namespace lfh::tasks {

struct Scene {
  std::string name;                          // "tabletop", "blocks"
  std::string file;                          // the scene file it was read from
  std::string model;                         // MJCF file name, in the assets folder
  std::vector<std::string> objects;          // scene order: the privileged state's order
  std::vector<std::string> fixtures;         // articulated fixtures (joint names), scene order
  std::map<std::string, double> footprints;  // radius on the table, m, per object
  SceneVocabulary vocabulary() const { return {objects, fixtures}; }
  // Throws lfh::Error naming the scene when the object is not one of it.
  double footprint(const std::string& object) const;
};

// A data file named by path, or by name in a folder of the tasks' data (tasks/<folder>/<name>.yaml).
// Throws config::ConfigError for anything else, naming `kind` ("suite", "scene") and the known
// names.
std::string tasks_data_file(const std::string& name_or_path, const std::string& folder, const std::string& kind);

// Reads tasks/scenes/<name>.yaml (or a path to such a file). Throws config::ConfigError naming the
// file and key, or the known scenes for an unknown name.
Scene load_scene(const std::string& name_or_path);

// The scene a suite file names (its `scene:` key, "tabletop" when absent), read without loading
// the suite, which needs the scene's names to parse its instructions.
std::string suite_scene(const std::string& suite_path);

}  // namespace lfh::tasks
