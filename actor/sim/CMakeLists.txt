# lfh_sim: the MuJoCo tabletop (model, physics, OSMesa rendering) and the arm's controller,
# nothing else: no tasks, no policy, no torch. It renders with OSMesa only: nothing here may
# link EGL or GLFW (mjr_makeContext then fails with a GLAD error).
find_package(mujoco REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Eigen3 REQUIRED NO_MODULE)

add_library(lfh_sim SHARED sim.cpp controller.cpp)
target_include_directories(lfh_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lfh_sim PUBLIC lfh_common mujoco::mujoco PkgConfig::OSMESA PRIVATE Eigen3::Eigen)
target_compile_definitions(lfh_sim PUBLIC LFH_SIM_ASSETS="${CMAKE_CURRENT_SOURCE_DIR}/assets")
