# lfh-learner. Its math (loss, batch, update, SFT, checkpoints) is compiled into lfh_policy,
# the one torch library; the executable holds the DDS loop and the subcommands.
add_executable(lfh-learner main.cpp train.cpp)
target_link_libraries(lfh-learner PRIVATE lfh_policy nlohmann_json::nlohmann_json)
lfh_use_torch_pch(lfh-learner)
