add_subdirectory(wsr)
