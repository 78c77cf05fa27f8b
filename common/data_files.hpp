// Where the data files lfh reads at run time live — the task grammar and suites, the scene, the
// relabeler's prompts, the robot page, the experiment runner's methods and plans — so that a node with only an
// installed tree (or a copy of the data) runs every role. In order:
//   1. $LFH_DATA, one folder holding tasks/, assets/, prompts/, page/ and experiments/;
//   2. an installed tree beside the binary: <the binary's folder>/../share/lfh (cmake --install);
//   3. the source tree the binary was built from.
// The first that holds the kind's folder is taken.
#pragma once

#include <string>

namespace lfh {

enum class DataKind { Tasks, Assets, Prompts, Page, Experiments };

// The folder of `kind`; throws lfh::Error naming the places it looked in when none holds it.
std::string data_dir(DataKind kind);

}  // namespace lfh
