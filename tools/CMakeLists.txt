# The command-line tools around the topics (record, replay, status), recordings of an older
# schema (upgrade) and the config (lfh-config).
foreach(tool record replay status config upgrade)
  add_executable(lfh-${tool} ${tool}.cpp)
  lfh_front_end(lfh-${tool})
  target_link_libraries(lfh-${tool} PRIVATE lfh_common)
endforeach()
# lfh-config check refuses a franka config where lfh-robot-actor would (actor/robot/CMakeLists.txt).
target_compile_definitions(lfh-config PRIVATE LFH_HAVE_FRANKA=$<BOOL:${LFH_HAVE_FRANKA}>)

# The VLM stand-in for the openai backend's tests and lfh-bench relabeler.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(lfh-vlm-stub vlm_stub.cpp)
target_link_libraries(lfh-vlm-stub PRIVATE lfh_common PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)

# lfh-compare: a comparison's statistics (means and standard errors over seeds, paired
# differences, the sample-efficiency ratio's bootstrap); the statistics are a library the tests use.
# The arithmetic (compare_stats) is a library of its own: lfh-bench transfer uses it too.
add_library(lfh_compare STATIC compare_stats.cpp)
target_include_directories(lfh_compare PUBLIC ${PROJECT_SOURCE_DIR})
add_library(lfh_compare_report STATIC compare_load.cpp compare_report.cpp)
target_link_libraries(lfh_compare_report PUBLIC lfh_compare lfh_common lfh_tasks nlohmann_json::nlohmann_json)
add_executable(lfh-compare compare.cpp)
lfh_front_end(lfh-compare)
target_link_libraries(lfh-compare PRIVATE lfh_compare_report)

# lfh-suite: the blocks world's suites by construction (tasks/split.hpp).
add_executable(lfh-suite suite.cpp)
lfh_front_end(lfh-suite)
target_link_libraries(lfh-suite PRIVATE lfh_tasks lfh_common)
