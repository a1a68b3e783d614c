# Capture logic (pure): connector datagrams, frames, scheduler, responder rule, stock-mode pairing,
# logger policy. The OS adaptors (sockets, capabilities, the loopback air) live in services/csi-capture.
add_library(wsr_capture STATIC connector.cpp mpdu.cpp responder.cpp scheduler.cpp stock_pairing.cpp
                               dat_logger.cpp channel_token.cpp)
target_link_libraries(wsr_capture PUBLIC wsr_base wsr_csi PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(wsr_capture PROPERTIES POSITION_INDEPENDENT_CODE ON)
wsr_target_defaults(wsr_capture)
