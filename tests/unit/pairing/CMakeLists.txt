# WindowAssembler, the core's pairing of one robot's streams (pure: links only the core).
wsr_add_catch_test(unit_pairing_assembler SOURCES window_assembler_test.cpp LIBS wsr_pairing)
