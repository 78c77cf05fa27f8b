# The C types and topic descriptors for every topic, from one IDL file.
idlc_generate(TARGET lfh_idl FILES lfh.idl DEFAULT_EXTENSIBILITY final)

# The IDL text itself, embedded so that recordings carry their schema (MCAP `omgidl`).
set(LFH_IDL_TEXT_HPP ${CMAKE_CURRENT_BINARY_DIR}/lfh_idl_text.hpp)
add_custom_command(
  OUTPUT ${LFH_IDL_TEXT_HPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/lfh.idl -DOUT=${LFH_IDL_TEXT_HPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS lfh.idl embed_text.cmake
  COMMENT "Embedding lfh.idl")
add_custom_target(lfh_idl_text DEPENDS ${LFH_IDL_TEXT_HPP})
add_library(lfh_idl_text_iface INTERFACE)
target_include_directories(lfh_idl_text_iface INTERFACE ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(lfh_idl_text_iface lfh_idl_text)
