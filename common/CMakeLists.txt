# lfh_common: everything shared by the processes that has nothing to do with torch:
# message types, DDS transport, QoS, config, logging, MCAP, heartbeats, shutdown.
add_library(lfh_common SHARED
  error.cpp
  file_io.cpp
  messages.cpp
  messages_dds.cpp
  cdr_decode.cpp
  cdr_encode.cpp
  dds.cpp
  topics.cpp
  raw.cpp
  read_recording.cpp
  heartbeat.cpp
  peer_watch.cpp
  work.cpp
  shutdown.cpp
  config_node.cpp
  config.cpp
  log.cpp
  process.cpp
  mcap.cpp
  recording.cpp
  subprocess.cpp
  plot.cpp
  data_files.cpp
  config_check.cpp
)
target_include_directories(lfh_common PUBLIC ${PROJECT_SOURCE_DIR})
# The source tree: where data_files.cpp finds the data files when neither LFH_DATA nor an
# installed tree has them.
target_compile_definitions(lfh_common PRIVATE LFH_SOURCE_TREE="${PROJECT_SOURCE_DIR}")
target_link_libraries(lfh_common
  PUBLIC CycloneDDS::ddsc spdlog::spdlog yaml-cpp CLI11::CLI11 Threads::Threads
  PRIVATE lfh_idl PkgConfig::ZSTD lfh_idl_text_iface)

# lfh_video: captioned mp4s and JPEG frames (OpenCV), for the actor and the relabeler alike.
add_library(lfh_video SHARED video.cpp)
target_include_directories(lfh_video PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lfh_video PUBLIC lfh_common PRIVATE ${OpenCV_LIBS})
