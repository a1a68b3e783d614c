# wsr-csi-capture. Sources behind wsr::capture::CsiSource: the .dat replay (here) and, when present,
# the OS sources in src/sources/ (netlink; built by their own CMakeLists.txt as wsr_capture_sources,
# or compiled here from the known files).
set(csi_sources src/main.cpp src/csi_capture_app.cpp src/dat_replay_source.cpp src/source_factory.cpp)
wsr_add_service(csi-capture wsr-csi-capture SOURCES ${csi_sources} LIBS wsr_csi)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/sources/CMakeLists.txt)
  add_subdirectory(src/sources)
endif()
if(TARGET wsr_capture_sources)
  target_link_libraries(wsr-csi-capture PRIVATE wsr_capture_sources)
  target_compile_definitions(wsr-csi-capture PRIVATE WSR_HAVE_NETLINK_SOURCE=1)
elseif(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/sources/netlink_connector_source.cpp AND TARGET wsr_capture)
  target_sources(wsr-csi-capture PRIVATE src/sources/netlink_connector_source.cpp src/sources/capabilities.cpp)
  target_link_libraries(wsr-csi-capture PRIVATE wsr_capture)
  target_compile_definitions(wsr-csi-capture PRIVATE WSR_HAVE_NETLINK_SOURCE=1)
endif()
