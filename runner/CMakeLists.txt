# The experiment runner: plans and method names as data, supervised runs in lanes, the stages
# around them (initial policy, evaluations, reports). No torch: it starts the processes that
# use it.
add_library(lfh_runner STATIC methods.cpp plan.cpp child.cpp console.cpp context.cpp train_run.cpp stages.cpp
  experiment.cpp)
target_include_directories(lfh_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lfh_runner PUBLIC lfh_common nlohmann_json::nlohmann_json Threads::Threads)
add_executable(lfh-experiment main.cpp)
lfh_front_end(lfh-experiment)
target_link_libraries(lfh-experiment PRIVATE lfh_runner)
