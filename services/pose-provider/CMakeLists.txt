# wsr-pose-provider.
wsr_add_service(pose-provider wsr-pose-provider SOURCES src/main.cpp src/pose_provider_app.cpp LIBS wsr_trajectory wsr_sim wsr_sim_scenario)
