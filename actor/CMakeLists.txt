# lfh_actor: the env (the sim judged by the task grammar), the scripted experts, the rollout
# loop and the network policy behind the torch-free Inference facade; lfh-actor, lfh-eval and
# lfh-render-scene are its command lines. No torch header is included here.

add_library(lfh_actor SHARED env.cpp expert.cpp rollout.cpp network_policy.cpp policy_source.cpp work_queue.cpp
                             learner_verdict.cpp)
target_include_directories(lfh_actor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lfh_actor PUBLIC lfh_sim lfh_tasks lfh_policy lfh_video PRIVATE ${OpenCV_LIBS})

add_executable(lfh-actor main.cpp)
lfh_front_end(lfh-actor)
target_link_libraries(lfh-actor PRIVATE lfh_actor)
add_executable(lfh-eval eval_main.cpp)
lfh_front_end(lfh-eval)
target_link_libraries(lfh-eval PRIVATE lfh_actor nlohmann_json::nlohmann_json)
add_executable(lfh-render-scene render_scene.cpp)
lfh_front_end(lfh-render-scene)
target_link_libraries(lfh-render-scene PRIVATE lfh_sim ${OpenCV_LIBS})
