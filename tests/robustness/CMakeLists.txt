# Fuzz-style robustness tests (deterministic seeds): errors, never crashes.
wsr_add_catch_test(robustness SOURCES robustness_test.cpp LIBS wsr_pipeline)
