# Tests mirror the source tree. One Catch2 main object; ctest labels: quick (in-process, a few
# seconds) and slow (several processes over DDS, or long loops).
# Test code is compiled at -O1: it is glue around the libraries (which keep -O2), and its
# units compile ~25 % faster (docs/PERFORMANCE.md, Build). Tests spell goals and options as
# aggregates with their leading fields only, so -Wextra's missing-initializer warning is off.
function(lfh_test_code target)
  target_compile_options(${target} PRIVATE -O1 -Wno-missing-field-initializers)
endfunction()

add_library(lfh_test_support STATIC support/process.cpp support/samples.cpp)
target_link_libraries(lfh_test_support PUBLIC lfh_common Catch2::Catch2)
target_compile_definitions(lfh_test_support PUBLIC
  LFH_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  LFH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lfh_test_code(lfh_test_support)

add_library(lfh_catch_main OBJECT support/catch_main.cpp)
target_link_libraries(lfh_catch_main PUBLIC lfh_test_support)
lfh_test_code(lfh_catch_main)

add_executable(lfh-test-peer support/peer.cpp)
target_link_libraries(lfh-test-peer PRIVATE lfh_test_support)
lfh_test_code(lfh-test-peer)

# lfh_add_test(NAME LABEL SOURCES... [DEPENDS targets...])
function(lfh_add_test name label)
  cmake_parse_arguments(T "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${T_SOURCES} $<TARGET_OBJECTS:lfh_catch_main>)
  target_link_libraries(${name} PRIVATE lfh_test_support Catch2::Catch2)
  lfh_test_code(${name})
  if(T_DEPENDS)
    add_dependencies(${name} ${T_DEPENDS})
  endif()
  add_test(NAME ${name} COMMAND ${name} --reporter compact)
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT 600)
endfunction()

lfh_add_test(test_mcap quick SOURCES common/test_mcap.cpp)
lfh_add_test(test_config quick SOURCES common/test_config.cpp)
lfh_add_test(test_messages quick SOURCES common/test_messages.cpp)
lfh_add_test(test_cdr_decode quick SOURCES common/test_cdr_decode.cpp)
lfh_add_test(test_work quick SOURCES common/test_work.cpp)
target_include_directories(test_messages PRIVATE ${PROJECT_BINARY_DIR}/idl)
add_dependencies(test_messages lfh_idl_generate)
target_include_directories(test_cdr_decode PRIVATE ${PROJECT_BINARY_DIR}/idl)  # the IDL text a recording holds
add_dependencies(test_cdr_decode lfh_idl_generate)
lfh_add_test(test_transport slow SOURCES common/test_transport.cpp DEPENDS lfh-test-peer)
lfh_add_test(test_record_replay slow SOURCES tools/test_record_replay.cpp
  DEPENDS lfh-record lfh-replay lfh-status)

lfh_add_test(test_grammar quick SOURCES tasks/test_grammar.cpp)
target_link_libraries(test_grammar PRIVATE lfh_tasks)
lfh_add_test(test_suites quick SOURCES tasks/test_suites.cpp)
target_link_libraries(test_suites PRIVATE lfh_tasks)
lfh_add_test(test_split quick SOURCES tasks/test_split.cpp)
target_link_libraries(test_split PRIVATE lfh_tasks)
lfh_add_test(test_compare quick SOURCES tools/test_compare.cpp)
target_link_libraries(test_compare PRIVATE lfh_compare)

# The Inbox includes no torch header: a plain test against lfh_learner.
lfh_add_test(test_inbox quick SOURCES learner/test_inbox.cpp)
target_link_libraries(test_inbox PRIVATE lfh_learner)

lfh_add_test(test_sim quick SOURCES actor/test_sim.cpp)
target_link_libraries(test_sim PRIVATE lfh_sim)
lfh_add_test(test_expert slow SOURCES actor/test_expert.cpp)
target_link_libraries(test_expert PRIVATE lfh_actor)
lfh_add_test(test_learner_verdict quick SOURCES actor/test_learner_verdict.cpp)
target_link_libraries(test_learner_verdict PRIVATE lfh_actor)

lfh_add_test(test_runner quick SOURCES runner/test_runner.cpp)
target_link_libraries(test_runner PRIVATE lfh_runner)

lfh_add_test(test_rules quick SOURCES relabeler/test_rules.cpp)
target_link_libraries(test_rules PRIVATE lfh_relabel)

lfh_add_test(test_openai slow SOURCES relabeler/test_openai.cpp DEPENDS lfh-vlm-stub)
target_link_libraries(test_openai PRIVATE lfh_relabel lfh_video ${OpenCV_LIBS} nlohmann_json::nlohmann_json)

lfh_add_test(test_fixture slow SOURCES relabeler/test_fixture.cpp DEPENDS lfh-relabeler)
target_link_libraries(test_fixture PRIVATE lfh_relabel)

# The tests that include torch are one executable, test_torch, compiled in two unity batches:
# every torch translation unit pays the header's ~8 s before its first line
# (policy/CMakeLists.txt), and an executable per file paid it once per file. ctest keeps one
# entry per file, named for it and selected by Catch2's filename tag (-#: "[#test_policy]").
set(LFH_TORCH_UNIT_TESTS policy/test_weights_codec.cpp policy/test_policy.cpp learner/test_loss.cpp
  learner/test_update.cpp learner/test_ppo.cpp)
set(LFH_TORCH_SYSTEM_TESTS actor/test_actor.cpp learner/test_sft.cpp system/test_e2e.cpp
  system/test_cold_start.cpp)
add_executable(test_torch ${LFH_TORCH_UNIT_TESTS} ${LFH_TORCH_SYSTEM_TESTS} $<TARGET_OBJECTS:lfh_catch_main>)
target_link_libraries(test_torch PRIVATE lfh_test_support lfh_learner lfh_actor lfh_relabel
  nlohmann_json::nlohmann_json Catch2::Catch2)
lfh_use_torch_pch(test_torch)
lfh_test_code(test_torch)
set_target_properties(test_torch PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
set_source_files_properties(${LFH_TORCH_UNIT_TESTS} PROPERTIES UNITY_GROUP unit)
set_source_files_properties(${LFH_TORCH_SYSTEM_TESTS} PROPERTIES UNITY_GROUP system)
add_dependencies(test_torch lfh-actor lfh-learner lfh-relabeler lfh-record)
foreach(src ${LFH_TORCH_UNIT_TESTS} ${LFH_TORCH_SYSTEM_TESTS})
  get_filename_component(name ${src} NAME_WE)
  set(label slow)
  if(src IN_LIST LFH_TORCH_UNIT_TESTS)
    set(label quick)
  endif()
  add_test(NAME ${name} COMMAND test_torch "-#" "[#${name}]" --warn NoTests --reporter compact)
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT 600)
endforeach()

# The launchers' shell library: locks shared by two launchers on one experiment folder.
add_test(NAME test_launch_lib COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch/test_launch_lib.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(test_launch_lib PROPERTIES LABELS quick TIMEOUT 60)
# The README's main command (run_local.sh) end to end on a tiny config, and its resume.
add_test(NAME test_run_local COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch/test_run_local.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_run_local PROPERTIES LABELS slow TIMEOUT 600)
# launch_scripts/build.sh refuses to relink binaries a running launcher uses.
add_test(NAME test_build_guard COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch/test_build_guard.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(test_build_guard PROPERTIES LABELS quick TIMEOUT 60)
# The comparison report's table, per-task table and plots, on made-up runs with known numbers.
add_test(NAME test_report COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch/test_report.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(test_report PROPERTIES LABELS quick TIMEOUT 60)
# lfh-eval on an untrained network: a result that adds up, reproducible, bad input refused.
add_test(NAME test_eval COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_eval.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_eval PROPERTIES LABELS quick TIMEOUT 120)
# A run folder belongs to one run: train --init over a run refused, --force-new moves it aside.
add_test(NAME test_run_folder COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/learner/test_run_folder.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_run_folder PROPERTIES LABELS quick TIMEOUT 120)
# lfh-learner train --exploration-std: taken from init, kept on resume, another value refused.
add_test(NAME test_exploration_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/learner/test_exploration_cli.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_exploration_cli PROPERTIES LABELS quick TIMEOUT 120)
# A signal before --count / --groups / the last SFT epoch: a clean stop, exit 130, no half result.
add_test(NAME test_interrupt COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_interrupt.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_interrupt PROPERTIES LABELS quick TIMEOUT 120)
# lfh-status --fail-stale: a hung (SIGSTOP) or killed (SIGKILL) process is named from its heartbeats.
add_test(NAME test_status_stale COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_status_stale.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_status_stale PROPERTIES LABELS slow TIMEOUT 120)
# Every tracked C++ file follows .clang-format (skipped, with the reason, without clang-format 14).
add_test(NAME test_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(test_format PROPERTIES LABELS quick TIMEOUT 120 SKIP_RETURN_CODE 77)

# Three hosts (network namespaces, no multicast) from one config; needs root, else skipped (77).
add_test(NAME test_netns COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch/test_netns.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_netns PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 600)

# cmake --install's prefix runs every role with the source tree hidden; needs root, else skipped (77).
add_test(NAME test_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch/test_install.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(test_install PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 300)
# launch_scripts/slurm/ on a one-node Slurm cluster the test starts; needs root, else skipped (77).
add_test(NAME test_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch/test_slurm.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_slurm PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)
# The same on three nodes in network namespaces (one slurmd each): training across them, a node lost mid-run.
add_test(NAME test_slurm_nodes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch/test_slurm_nodes.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_slurm_nodes PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)

# An actor of another K refused by the learner and stopped; a second actor with a live one's id refused.
add_test(NAME test_integrity COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_integrity.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_integrity PROPERTIES LABELS slow TIMEOUT 400)
# Two learners in one experiment: each warns of the other, once, and keeps serving.
add_test(NAME test_two_learners COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_two_learners.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_two_learners PROPERTIES LABELS slow TIMEOUT 120)

# actor.work: demand: actors joining and one killed mid-run fill the learner's steps.
add_test(NAME test_demand COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_demand.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_demand PROPERTIES LABELS slow TIMEOUT 300)
add_test(NAME test_many_actors COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_many_actors.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_many_actors PROPERTIES LABELS slow TIMEOUT 480)

# A relabeler killed mid-run: the learner stops waiting for it at once, says so, counts the
# unanswered groups, and takes answers again from a restarted relabeler.
add_test(NAME test_dead_relabeler COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_dead_relabeler.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_dead_relabeler PROPERTIES LABELS slow TIMEOUT 400)

# learner.device / actor.device: a CUDA device that is not there stops train, sft, lfh-actor and
# lfh-eval at start, naming the setting; cpu runs.
add_test(NAME test_device COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_device.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_device PROPERTIES LABELS quick TIMEOUT 180)

# DDS Security with a test PKI (make_pki.sh): a secure tiny run works, a stranger without
# certificates sees nothing, an actor's identity cannot publish weights, tampered permissions stop
# a process at start. Skipped (77) without openssl.
add_test(NAME test_security COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_security.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_security PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 400)

lfh_add_test(test_robot quick SOURCES actor/test_robot.cpp)
pkg_check_modules(TEST_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # the unplugged camera's stream
target_link_libraries(test_robot PRIVATE lfh_robot PkgConfig::TEST_HTTPLIB)
# lfh-robot-actor (sim backend, terminal rewards) feeding a learner: a person's rewards reach
# the learner's step; a SIGKILL mid-group resumes from disk; an emergency stop aborts the episode.
add_test(NAME test_robot_actor COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_robot_actor.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_robot_actor PROPERTIES LABELS slow TIMEOUT 400)
# The robot actor's page in headless chromium: emergency stop mid-episode, then a group judged
# by clicks and published; the learner's step carries the clicked rewards. Skipped (77) without chromium.
add_test(NAME test_robot_page COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_robot_page.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_robot_page PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 400)
# Faults as a tested property: SIGKILL and SIGSTOP of each role on a seeded schedule during a
# tiny run under lib.sh's supervision with restarts; every step exactly once, version = step.
add_test(NAME test_faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch/test_faults.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(test_faults PROPERTIES LABELS slow TIMEOUT 900)
