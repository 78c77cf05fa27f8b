// Pictures from numbers for the C++ tools: a gnuplot script (Debian's gnuplot-nox) run on one
// data block, written as a PNG. The shell launchers have launch_scripts/plot.sh for the same.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace lfh::plot {

// Runs gnuplot with `script`, in which each data block is `$NAME` (whitespace-separated
// columns, a row per line, strings quoted), writing `png` (pngcairo, 1000x600). Throws
// lfh::Error with gnuplot's own message when it is missing or fails.
void gnuplot(const std::string& png, const std::string& script,
             const std::vector<std::pair<std::string, std::string>>& blocks);
// One block, named DATA.
inline void gnuplot(const std::string& png, const std::string& script, const std::string& data) {
  gnuplot(png, script, {{"DATA", data}});
}

}  // namespace lfh::plot
