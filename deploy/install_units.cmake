# Run by `cmake --install` (deploy/CMakeLists.txt sets the WSR_INSTALL_* variables before it): writes
# the systemd units and robot.env with the paths of the prefix this install really uses, which may not
# be the configured CMAKE_INSTALL_PREFIX (`cmake --install build --prefix /usr`, docs/deploy.md), and
# installs the robot configs to the same etc directory the units read them from.
# etc is <prefix>/etc, except /etc for the prefix /usr (the GNUInstallDirs rule for SYSCONFDIR).
set(prefix "${CMAKE_INSTALL_PREFIX}")
if(prefix STREQUAL "/usr")
  set(WSR_SYSCONF_DIR "/etc")
else()
  set(WSR_SYSCONF_DIR "${prefix}/${WSR_INSTALL_SYSCONFDIR}")
endif()
set(WSR_BIN_DIR "${prefix}/${WSR_INSTALL_BINDIR}")
set(WSR_DATA_DIR "${prefix}/${WSR_INSTALL_DATADIR}/wsr")
set(WSR_DOC_DIR "${prefix}/${WSR_INSTALL_DOCDIR}")
set(unit_dir "${WSR_INSTALL_UNIT_DIR}")
if(NOT IS_ABSOLUTE "${unit_dir}")
  set(unit_dir "${prefix}/${unit_dir}")
endif()

set(out "${WSR_INSTALL_BINARY_DIR}/systemd-installed")
set(units "")
foreach(unit ${WSR_INSTALL_UNITS})
  configure_file("${WSR_INSTALL_SOURCE_DIR}/systemd/${unit}.in" "${out}/${unit}" @ONLY)
  list(APPEND units "${out}/${unit}")
endforeach()
configure_file("${WSR_INSTALL_SOURCE_DIR}/systemd/robot.env.in" "${out}/robot.env" @ONLY)
file(INSTALL ${units} DESTINATION "${unit_dir}")
file(INSTALL "${out}/robot.env" DESTINATION "${WSR_DATA_DIR}/systemd")
file(INSTALL "${WSR_INSTALL_CONFIG_DIR}/" DESTINATION "${WSR_SYSCONF_DIR}/wsr" FILES_MATCHING PATTERN "*.yaml")
