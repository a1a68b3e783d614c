# Pairing of one robot's streams into motion windows (pure: time is passed in). The pairing-service
# drives it with DDS samples; tests drive it directly.
add_library(wsr_pairing STATIC link_window.cpp window_assembler.cpp)
target_link_libraries(wsr_pairing PUBLIC wsr_base wsr_csi wsr_channel wsr_trajectory wsr_pipeline)
set_target_properties(wsr_pairing PROPERTIES POSITION_INDEPENDENT_CODE ON)
wsr_target_defaults(wsr_pairing)
