# The DDS adaptor's conversions between core values and the IDL types (the requester token's among them), the
# type-hash USER_DATA of endpoints and the type support that drops malformed samples (links Fast DDS for the
# generated types; no participant is created).
wsr_add_catch_test(unit_dds_conversions SOURCES conversions_test.cpp markers_test.cpp token_conversions_test.cpp
                   type_hash_user_data_test.cpp checked_type_test.cpp link_window_parts_test.cpp
                   LIBS wsr_dds)
