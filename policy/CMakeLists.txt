# lfh_policy: the one shared library that owns torch code: the policy network, its weights
# codec and PolicyWeights conversion, the torch-free Inference facade the actor uses, and the
# learner's math (loss terms, batches, the update, SFT, checkpoints; sources in learner/).
# Actor, learner, tests and tools link it; no other library includes a torch header.
# torch/torch.h is precompiled for it.

add_library(lfh_policy SHARED
  network.cpp
  weights_codec.cpp
  weights.cpp
  inference.cpp
  ${PROJECT_SOURCE_DIR}/learner/loss.cpp
  ${PROJECT_SOURCE_DIR}/learner/batch.cpp
  ${PROJECT_SOURCE_DIR}/learner/update.cpp
  ${PROJECT_SOURCE_DIR}/learner/sft.cpp
  ${PROJECT_SOURCE_DIR}/learner/checkpoint.cpp
  ${PROJECT_SOURCE_DIR}/learner/exploration.cpp
)
target_include_directories(lfh_policy PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lfh_policy PUBLIC lfh_common lfh_tasks ${TORCH_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(lfh_policy PUBLIC ${TORCH_CXX_FLAGS})
target_precompile_headers(lfh_policy PRIVATE <torch/torch.h>)
# Torch's headers are full of warnings under -Wextra; they are not ours to fix.
target_compile_options(lfh_policy PRIVATE -Wno-unused-variable)

# Targets that use torch headers themselves (tests, tools) get the same precompiled header.
function(lfh_use_torch_pch target)
  target_precompile_headers(${target} PRIVATE <torch/torch.h>)
endfunction()
