# DDS types: C++ generated at build time by fastddsgen into <build>/idl/generated/idl/.
# Consumers include "idl/<file>.h" (types) and "idl/<file>PubSubTypes.h" (TypeSupport).
# The generated code is eProsima's, not ours: it is compiled without -Werror and its
# headers are SYSTEM so that their warnings do not fail the project's own code.
# An IDL syntax error makes fastddsgen exit non-zero, which fails the build.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(ANGUILLA_IDL_FILES
  builtin_interfaces.idl
  std_msgs.idl
  geometry_msgs.idl
  sensor_msgs.idl
  nav_msgs.idl
  tf2_msgs.idl
  anguilla_msgs.idl
)

set(generated_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(generated_dir ${generated_root}/idl)
set(idl_paths "")
set(generated_sources "")
set(generated_headers "")
foreach(idl IN LISTS ANGUILLA_IDL_FILES)
  get_filename_component(stem ${idl} NAME_WE)
  list(APPEND idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${idl})
  list(APPEND generated_sources ${generated_dir}/${stem}.cxx ${generated_dir}/${stem}PubSubTypes.cxx)
  list(APPEND generated_headers ${generated_dir}/${stem}.h ${generated_dir}/${stem}PubSubTypes.h)
endforeach()

# fastddsgen also regenerates every IDL a file includes, so one run over all files writes
# builtin_interfaces.* several times, and a corrupt file was seen from a -j2 build. Instead
# each file is generated on its own into a scratch folder, one after the other, and only its
# own four outputs are copied into generated/idl: every output is written exactly once.
# -cs: case-sensitive names (member "pose" vs type "Pose_"); -replace: overwrite.
set(scratch_root ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen-scratch)
set(generate_commands COMMAND ${CMAKE_COMMAND} -E make_directory ${generated_dir})
foreach(idl IN LISTS ANGUILLA_IDL_FILES)
  get_filename_component(stem ${idl} NAME_WE)
  set(scratch ${scratch_root}/${stem})
  list(APPEND generate_commands
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${scratch}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${scratch}
    COMMAND ${FASTDDSGEN} -d ${scratch} -I ${CMAKE_CURRENT_SOURCE_DIR} -cs -replace
            ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
    COMMAND ${CMAKE_COMMAND} -E copy ${scratch}/${stem}.h ${scratch}/${stem}.cxx
            ${scratch}/${stem}PubSubTypes.h ${scratch}/${stem}PubSubTypes.cxx ${generated_dir})
endforeach()
add_custom_command(
  OUTPUT ${generated_sources} ${generated_headers}
  ${generate_commands}
  DEPENDS ${idl_paths}
  COMMENT "fastddsgen: generating C++ for ${ANGUILLA_IDL_FILES}"
  VERBATIM)

add_library(anguilla_idl STATIC ${generated_sources} ${generated_headers})
target_include_directories(anguilla_idl SYSTEM PUBLIC $<BUILD_INTERFACE:${generated_root}>
                           $<INSTALL_INTERFACE:${ANGUILLA_INSTALL_INCLUDEDIR}>)
# Installed beside the project's headers: include/anguilla/idl/<file>.h (cmake/install.cmake).
set(ANGUILLA_IDL_HEADERS ${generated_headers} PARENT_SCOPE)
target_link_libraries(anguilla_idl PUBLIC fastrtps fastcdr)
# Generated code has unused parameters and the like; keep its build quiet and never -Werror.
target_compile_options(anguilla_idl PRIVATE -w)
