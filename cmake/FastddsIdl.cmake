# wsr_fastdds_idl(<target> IDL <file.idl>... [OUTPUT_SUBDIR <dir>])
#
# Runs fastddsgen at build time (never committed; style rule 9) and wraps the generated sources in a
# static library <target>. Generated headers land in ${CMAKE_CURRENT_BINARY_DIR}/gen/<dir>/ and are included
# as "<dir>/<name>PubSubTypes.h". Options: -cs (case-sensitive: ROS-style `Time stamp;` fails without it),
# -typeros2 (register pkg::msg::dds_::X_ like rmw_fastrtps), -replace (regenerate over old output).
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

function(wsr_fastdds_idl target)
  cmake_parse_arguments(ARG "" "OUTPUT_SUBDIR" "IDL" ${ARGN})
  if(NOT ARG_OUTPUT_SUBDIR)
    set(ARG_OUTPUT_SUBDIR ${target})
  endif()
  set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/gen)
  set(gen_dir ${gen_root}/${ARG_OUTPUT_SUBDIR})
  set(sources "")
  set(headers "")
  foreach(idl IN LISTS ARG_IDL)
    get_filename_component(idl_abs ${idl} ABSOLUTE)
    get_filename_component(name ${idl} NAME_WE)
    set(out_cxx ${gen_dir}/${name}.cxx ${gen_dir}/${name}PubSubTypes.cxx)
    set(out_h ${gen_dir}/${name}.h ${gen_dir}/${name}PubSubTypes.h)
    add_custom_command(
      OUTPUT ${out_cxx} ${out_h}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
      COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -cs -typeros2 -d ${gen_dir} ${idl_abs}
      DEPENDS ${idl_abs}
      COMMENT "fastddsgen ${name}.idl"
      VERBATIM)
    list(APPEND sources ${out_cxx})
    list(APPEND headers ${out_h})
  endforeach()
  set_source_files_properties(${sources} ${headers} PROPERTIES GENERATED TRUE)
  add_library(${target} STATIC ${sources} ${headers})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${gen_root}>)
  target_link_libraries(${target} PUBLIC fastcdr fastrtps)
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
