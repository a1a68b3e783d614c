# Capture: pure logic (common/src/capture) and csi-capture's OS adaptors (wsr_capture_os:
# services/csi-capture/src/{sources,radio}).
wsr_add_catch_test(unit_capture
  SOURCES connector_test.cpp mpdu_test.cpp scheduler_test.cpp stock_pairing_test.cpp dat_logger_test.cpp
          channel_token_test.cpp
  LIBS wsr_capture nlohmann_json::nlohmann_json)
# The sources: netlink through a fake kernel, the factory's answer for each kind.
wsr_add_catch_test(unit_capture_os SOURCES netlink_source_test.cpp source_factory_test.cpp dat_replay_test.cpp
  LIBS wsr_capture_os Threads::Threads)
# The radio adaptors: packet-id state file, responder runner, two loopback radios in one process.
wsr_add_catch_test(unit_capture_radio SOURCES radio_test.cpp LIBS wsr_capture_os)
