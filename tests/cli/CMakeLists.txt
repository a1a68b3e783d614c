# The 'wsr' command run as a process on real files, and its config loader.
wsr_add_catch_test(cli_wsr SOURCES wsr_cli_test.cpp LIBS wsr_base nlohmann_json::nlohmann_json)
target_compile_definitions(cli_wsr PRIVATE WSR_CLI_PATH="$<TARGET_FILE:wsr>")
add_dependencies(cli_wsr wsr)
wsr_add_catch_test(cli_config SOURCES config_test.cpp LIBS wsr_cli_commands)
wsr_add_catch_test(cli_plot SOURCES plot_test.cpp LIBS wsr_cli_commands)
target_compile_definitions(cli_plot PRIVATE WSR_CLI_PATH="$<TARGET_FILE:wsr>")
add_dependencies(cli_plot wsr)
