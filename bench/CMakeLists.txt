# lfh-bench: one binary, a subcommand per measured part (transport now; actor, learner and
# relabeler with their issues). Each prints its figure, a baseline from the same run, and the ratio.
add_executable(lfh-bench main.cpp transport.cpp actor.cpp learner.cpp)
target_link_libraries(lfh-bench PRIVATE lfh_common lfh_sim lfh_policy)
lfh_use_torch_pch(lfh-bench)
