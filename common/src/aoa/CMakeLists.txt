add_library(wsr_aoa STATIC bartlett_profile.cpp fast_bartlett.cpp peaks.cpp reference_compat.cpp)
target_link_libraries(wsr_aoa PUBLIC wsr_base Threads::Threads)
set_target_properties(wsr_aoa PROPERTIES POSITION_INDEPENDENT_CODE ON)
wsr_target_defaults(wsr_aoa)
