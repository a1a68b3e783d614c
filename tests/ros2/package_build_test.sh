#!/usr/bin/env bash
# The interface package builds the way colcon builds it in a ROS 2 workspace, with ROS 2's own build
# tools from Debian (ament_cmake, rosidl_cmake, the C and C++ generators and introspection typesupports),
# unmodified: `cmake` + `rosidl_generate_interfaces` on idl/wsr_msgs. Debian ships no ROS 2 message
# packages, so the three it depends on are built first from idl/ros2_std the same way, and the
# rosidl_default_generators/_runtime group packages (a ROS 2 install's) are stood in for by configs that
# load exactly the generators Debian has. Then a program written against the generated C++ API (what a
# ROS 2 node of ours would include) compiles and runs: field names, types and constants as docs/ros2.md says.
#   package_build_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=$1
work=$2
rm -rf "$work"
mkdir -p "$work/src" "$work/prefix/share/rosidl_default_generators/cmake" \
  "$work/prefix/share/rosidl_default_runtime/cmake"
prefix=$work/prefix
cat >"$prefix/share/rosidl_default_generators/cmake/rosidl_default_generatorsConfig.cmake" <<'EOF'
find_package(rosidl_cmake REQUIRED)
find_package(rosidl_generator_c REQUIRED)
find_package(rosidl_generator_cpp REQUIRED)
find_package(rosidl_typesupport_introspection_c REQUIRED)
find_package(rosidl_typesupport_introspection_cpp REQUIRED)
EOF
cat >"$prefix/share/rosidl_default_runtime/cmake/rosidl_default_runtimeConfig.cmake" <<'EOF'
find_package(rosidl_runtime_c REQUIRED)
find_package(rosidl_runtime_cpp REQUIRED)
find_package(rosidl_typesupport_introspection_c REQUIRED)
find_package(rosidl_typesupport_introspection_cpp REQUIRED)
EOF

# A standard message package as ROS 2 lays it out: name, then its dependencies.
standard_package() {
  local name=$1
  shift
  local dir=$work/src/$name
  mkdir -p "$dir"
  cp -r "$src/idl/ros2_std/$name/msg" "$dir/"
  local files finds="" depends=""
  files=$(cd "$dir" && ls msg/*.msg | tr '\n' ' ')
  for dep in "$@"; do
    finds="$finds find_package($dep REQUIRED)"
    depends="$depends<depend>$dep</depend>"
  done
  cat >"$dir/CMakeLists.txt" <<EOF
cmake_minimum_required(VERSION 3.16)
project($name)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
$finds
rosidl_generate_interfaces(\${PROJECT_NAME} $files ${*:+DEPENDENCIES $*})
ament_export_dependencies(rosidl_default_runtime)
ament_package()
EOF
  cat >"$dir/package.xml" <<EOF
<?xml version="1.0"?>
<package format="3"><name>$name</name><version>0.0.0</version><description>test copy</description>
<maintainer email="test@example.org">test</maintainer><license>Apache-2.0</license>
<buildtool_depend>ament_cmake</buildtool_depend>$depends
<member_of_group>rosidl_interface_packages</member_of_group><export><build_type>ament_cmake</build_type></export>
</package>
EOF
}

# Debian's python3 has the ROS 2 Python modules (python3-rosidl, ament_package).
build() {
  local dir=$1 name=$2
  if ! { cmake -S "$dir" -B "$work/build/$name" -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_PREFIX_PATH="$prefix" \
    -DPython3_EXECUTABLE=/usr/bin/python3 -DBUILD_TESTING=OFF &&
    cmake --build "$work/build/$name" -j2 && cmake --install "$work/build/$name"; } >"$work/$name.log" 2>&1; then
    echo "package_build_test: $name failed to build; its log:" >&2
    tail -40 "$work/$name.log" >&2
    exit 1
  fi
  echo "package_build_test: $name built and installed"
}

standard_package builtin_interfaces
standard_package std_msgs builtin_interfaces
standard_package geometry_msgs std_msgs
for p in builtin_interfaces std_msgs geometry_msgs; do build "$work/src/$p" "$p"; done
build "$src/idl/wsr_msgs" wsr_msgs

# Every message of the package is generated (the package's own list agrees with its msg/ directory).
for msg in "$src"/idl/wsr_msgs/msg/*.msg; do
  header=$(basename "$msg" .msg | sed -E 's/([a-z0-9])([A-Z])/\1_\2/g' | tr '[:upper:]' '[:lower:]')
  if [ ! -f "$prefix/include/wsr_msgs/wsr_msgs/msg/$header.hpp" ]; then
    echo "package_build_test: $(basename "$msg") is not in the package's build (idl/wsr_msgs/CMakeLists.txt)" >&2
    exit 1
  fi
done

# A node's view of the types (rosidl's C++ API), as docs/ros2.md describes them.
mkdir -p "$work/user"
cat >"$work/user/user.cpp" <<'EOF'
#include <cmath>
#include <cstdio>
#include <wsr_msgs/msg/bearing.hpp>
#include <wsr_msgs/msg/bearing_request.hpp>
#include <wsr_msgs/msg/localization.hpp>
#include <wsr_msgs/msg/service_status.hpp>
int main() {
  wsr_msgs::msg::BearingRequest r;
  r.header.stamp.sec = 1700000000;
  r.robot = "rx";
  r.mode = wsr_msgs::msg::BearingRequest::MODE_LATEST;
  r.timeout_s = 10.0;
  wsr_msgs::msg::Bearing b;
  b.azimuth_rad = -0.7;
  b.elevation_rad = 0.1;
  b.top_peaks.resize(2);
  b.top_peaks[1].azimuth_rad = 2.0;
  b.origin = wsr_msgs::msg::Bearing::ORIGIN_APERTURE_CENTROID;
  b.range_m = std::nan("");
  wsr_msgs::msg::Localization l;
  l.covariance_m2[3] = 0.09;
  l.neighbours_used.push_back("tx2");
  const bool ok = b.status == wsr_msgs::msg::Bearing::STATUS_OK && wsr_msgs::msg::Bearing::STATUS_BAD_REQUEST == 23 &&
                  wsr_msgs::msg::ServiceStatus::WIRE_VERSION == 2 && l.covariance_m2.size() == 4;
  std::printf("wsr_msgs C++ API: %s\n", ok ? "as documented" : "NOT as documented");
  return ok ? 0 : 1;
}
EOF
if ! g++ -std=c++17 -o "$work/user/user" "$work/user/user.cpp" -I"$prefix/include/wsr_msgs" \
  -I"$prefix/include/builtin_interfaces" -I"$prefix/include/std_msgs" -I"$prefix/include/geometry_msgs" \
  -I/usr/include/rosidl_runtime_cpp -I/usr/include/rosidl_runtime_c -I/usr/include/rosidl_typesupport_interface \
  -I/usr/include/rcutils >"$work/user.log" 2>&1; then
  echo "package_build_test: a program using the generated wsr_msgs C++ API does not compile:" >&2
  tail -30 "$work/user.log" >&2
  exit 1
fi
"$work/user/user"
rm -rf "$work"
