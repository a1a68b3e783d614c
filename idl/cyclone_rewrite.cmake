# cmake -DIN=wsr_interfaces.idl -DOUT=cyclone.idl -P cyclone_rewrite.cmake
# Rewrites the ROS-layout IDL into the names Cyclone DDS must register to match fastddsgen -typeros2:
#   module pkg { module msg { struct X {...}; }; };  ->  module pkg { module msg { module dds_ { struct X_ ...
#   pkg::msg::X (a member's type)                    ->  pkg::msg::dds_::X_
# Only the top-level type name is compared on the wire, but nested names are rewritten too so that the
# file stays self-consistent.
file(READ ${IN} text)
# Drop comments first, so that words in comments are not rewritten.
string(REGEX REPLACE "//[^\n]*" "" text "${text}")
string(REGEX REPLACE "struct ([A-Za-z0-9_]+)" "struct \\1_" text "${text}")
string(REGEX REPLACE "([A-Za-z0-9_]+)::msg::([A-Za-z0-9_]+)" "\\1::msg::dds_::\\2_" text "${text}")
string(REGEX REPLACE "module msg \\{" "module msg { module dds_ {" text "${text}")
string(REGEX REPLACE "\\}; \\};" "}; }; };" text "${text}")
file(WRITE ${OUT} "// Generated from wsr_interfaces.idl by cyclone_rewrite.cmake. Do not edit.\n${text}")
