cmake_minimum_required(VERSION 3.25)
project(anguilla VERSION 0.1.0 LANGUAGES CXX)

# Anguilla: a runtime that swims the robotic eel REEL II.
# Layout (fixed): runtime/<concept>, drivers/<concept>, idl/, scripts/, tests/.
# Every runtime/ and drivers/ folder is one library target named anguilla_<folder>.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every executable (anguilla, tests, benchmarks) lands in <build>/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ANGUILLA_BUILD_TESTS "Build the unit and integration tests" ON)
option(ANGUILLA_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(glog REQUIRED CONFIG)  # Ceres logs through it; the anguilla command routes it
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4)
if(ANGUILLA_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(ANGUILLA_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Installed as Debian installs it (scripts/package): /usr, /etc, /lib/systemd/system. A staging
# install goes through DESTDIR (DESTDIR=stage cmake --install build), never --prefix: the
# unit and the robot file have absolute homes.
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix (Debian's)" FORCE)
endif()
include(GNUInstallDirs)
# Installed headers keep their source paths under include/anguilla: "runtime/model/eel_model.h".
set(ANGUILLA_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/anguilla)

# Warnings as errors on the project's own code only (third-party headers are SYSTEM).
add_library(anguilla_warnings INTERFACE)
target_compile_options(anguilla_warnings INTERFACE -Wall -Wextra -Werror)

# anguilla_add_library(<folder-name> SOURCES ... DEPS ...): the one way a folder
# becomes a library target. Headers sit beside the sources and are included as
# "<top>/<folder>/<file>.h", e.g. #include "runtime/model/eel_model.h".
function(anguilla_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(ARG_SOURCES)
    add_library(anguilla_${name} STATIC ${ARG_SOURCES})
    target_include_directories(anguilla_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                               $<INSTALL_INTERFACE:${ANGUILLA_INSTALL_INCLUDEDIR}>)
    target_link_libraries(anguilla_${name} PUBLIC ${ARG_DEPS}
                          PRIVATE $<BUILD_INTERFACE:anguilla_warnings>)
  else()
    add_library(anguilla_${name} INTERFACE)
    target_include_directories(anguilla_${name} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                               $<INSTALL_INTERFACE:${ANGUILLA_INSTALL_INCLUDEDIR}>)
    target_link_libraries(anguilla_${name} INTERFACE ${ARG_DEPS})
  endif()
endfunction()

# The one way a test is registered with CTest:
#   anguilla_add_test(<name> SOURCES ... DEPS ... [LABELS ...] [TIMEOUT s])
#     a GoogleTest binary <name> built from SOURCES;
#   anguilla_add_test(<name> SCRIPT <file> [ARGS ...] [NETNS] [ENVIRONMENT VAR=value ...]
#                     [LABELS ...] [TIMEOUT s])
#     a script (bash, or /usr/bin/python3 for .py) run with ARGS; NETNS runs it inside
#     tests/dds/in_netns.sh, a private network namespace with only loopback (every test that
#     makes a DDS participant);
#   anguilla_add_test(<name> COMMAND <program> [args ...] [LABELS ...] [TIMEOUT s])
#     any other program, e.g. `anguilla test FILE.lua` ($<TARGET_FILE:anguilla>).
function(anguilla_add_test name)
  cmake_parse_arguments(ARG "NETNS" "SCRIPT;TIMEOUT" "SOURCES;DEPS;LABELS;ARGS;ENVIRONMENT;COMMAND"
                        ${ARGN})
  if(ARG_COMMAND)
    add_test(NAME ${name} COMMAND ${ARG_COMMAND})
  elseif(ARG_SCRIPT)
    if(ARG_SCRIPT MATCHES "[.]py$")
      set(command /usr/bin/python3 ${ARG_SCRIPT} ${ARG_ARGS})
    else()
      set(command bash ${ARG_SCRIPT} ${ARG_ARGS})
    endif()
    if(ARG_NETNS)
      set(command ${PROJECT_SOURCE_DIR}/tests/dds/in_netns.sh ${command})
    endif()
    add_test(NAME ${name} COMMAND ${command})
  else()
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main anguilla_warnings)
    add_test(NAME ${name} COMMAND ${name})
  endif()
  # A test that cannot run here says so and exits 77: ctest counts it skipped, never passed.
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
  if(ARG_ENVIRONMENT)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${ARG_ENVIRONMENT}")
  endif()
  if(ARG_TIMEOUT)
    set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  endif()
endfunction()

# The layout, in dependency order (dependencies point one way: model <- gait <- ...).
set(ANGUILLA_FOLDERS
  runtime/clock
  runtime/model
  runtime/gait
  runtime/estimate
  idl
  runtime/bus
  drivers/can
  drivers/sim
  runtime/config
  runtime/control
  runtime/mission
  runtime/teleop
  runtime/app
)
foreach(folder IN LISTS ANGUILLA_FOLDERS)
  add_subdirectory(${folder})
endforeach()

# Install rules, the CMake package for C++ users and the Debian packages (scripts/package).
include(cmake/install.cmake)

# tests/ holds unit, integration and uml tests and the benchmarks (tests/benchmarks).
add_subdirectory(tests)
# A developer's private experiments (not in the repository).
if(ANGUILLA_SCRATCH AND EXISTS ${PROJECT_SOURCE_DIR}/scratch/CMakeLists.txt)
  add_subdirectory(scratch)
endif()
