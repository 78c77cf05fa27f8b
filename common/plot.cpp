#include "common/plot.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "common/error.hpp"
#include "common/file_io.hpp"
#include "common/subprocess.hpp"

namespace lfh::plot {

void gnuplot(const std::string& png, const std::string& script,
             const std::vector<std::pair<std::string, std::string>>& blocks) {
  const std::filesystem::path scratch = std::filesystem::temp_directory_path() /
                                        ("lfh-plot-" + std::to_string(getpid()) + "-" +
                                         std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
  std::filesystem::create_directories(scratch);
  struct Remove {
    const std::filesystem::path& p;
    ~Remove() {
      std::error_code ec;
      std::filesystem::remove_all(p, ec);
    }
  } remove{scratch};
  std::string text = "set terminal pngcairo size 1000,600 font \"DejaVu Sans,11\" noenhanced\n";
  text += "set output '" + png + "'\n";
  for (const auto& [name, data] : blocks) text += "$" + name + " << EOD\n" + data + "EOD\n";
  text += script;
  write_file_atomic((scratch / "plot.gp").string(), text, "plot");
  Subprocess p({"gnuplot", (scratch / "plot.gp").string()}, scratch.string());
  const int rc = p.wait(std::chrono::seconds(60));
  if (rc != 0)
    throw Error("plot: gnuplot (apt-get install gnuplot-nox) failed with " + std::to_string(rc) + " writing " + png +
                ": " + p.err());
}

}  // namespace lfh::plot
