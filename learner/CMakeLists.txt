# lfh_learner: the learner's math and loop (loss terms, batches, the update, SFT, exploration
# noise, the DDS training loop, the subcommands) on top of lfh_policy; lfh-learner is its command line.
add_library(lfh_learner SHARED loss.cpp pack.cpp batch.cpp update.cpp value.cpp sft.cpp exploration.cpp
  eval_book.cpp inbox.cpp run_state.cpp step_record.cpp train.cpp work_planner.cpp commands.cpp)
target_include_directories(lfh_learner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lfh_learner PUBLIC lfh_policy PRIVATE nlohmann_json::nlohmann_json)
lfh_use_torch_pch(lfh_learner)
lfh_torch_unity(lfh_learner 4)
lfh_torch_free(eval_book.cpp work_planner.cpp)

# The command line is torch-free (learner/commands.hpp): it compiles in seconds.
add_executable(lfh-learner main.cpp)
lfh_front_end(lfh-learner)
target_link_libraries(lfh-learner PRIVATE lfh_learner)
