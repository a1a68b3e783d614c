# The ROS 2 interface package (idl/wsr_msgs) built as colcon would, with Debian's ROS 2 build tools,
# and a program against its generated C++ API (package_build_test.sh says how).
add_test(NAME ros2_package_build
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_build_test.sh ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/package_build)
# COST: ctest starts it first; it takes ~1.5 min and would otherwise run alone at the end.
set_tests_properties(ros2_package_build PROPERTIES TIMEOUT 900 COST 10000)
