# Deployment tests (docs/deploy.md): systemd units, sd_notify readiness and watchdog, the service
# shell's command line and exit codes, the compose files, the Dockerfile's build steps, and the
# multi-host team in network namespaces (root only).
# A test whose tool or privilege is missing prints why and exits 77 (skipped).
set(WSR_SERVICES csi-capture pose-provider pairing-service aoa-engine localizer)

# Units verified against a `cmake --install` of this build into a temporary prefix (needs the whole build).
add_test(NAME system_units_verify COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify_units.sh ${CMAKE_BINARY_DIR})
# ... and each service unit's `systemd-analyze security --offline` exposure at most 2.0 (issue 11).
add_test(NAME system_units_security COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/units_security.sh ${CMAKE_BINARY_DIR})

foreach(svc ${WSR_SERVICES})
  add_test(NAME system_sd_notify_${svc}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/sd_notify_test.py $<TARGET_FILE:wsr-${svc}>
                   ${CMAKE_SOURCE_DIR}/config/robots/rx.yaml)
endforeach()

# The service shell's command line, exit codes and log routing (every service has the same shell).
foreach(svc ${WSR_SERVICES})
  add_test(NAME system_service_shell_${svc}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/service_shell_test.py $<TARGET_FILE:wsr-${svc}>
                   ${CMAKE_SOURCE_DIR}/config/robots/rx.yaml ${PROJECT_VERSION})
endforeach()

add_test(NAME system_compose_config COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compose_config_test.sh ${CMAKE_SOURCE_DIR})
add_test(NAME system_dockerfile_steps COMMAND Python3::Interpreter
         ${CMAKE_CURRENT_SOURCE_DIR}/dockerfile_steps_test.py ${CMAKE_SOURCE_DIR})

add_test(NAME system_netns_team
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/netns_team_test.py
                 --wsr $<TARGET_FILE:wsr> --services-dir ${CMAKE_BINARY_DIR}/services --source-dir ${CMAKE_SOURCE_DIR})
set_tests_properties(system_netns_team PROPERTIES RUN_SERIAL TRUE)

# Real engines (docs/deploy.md, "On a real engine"): a private dockerd, the images built from a
# debootstrap base and this build's install, the compose team, the units under systemd as PID 1.
# Minutes each, so only with -DWSR_ENGINE_TESTS=ON (ctest -L engine); they share the image store.
if(WSR_ENGINE_TESTS)
  add_test(NAME system_engine_compose COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/engine_compose_test.py
           --source-dir ${CMAKE_SOURCE_DIR} --build-dir ${CMAKE_BINARY_DIR})
  add_test(NAME system_engine_systemd COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/engine_systemd_test.py
           --source-dir ${CMAKE_SOURCE_DIR} --build-dir ${CMAKE_BINARY_DIR})
endif()

get_property(system_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${system_tests} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
if(WSR_ENGINE_TESTS)
  # A cold run debootstraps the base first (~8 min here).
  set_tests_properties(system_engine_compose system_engine_systemd PROPERTIES LABELS engine RUN_SERIAL TRUE TIMEOUT 1800)
endif()
