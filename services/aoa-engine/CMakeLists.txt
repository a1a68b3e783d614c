# wsr-aoa-engine.
wsr_add_service(aoa-engine wsr-aoa-engine SOURCES src/main.cpp src/aoa_engine_app.cpp LIBS wsr_pipeline wsr_aoa)
