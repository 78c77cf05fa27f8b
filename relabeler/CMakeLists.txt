# lfh-relabeler: the LfH rules (rules.*), the backends (oracle.*; the OpenAI-compatible client
# comes with its part of the issue), the queued service and the evaluate report. No torch.
add_library(lfh_relabel SHARED rules.cpp oracle.cpp service.cpp evaluate.cpp)
target_include_directories(lfh_relabel PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lfh_relabel PUBLIC lfh_common lfh_tasks nlohmann_json::nlohmann_json Threads::Threads)

add_executable(lfh-relabeler main.cpp)
target_link_libraries(lfh-relabeler PRIVATE lfh_relabel lfh_video)
