# Deployment files: systemd units (generated with this install's paths), the wsr system user, DDS
# profiles and the docker-compose team. Added by the root CMakeLists.txt when deploy/ exists.
#   units        → ${WSR_SYSTEMD_UNIT_DIR}      (default lib/systemd/system under the prefix)
#   sysusers     → lib/sysusers.d/wsr.conf
#   DDS profiles → share/wsr/dds/
#   robot.env    → share/wsr/systemd/robot.env (copy to <sysconfdir>/wsr/robot.env and edit)
#   compose      → share/wsr/compose/

# Not CMAKE_INSTALL_LIBDIR: on Debian that is lib/x86_64-linux-gnu, where systemd does not look.
set(WSR_SYSTEMD_UNIT_DIR "lib/systemd/system" CACHE STRING "Where the systemd units are installed (relative to the prefix)")
set(WSR_BIN_DIR "${CMAKE_INSTALL_FULL_BINDIR}")
set(WSR_SYSCONF_DIR "${CMAKE_INSTALL_FULL_SYSCONFDIR}")
set(WSR_DATA_DIR "${CMAKE_INSTALL_FULL_DATADIR}/wsr")
set(WSR_DOC_DIR "${CMAKE_INSTALL_FULL_DOCDIR}")

set(WSR_SYSTEMD_UNITS wsr-csi-capture.service wsr-pose-provider.service wsr-pairing-service.service
    wsr-aoa-engine.service wsr-localizer.service wsr.target)
set(WSR_GENERATED_UNITS "")
foreach(unit ${WSR_SYSTEMD_UNITS})
  configure_file(systemd/${unit}.in ${CMAKE_CURRENT_BINARY_DIR}/systemd/${unit} @ONLY)
  list(APPEND WSR_GENERATED_UNITS ${CMAKE_CURRENT_BINARY_DIR}/systemd/${unit})
endforeach()
configure_file(systemd/robot.env.in ${CMAKE_CURRENT_BINARY_DIR}/systemd/robot.env @ONLY)
# For tests/system (the unit verification rewrites these paths to a temporary install prefix).
set(WSR_GENERATED_UNITS ${WSR_GENERATED_UNITS} CACHE INTERNAL "systemd units generated in the build tree")

install(FILES ${WSR_GENERATED_UNITS} DESTINATION ${WSR_SYSTEMD_UNIT_DIR})
install(FILES systemd/wsr.sysusers.conf DESTINATION lib/sysusers.d RENAME wsr.conf)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/systemd/robot.env DESTINATION ${CMAKE_INSTALL_DATADIR}/wsr/systemd)
install(DIRECTORY dds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wsr/dds FILES_MATCHING PATTERN "*.xml")
install(DIRECTORY compose/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wsr/compose USE_SOURCE_PERMISSIONS)
install(FILES ${CMAKE_SOURCE_DIR}/docs/deploy.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The RViz view (docs/ros2.md) and the ROS 2 interface package, for colcon on an installed robot.
install(FILES rviz/wsr.rviz DESTINATION ${CMAKE_INSTALL_DATADIR}/wsr/rviz)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/idl/wsr_msgs DESTINATION ${CMAKE_INSTALL_DATADIR}/wsr/ros2)
