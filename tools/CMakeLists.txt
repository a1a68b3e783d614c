# YAML scenario loader of the simulator (a configuration boundary: kept out of common/).
add_subdirectory(scenario)
add_subdirectory(wsr)
