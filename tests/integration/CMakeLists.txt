# Integration tests: real processes over loopback only. The capture protocol on the loopback radio
# needs no DDS; the rest runs real service processes and real Fast DDS participants (built-in
# loopback participant or deploy/dds/loopback.xml), each test on its own domain (pid % 100 + 1).
add_subdirectory(capture)
if(NOT WSR_BUILD_DDS)
  return()
endif()

wsr_add_catch_test(dds_integration_test
  SOURCES dds_integration_test.cpp
  LIBS wsr_dds wsr_dataset wsr_service_base nlohmann_json::nlohmann_json
  SANITIZE_SPEC "[sanitize]")
# The tests run `wsr demo` and the services from this build tree.
add_dependencies(dds_integration_test wsr wsr-csi-capture wsr-pose-provider wsr-pairing-service wsr-aoa-engine wsr-localizer)

# DDS Security: the keystore of `wsr security`, a secured domain against an outsider, the grants, and the
# secured demo team under attack.
wsr_add_catch_test(security_test
  SOURCES security_test.cpp
  LIBS wsr_dds wsr_dataset nlohmann_json::nlohmann_json
  SANITIZE_SPEC "[sanitize]")
add_dependencies(security_test wsr wsr-csi-capture wsr-pose-provider wsr-pairing-service wsr-aoa-engine wsr-localizer)

# The Cyclone DDS side of the interop test: its own code generator (idlc) on the IDL rewritten from
# the ROS 2 interface packages by idl/gen_idl.py --flavour cyclone.
idlc_generate(TARGET wsr_cyclone_types FILES ${WSR_CYCLONE_IDL} DEFAULT_EXTENSIBILITY final)
# idlc_generate's own target depends on the rewritten IDL, a file generated in idl/: order it after
# the target that writes it (a file dependency alone does not cross directories; a fresh build failed).
add_dependencies(wsr_cyclone_types wsr_cyclone_idl)
add_dependencies(wsr_cyclone_types_generate wsr_cyclone_idl)
wsr_add_catch_test(cyclone_interop_test
  SOURCES cyclone_interop_test.cpp
  LIBS wsr_dds wsr_cyclone_types CycloneDDS::ddsc)
add_dependencies(cyclone_interop_test wsr-pose-provider wsr-aoa-engine wsr-localizer)

# Serialization only, no participants: our Fast DDS bytes against Cyclone's reading of ROS 2's definitions.
wsr_add_catch_test(ros2_wire_identity_test
  SOURCES ros2_wire_identity_test.cpp
  LIBS wsr_dds wsr_cyclone_types CycloneDDS::ddsc)

# Hostile and implausible inputs to a running pairing-service and aoa-engine (issue 11): oversized samples
# (with the process's VmHWM), poses out of physics, request floods, invalid requests.
wsr_add_catch_test(dds_input_bounds_test
  SOURCES input_bounds_test.cpp
  LIBS wsr_dds
  SANITIZE_SPEC "[sanitize]")
add_dependencies(dds_input_bounds_test wsr-pairing-service wsr-aoa-engine)
