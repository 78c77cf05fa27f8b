# lfh_tasks: the task grammar, its predicates and the task suites. No MuJoCo here: the env's
# success check, the oracle relabeler and evaluation all judge goals through this one library.
add_library(lfh_tasks SHARED grammar.cpp predicates.cpp scene.cpp split.cpp suite.cpp privileged.cpp)
target_include_directories(lfh_tasks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lfh_tasks PUBLIC lfh_common)
target_compile_definitions(lfh_tasks PUBLIC LFH_TASKS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
