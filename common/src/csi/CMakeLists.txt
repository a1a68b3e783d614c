add_library(wsr_csi STATIC csi_record.cpp dat_io.cpp)
target_link_libraries(wsr_csi PUBLIC wsr_base)
set_target_properties(wsr_csi PROPERTIES POSITION_INDEPENDENT_CODE ON)
wsr_target_defaults(wsr_csi)
