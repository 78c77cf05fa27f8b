# lfh_policy: the one shared library that owns torch code (the policy, its weights codec; the
# learner's update and SFT come with their issue). Actor, learner, tests and tools link it; no
# other library includes a torch header. torch/torch.h is precompiled for it.

add_library(lfh_policy SHARED
  weights_codec.cpp
)
target_include_directories(lfh_policy PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lfh_policy PUBLIC lfh_common ${TORCH_LIBRARIES})
target_compile_options(lfh_policy PUBLIC ${TORCH_CXX_FLAGS})
target_precompile_headers(lfh_policy PRIVATE <torch/torch.h>)
# Torch's headers are full of warnings under -Wextra; they are not ours to fix.
target_compile_options(lfh_policy PRIVATE -Wno-unused-variable)

# Targets that use torch headers themselves (tests, tools) get the same precompiled header.
function(lfh_use_torch_pch target)
  target_precompile_headers(${target} PRIVATE <torch/torch.h>)
endfunction()
