# lfh_robot: the lab actor's parts (the Robot interface and its sim / franka backends, the
# Safety layer, cameras, the on-disk episode store, the person's desk with its page and
# terminal) and lfh-robot-actor. No torch header is included here.
#
# libfranka is not a Debian package: the franka backend is built only where CMake finds it
# (-DFranka_DIR=<libfranka build>/, docs/LAB.md); elsewhere robot.backend franka refuses at start.
find_package(Franka 0.13 QUIET)
find_package(Eigen3 QUIET)
pkg_check_modules(ROBOT_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

set(franka_source franka_missing.cpp)
set(LFH_HAVE_FRANKA OFF PARENT_SCOPE)  # read by tools/ (lfh-config check)
if(Franka_FOUND AND Eigen3_FOUND)
  set(franka_source franka_robot.cpp)
  set(LFH_HAVE_FRANKA ON PARENT_SCOPE)
  message(STATUS "lfh: libfranka ${Franka_VERSION} found: the franka robot backend is built")
else()
  message(STATUS "lfh: no libfranka (Franka_DIR): the franka robot backend is left out")
endif()

add_library(lfh_robot SHARED safety.cpp camera.cpp sim_robot.cpp episode_store.cpp desk.cpp page.cpp terminal.cpp
                             episode.cpp live_views.cpp teleop.cpp ${franka_source})
target_include_directories(lfh_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lfh_robot PUBLIC lfh_actor nlohmann_json::nlohmann_json ${OpenCV_LIBS}
                                PRIVATE PkgConfig::ROBOT_HTTPLIB spdlog::spdlog)
if(Franka_FOUND AND Eigen3_FOUND)
  target_link_libraries(lfh_robot PRIVATE Franka::Franka Eigen3::Eigen)
endif()

add_executable(lfh-robot-actor main.cpp)
lfh_front_end(lfh-robot-actor)
target_link_libraries(lfh-robot-actor PRIVATE lfh_robot)
