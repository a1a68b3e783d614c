# Deployment files: systemd units (generated with this install's paths), the wsr system user, DDS
# profiles and the docker-compose team. Added by the root CMakeLists.txt when deploy/ exists.
#   units        → ${WSR_SYSTEMD_UNIT_DIR}      (default lib/systemd/system under the prefix)
#   sysusers     → lib/sysusers.d/wsr.conf
#   DDS profiles → share/wsr/dds/
#   robot.env    → share/wsr/systemd/robot.env (copy to <sysconfdir>/wsr/robot.env and edit)
#   configs      → <sysconfdir>/wsr/ (/etc/wsr for the prefix /usr)
#   compose      → share/wsr/compose/

# Not CMAKE_INSTALL_LIBDIR: on Debian that is lib/x86_64-linux-gnu, where systemd does not look.
set(WSR_SYSTEMD_UNIT_DIR "lib/systemd/system" CACHE STRING "Where the systemd units are installed (relative to the prefix)")
set(WSR_SYSTEMD_UNITS wsr-csi-capture.service wsr-pose-provider.service wsr-pairing-service.service
    wsr-aoa-engine.service wsr-localizer.service wsr.target)
# Units, robot.env and the robot configs are written at install time (install_units.cmake), from the
# prefix `cmake --install` uses: the docs install with `--prefix /usr` over a build configured for
# /usr/local, and units generated at configure time then pointed at /usr/local/bin.
install(CODE "set(WSR_INSTALL_SOURCE_DIR \"${CMAKE_CURRENT_SOURCE_DIR}\")
  set(WSR_INSTALL_BINARY_DIR \"${CMAKE_CURRENT_BINARY_DIR}\")
  set(WSR_INSTALL_CONFIG_DIR \"${CMAKE_SOURCE_DIR}/config\")
  set(WSR_INSTALL_UNITS \"${WSR_SYSTEMD_UNITS}\")
  set(WSR_INSTALL_UNIT_DIR \"${WSR_SYSTEMD_UNIT_DIR}\")
  set(WSR_INSTALL_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
  set(WSR_INSTALL_SYSCONFDIR \"${CMAKE_INSTALL_SYSCONFDIR}\")
  set(WSR_INSTALL_DATADIR \"${CMAKE_INSTALL_DATADIR}\")
  set(WSR_INSTALL_DOCDIR \"${CMAKE_INSTALL_DOCDIR}\")")
install(SCRIPT install_units.cmake)
install(FILES systemd/wsr.sysusers.conf DESTINATION lib/sysusers.d RENAME wsr.conf)
install(DIRECTORY dds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wsr/dds FILES_MATCHING PATTERN "*.xml")
install(DIRECTORY compose/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wsr/compose USE_SOURCE_PERMISSIONS)
install(FILES ${CMAKE_SOURCE_DIR}/docs/deploy.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The RViz view (docs/ros2.md) and the ROS 2 interface package, for colcon on an installed robot.
install(FILES rviz/wsr.rviz DESTINATION ${CMAKE_INSTALL_DATADIR}/wsr/rviz)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/idl/wsr_msgs DESTINATION ${CMAKE_INSTALL_DATADIR}/wsr/ros2)
