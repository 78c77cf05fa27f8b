cmake_minimum_required(VERSION 3.22)
project(lfh VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Every object is compiled with -fPIC, executables' too: then all targets that include torch
# share one set of flags and can reuse one precompiled torch header (policy/CMakeLists.txt);
# -fPIE for executables would make gcc refuse the header built with -fPIC.
add_compile_options(-fPIC)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
# Line tables (-g1), not full debug info, in the default build: backtraces, gdb's `bt` and perf
# still name file and line, and a fresh build takes a third less (full -g is most of the time of
# a torch translation unit; docs/PERFORMANCE.md, Build). -DLFH_FULL_DEBUG_INFO=ON for variables
# and types in the debugger.
option(LFH_FULL_DEBUG_INFO "RelWithDebInfo with full debug info (-g) instead of line tables (-g1)" OFF)
if(NOT LFH_FULL_DEBUG_INFO)
  set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG")
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG")
endif()

# Every executable lands in build/bin, every library in build/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)
# Installed (cmake --install build --prefix P, or launch_scripts/build.sh --prefix P): binaries
# in P/bin find their libraries in P/lib, and every data file they read is in P/share/lfh
# (common/data_files.hpp), so a node with only P runs every role.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib")

# Two cores: ccache makes a re-configure or a branch switch cheap. The base dir and NOHASHDIR
# (with -g ccache otherwise hashes the build directory) let a fresh clone elsewhere hit the
# entries of the translation units without torch (its debug info then names the first build's
# directory); the ones with the precompiled torch header still miss there, as the .gch differs
# per directory (docs/PERFORMANCE.md, Build). The sloppiness and -fpch-preprocess let those be
# cached at all, for rebuilds in one checkout.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(LFH_CCACHE ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
      ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${LFH_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${LFH_CCACHE})
  add_compile_options(-fpch-preprocess)
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter -Winvalid-pch)

# The command-line front ends (a main: parse the options, wire the libraries, run their loop)
# compile at -O1: their work runs in the libraries, which keep -O2, and CLI11's option code is
# most of such a unit's compile time, spent in the optimiser (docs/PERFORMANCE.md, Build).
# lfh-bench keeps -O2: it measures.
function(lfh_front_end target)
  target_compile_options(${target} PRIVATE -O1)
endfunction()

find_package(CycloneDDS REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(Threads REQUIRED)
# Imported targets (torch, OpenCV) are visible in the directory that finds them and below:
# find them here.
find_package(Torch REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

enable_testing()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(tasks)
add_subdirectory(policy)
add_subdirectory(actor/sim)
add_subdirectory(actor)
add_subdirectory(actor/robot)
add_subdirectory(learner)
add_subdirectory(relabeler)
add_subdirectory(tools)
add_subdirectory(runner)
add_subdirectory(bench)
add_subdirectory(tests)

# What `cmake --install` puts under the prefix: the binaries, the shared libraries, the data
# files (tasks and suites, the scene, the relabeler's prompts, the robot page) and the shipped
# base policy.
install(TARGETS lfh-actor lfh-eval lfh-render-scene lfh-robot-actor lfh-learner lfh-relabeler lfh-record
                lfh-replay lfh-status lfh-config lfh-upgrade lfh-vlm-stub lfh-compare lfh-bench lfh-experiment
        RUNTIME DESTINATION bin)
install(TARGETS lfh_common lfh_video lfh_tasks lfh_policy lfh_sim lfh_actor lfh_robot lfh_learner lfh_relabel
        LIBRARY DESTINATION lib)
install(DIRECTORY tasks/ DESTINATION share/lfh/tasks FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY actor/sim/assets/ DESTINATION share/lfh/assets)
install(DIRECTORY relabeler/prompts/ DESTINATION share/lfh/prompts)
install(DIRECTORY actor/robot/page/ DESTINATION share/lfh/page)
install(DIRECTORY experiments/ DESTINATION share/lfh/experiments FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY data/base_policy data/blocks_base_policy DESTINATION share/lfh)
