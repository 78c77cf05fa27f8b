// The MuJoCo side of the simulated robot: the model (loaded once, shared read-only), one
// simulation state per env, and one offscreen OSMesa renderer per thread.
#pragma once

#include <memory>
#include <string>
#include <vector>

struct mjModel_;
struct mjData_;
typedef struct mjModel_ mjModel;
typedef struct mjData_ mjData;

namespace lfh::sim {

// Routes MuJoCo's errors into lfh::Error exceptions and its warnings into the log, instead
// of its default handler, which prints and exits (or waits on stdin). Idempotent.
void install_mujoco_handlers();

// A loaded model. Constant after load; share it between the envs of a pool.
class Model {
 public:
  // Loads an MJCF file; throws lfh::Error with MuJoCo's message and the path.
  explicit Model(const std::string& path);
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
  const mjModel* get() const { return m_; }
  // Ids by name; throw lfh::Error naming the kind and the name when absent.
  int body(const std::string& name) const;
  int joint(const std::string& name) const;
  int camera(const std::string& name) const;
  int key(const std::string& name) const;

 private:
  mjModel* m_ = nullptr;
};

// One simulation state (mjData) of a shared model.
class Sim {
 public:
  explicit Sim(std::shared_ptr<const Model> model);
  ~Sim();
  Sim(const Sim&) = delete;
  Sim& operator=(const Sim&) = delete;

  const Model& model() const { return *model_; }
  mjData* data() { return d_; }
  const mjData* data() const { return d_; }

  void reset_to_key(const std::string& key);
  // Advances n physics steps. Returns false (and leaves the state as it is) when the state
  // became non-finite or MuJoCo flagged an unstable acceleration: the episode must end.
  bool step(int n);
  // Why the last step() returned false.
  const std::string& instability() const { return instability_; }

  // World position (3) and orientation quaternion (w x y z) of a body.
  void body_pose(int body, double pos[3], double quat[4]) const;

 private:
  std::shared_ptr<const Model> model_;
  mjData* d_ = nullptr;
  std::string instability_;
};

// Offscreen rendering through OSMesa: one context per renderer, used by one thread at a time.
class Renderer {
 public:
  // width x height must fit the model's <visual><global offwidth offheight>.
  Renderer(const Model& model, int width, int height);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders `camera` and writes width*height*3 bytes of RGB, top row first.
  void render(const mjData* d, int camera, uint8_t* rgb);
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const mjModel* m_;
  int width_, height_;
};

// Pixel (column, row; top-left origin) where world point p projects in `camera`'s image of
// the given size; false when p is behind the camera.
bool project(const mjModel* m, const mjData* d, int camera, const double p[3], int width, int height, double* col,
             double* row);

}  // namespace lfh::sim
