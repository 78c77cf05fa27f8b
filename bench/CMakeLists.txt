# lfh-bench: one binary, a subcommand per measured part (transport, actor, experts, learner,
# relabeler, intake, pipeline, transfer). Each prints its figure, a baseline from the same run, and the ratio.
add_executable(lfh-bench main.cpp transport.cpp actor.cpp learner.cpp relabeler.cpp intake.cpp pipeline.cpp transfer.cpp)
target_link_libraries(lfh-bench PRIVATE lfh_actor lfh_learner lfh_relabel lfh_compare)
target_compile_definitions(lfh-bench PRIVATE LFH_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  LFH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(lfh-bench lfh-vlm-stub)
lfh_use_torch_pch(lfh-bench)
lfh_torch_unity(lfh-bench 2)
lfh_torch_free(main.cpp transport.cpp relabeler.cpp intake.cpp pipeline.cpp)
