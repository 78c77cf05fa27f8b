# lfh-relabeler: the LfH rules (rules.*), the backends (oracle.*, openai.* + vlm_answer.*), the
# queued service and the evaluate report. No torch, no MuJoCo.
find_package(CURL REQUIRED)
add_library(lfh_relabel SHARED rules.cpp oracle.cpp service.cpp evaluate.cpp vlm_answer.cpp openai.cpp)
target_include_directories(lfh_relabel PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lfh_relabel PUBLIC lfh_common lfh_tasks nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE CURL::libcurl lfh_video)
target_compile_definitions(lfh_relabel PUBLIC LFH_PROMPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/prompts")

add_executable(lfh-relabeler main.cpp)
lfh_front_end(lfh-relabeler)
target_link_libraries(lfh-relabeler PRIVATE lfh_relabel lfh_video)
