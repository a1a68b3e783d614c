# Capture: pure logic (common/src/capture) and the OS adaptors (services/csi-capture/src/{sources,radio}).
wsr_add_catch_test(unit_capture
  SOURCES connector_test.cpp mpdu_test.cpp scheduler_test.cpp stock_pairing_test.cpp dat_logger_test.cpp
  LIBS wsr_capture nlohmann_json::nlohmann_json)
