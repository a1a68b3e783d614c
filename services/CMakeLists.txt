# The five services, one subdirectory each, plus what they share (services/common).
# Each service's config loader and csi-capture's OS adaptors (sources, radio, wsr-radio-node) need no
# DDS: they are built, and tested, in every configuration; the service executables only with WSR_BUILD_DDS.
add_subdirectory(common)

# wsr_add_service(<name> <binary> SOURCES ... [LIBS ...]), called from services/<name>/ (with DDS).
function(wsr_add_service name binary)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${binary} ${ARG_SOURCES})
  target_include_directories(${binary} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${binary} PRIVATE wsr_service ${ARG_LIBS})
  wsr_target_defaults(${binary})
  install(TARGETS ${binary} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

foreach(svc csi-capture pose-provider pairing-service aoa-engine localizer)
  add_subdirectory(${svc})
endforeach()
