# lfh_policy: the policy network, its weights codec and PolicyWeights conversion, checkpoints
# (read by actors and evaluation, written by the learner) and the torch-free Inference facade
# the actor uses. The learner's math is lfh_learner (learner/), on top of this.
#
# torch/torch.h is precompiled once, in lfh_torch_pch, and every target that includes a torch
# header reuses that one .gch (lfh_use_torch_pch): one ~80 s header build per fresh build
# instead of one per target.
add_library(lfh_torch_pch OBJECT torch_pch.cpp)
target_link_libraries(lfh_torch_pch PUBLIC ${TORCH_LIBRARIES})
target_compile_options(lfh_torch_pch PUBLIC ${TORCH_CXX_FLAGS})
target_precompile_headers(lfh_torch_pch PRIVATE <torch/torch.h>)

function(lfh_use_torch_pch target)
  target_precompile_headers(${target} REUSE_FROM lfh_torch_pch)
endfunction()

# Every translation unit that loads the torch header pays ~8 s before its own first line (the
# header's inline code and statics), so a torch target compiles its files in unity batches and
# pays it once per batch (lfh_torch_unity). Files of a torch target that include no torch
# header are named with lfh_torch_free: they skip the precompiled header (with it they take
# longer than without it) and stay out of the batches.
function(lfh_torch_unity target batch)
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
endfunction()
function(lfh_torch_free)
  set_source_files_properties(${ARGN} PROPERTIES SKIP_PRECOMPILE_HEADERS ON SKIP_UNITY_BUILD_INCLUSION ON)
endfunction()

add_library(lfh_policy SHARED
  network.cpp
  weights_codec.cpp
  weights.cpp
  checkpoint.cpp
  inference.cpp
  device.cpp
)
target_include_directories(lfh_policy PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lfh_policy PUBLIC lfh_common lfh_tasks ${TORCH_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(lfh_policy PUBLIC ${TORCH_CXX_FLAGS})
lfh_use_torch_pch(lfh_policy)
lfh_torch_unity(lfh_policy 3)
