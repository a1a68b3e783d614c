# YAML scenario loader of the simulator (a configuration boundary: kept out of common/).
if(TARGET wsr_sim)
  add_subdirectory(scenario)
endif()
add_subdirectory(wsr)
