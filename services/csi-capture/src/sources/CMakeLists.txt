# csi-capture OS adaptors, part 1: kernel sources (netlink connector) and the capability check.
add_library(wsr_capture_sources STATIC netlink_connector_source.cpp capabilities.cpp)
target_include_directories(wsr_capture_sources PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wsr_capture_sources PUBLIC wsr_capture)
wsr_target_defaults(wsr_capture_sources)
