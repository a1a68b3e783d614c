# Reader of the published WSR dataset layout and the offline evaluation (JSON via nlohmann).
add_library(wsr_dataset STATIC dataset_layout.cpp evaluation.cpp team.cpp)
target_link_libraries(wsr_dataset PUBLIC wsr_core PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(wsr_dataset PROPERTIES POSITION_INDEPENDENT_CODE ON)
wsr_target_defaults(wsr_dataset)
