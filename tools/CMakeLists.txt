# The command-line tools around the topics: record, replay, status.
foreach(tool record replay status)
  add_executable(lfh-${tool} ${tool}.cpp)
  target_link_libraries(lfh-${tool} PRIVATE lfh_common)
endforeach()
