# The command-line tools around the topics (record, replay, status) and the config (lfh-config).
foreach(tool record replay status config)
  add_executable(lfh-${tool} ${tool}.cpp)
  target_link_libraries(lfh-${tool} PRIVATE lfh_common)
endforeach()

# The VLM stand-in for the openai backend's tests and lfh-bench relabeler.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(lfh-vlm-stub vlm_stub.cpp)
target_link_libraries(lfh-vlm-stub PRIVATE lfh_common PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
