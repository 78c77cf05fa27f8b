// lfh-render-scene: renders a camera of an MJCF scene at its home keyframe to a PNG, to look at
// a scene (or a change to one) without a viewer.
#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>

#include "common/data_files.hpp"
#include "actor/sim/sim.hpp"
#include "common/error.hpp"
#include "common/process.hpp"

namespace {
int body(int argc, char** argv) {
  CLI::App app{"lfh-render-scene: render a scene camera to PNG"};
  std::string scene = lfh::data_dir(lfh::DataKind::Assets) + "/tabletop.xml", camera = "agentview", key = "home", out;
  int size = 256;
  app.add_option("--scene", scene, "MJCF file");
  app.add_option("--camera", camera);
  app.add_option("--key", key, "keyframe to reset to");
  app.add_option("--size", size, "image width and height")->check(CLI::Range(16, 256));
  app.add_option("-o,--output", out, "PNG file")->required();
  CLI11_PARSE(app, argc, argv);
  auto model = std::make_shared<const lfh::sim::Model>(scene);
  lfh::sim::Sim sim(model);
  sim.reset_to_key(key);
  lfh::sim::Renderer renderer(*model, size, size);
  cv::Mat rgb(size, size, CV_8UC3);
  renderer.render(sim.data(), model->camera(camera), rgb.data);
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (!cv::imwrite(out, bgr)) throw lfh::Error("cannot write '" + out + "'");
  std::printf("wrote %s (%dx%d, camera %s)\n", out.c_str(), size, size, camera.c_str());
  return 0;
}
}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-render-scene", body, argc, argv); }
