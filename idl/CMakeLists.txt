# IDL → fastddsgen at build time (target wsr_idl). Include generated headers as
# "wsr_idl/wsr_interfacesPubSubTypes.h". Nothing generated is ever committed.
include(FastddsIdl)
wsr_fastdds_idl(wsr_idl IDL wsr_interfaces.idl OUTPUT_SUBDIR wsr_idl)

# The same IDL rewritten for Cyclone DDS (module dds_, trailing '_' on type names; docs/dds.md pitfall 15),
# for the interop test. Generated at build time from the one source of truth above.
set(WSR_CYCLONE_IDL ${CMAKE_CURRENT_BINARY_DIR}/gen/cyclone/wsr_interfaces.idl CACHE INTERNAL "")
add_custom_command(
  OUTPUT ${WSR_CYCLONE_IDL}
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/wsr_interfaces.idl -DOUT=${WSR_CYCLONE_IDL}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_rewrite.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wsr_interfaces.idl ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_rewrite.cmake
  COMMENT "Cyclone DDS copy of wsr_interfaces.idl"
  VERBATIM)
add_custom_target(wsr_cyclone_idl DEPENDS ${WSR_CYCLONE_IDL})
