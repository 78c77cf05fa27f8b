# The simulated robot and (with its issue) lfh-actor. lfh_sim renders with OSMesa only: nothing
# here may link EGL or GLFW (mjr_makeContext then fails with a GLAD error).
find_package(mujoco REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

add_library(lfh_sim SHARED sim/sim.cpp)
target_include_directories(lfh_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lfh_sim PUBLIC lfh_common mujoco::mujoco PkgConfig::OSMESA)
target_compile_definitions(lfh_sim PUBLIC LFH_SIM_ASSETS="${CMAKE_CURRENT_SOURCE_DIR}/sim/assets")

# Captioned mp4s, also for the relabeler (which links neither MuJoCo nor torch).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(lfh_video SHARED video.cpp)
target_include_directories(lfh_video PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lfh_video PUBLIC lfh_common ${OpenCV_LIBS})

target_sources(lfh_sim PRIVATE rollout.cpp network_policy.cpp)
target_link_libraries(lfh_sim PUBLIC lfh_video ${OpenCV_LIBS})

add_executable(lfh-actor main.cpp)
target_link_libraries(lfh-actor PRIVATE lfh_sim)
add_executable(lfh-render-scene render_scene.cpp)
target_link_libraries(lfh-render-scene PRIVATE lfh_sim ${OpenCV_LIBS})

find_package(Eigen3 REQUIRED NO_MODULE)
target_sources(lfh_sim PRIVATE sim/controller.cpp env.cpp expert.cpp)
target_link_libraries(lfh_sim PUBLIC Eigen3::Eigen lfh_tasks lfh_policy)

add_executable(lfh-eval eval_main.cpp)
target_link_libraries(lfh-eval PRIVATE lfh_sim nlohmann_json::nlohmann_json)
