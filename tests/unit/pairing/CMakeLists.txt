# WindowAssembler of the pairing-service (a pure class; no DDS traffic in these tests).
wsr_add_catch_test(unit_pairing_assembler SOURCES window_assembler_test.cpp LIBS wsr_pairing_assembler wsr_pipeline)
