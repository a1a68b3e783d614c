# The wire types. Source of truth: the ROS 2 interface package wsr_msgs (msg/*.msg) and the ROS 2 standard
# messages it uses (ros2_std/, ROS 2's own definitions). gen_idl.py translates them with ROS 2's tools into
# one IDL file per DDS implementation at build time; nothing generated is committed.
#   Fast DDS (target wsr_idl): headers "wsr_idl/wsr_interfacesPubSubTypes.h", C++ namespace wsr_msgs::msg.
#   Cyclone DDS (WSR_CYCLONE_IDL, the interop tests): names as ROS 2 registers them (pkg::msg::dds_::X_).
# type_hash.py computes each type's ROS 2 type hash (RIHS01) into "wsr_idl/type_hashes.hpp" (part of wsr_idl).
set(WSR_ROS2_PACKAGES
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2_std/builtin_interfaces
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2_std/std_msgs
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2_std/geometry_msgs
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2_std/nav_msgs
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2_std/sensor_msgs
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2_std/visualization_msgs
  ${CMAKE_CURRENT_SOURCE_DIR}/wsr_msgs)
set(WSR_ROS2_PACKAGES ${WSR_ROS2_PACKAGES} CACHE INTERNAL "")
set(msg_files "")
foreach(pkg IN LISTS WSR_ROS2_PACKAGES)
  file(GLOB pkg_msgs CONFIGURE_DEPENDS ${pkg}/msg/*.msg)
  list(APPEND msg_files ${pkg_msgs})
endforeach()

function(wsr_generate_idl out flavour)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${WSR_ROSIDL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/gen_idl.py --flavour ${flavour} --out ${out}
            ${WSR_ROS2_PACKAGES}
    DEPENDS ${msg_files} ${CMAKE_CURRENT_SOURCE_DIR}/gen_idl.py
    COMMENT "IDL (${flavour}) from the ROS 2 interface packages"
    VERBATIM)
endfunction()

set(fastdds_idl ${CMAKE_CURRENT_BINARY_DIR}/gen/idl/wsr_interfaces.idl)
wsr_generate_idl(${fastdds_idl} fastdds)
include(FastddsIdl)
wsr_fastdds_idl(wsr_idl IDL ${fastdds_idl} OUTPUT_SUBDIR wsr_idl)

set(type_hashes_hpp ${CMAKE_CURRENT_BINARY_DIR}/gen/wsr_idl/type_hashes.hpp)
add_custom_command(
  OUTPUT ${type_hashes_hpp}
  COMMAND ${WSR_ROSIDL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/type_hash.py --header ${type_hashes_hpp}
          ${WSR_ROS2_PACKAGES}
  DEPENDS ${msg_files} ${CMAKE_CURRENT_SOURCE_DIR}/type_hash.py ${CMAKE_CURRENT_SOURCE_DIR}/gen_idl.py
  COMMENT "ROS 2 type hashes from the ROS 2 interface packages"
  VERBATIM)
target_sources(wsr_idl PRIVATE ${type_hashes_hpp})

set(WSR_CYCLONE_IDL ${CMAKE_CURRENT_BINARY_DIR}/gen/cyclone/wsr_interfaces.idl CACHE INTERNAL "")
wsr_generate_idl(${WSR_CYCLONE_IDL} cyclone)
add_custom_target(wsr_cyclone_idl DEPENDS ${WSR_CYCLONE_IDL})
