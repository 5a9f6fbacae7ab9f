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

# One fastddsgen run for all files: it also regenerates every included IDL, so per-file
# commands would write the same outputs twice. -cs: case-sensitive names (member "pose" vs
# type "Pose_"); -replace: overwrite the previous generation.
add_custom_command(
  OUTPUT ${generated_sources} ${generated_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${generated_dir}
  COMMAND ${FASTDDSGEN} -d ${generated_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} -cs -replace ${idl_paths}
  DEPENDS ${idl_paths}
  COMMENT "fastddsgen: generating C++ for ${ANGUILLA_IDL_FILES}"
  VERBATIM)

add_library(anguilla_idl STATIC ${generated_sources} ${generated_headers})
target_include_directories(anguilla_idl SYSTEM PUBLIC ${generated_root})
target_link_libraries(anguilla_idl PUBLIC fastrtps fastcdr)
# Generated code has unused parameters and the like; keep its build quiet and never -Werror.
target_compile_options(anguilla_idl PRIVATE -w)
