# Install rules, the CMake package for C++ users, and the Debian packages built with CPack
# (scripts/package). Two components, two packages:
#   runtime -> anguilla      the command, its data (robot file, missions, plotting scripts),
#                            the manual page, bash completion, the systemd unit and its user
#   dev     -> anguilla-dev  headers, static libraries and the CMake package (find_package)
# CPack has no debhelper: the copyright file, changelog.Debian.gz and the maintainer scripts
# are scripts/packaging's; stripping and Depends (dpkg-shlibdeps) are CPack's.

set(packaging ${PROJECT_SOURCE_DIR}/scripts/packaging)
set(share ${CMAKE_INSTALL_DATADIR}/anguilla)
set(doc ${CMAKE_INSTALL_DATADIR}/doc/anguilla)

# --- runtime ---------------------------------------------------------------------------
install(TARGETS anguilla RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/runtime/config/robots/reel2.yaml
        DESTINATION ${share}/robots COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/missions/ DESTINATION ${share}/missions
        COMPONENT runtime FILES_MATCHING PATTERN "*.lua")
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_gait.py ${PROJECT_SOURCE_DIR}/scripts/plot_run.py
        DESTINATION ${share} COMPONENT runtime)
# The robot file the service reads (/etc/anguilla/<name>.yaml): a conffile, REEL II's on can0.
install(FILES ${PROJECT_SOURCE_DIR}/runtime/config/robots/reel2.yaml
        DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/anguilla RENAME eel.yaml COMPONENT runtime)
install(FILES ${packaging}/anguilla-teleop@.service DESTINATION /lib/systemd/system
        COMPONENT runtime)
install(FILES ${packaging}/anguilla.sysusers DESTINATION /usr/lib/sysusers.d RENAME anguilla.conf
        COMPONENT runtime)
install(FILES ${packaging}/anguilla.bash-completion
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME anguilla
        COMPONENT runtime)
install(FILES ${packaging}/80-can0.network DESTINATION ${doc}/examples COMPONENT runtime)
install(FILES ${packaging}/copyright DESTINATION ${doc} COMPONENT runtime)

# The manual page: help2man over the command's own --help (every subcommand's too), so it
# cannot drift from the options; gzip -9n as Debian policy asks.
find_program(HELP2MAN help2man)
find_program(GZIP gzip REQUIRED)
if(HELP2MAN)
  set(man ${PROJECT_BINARY_DIR}/man/anguilla.1)
  add_custom_command(
    OUTPUT ${man}.gz
    COMMAND ${packaging}/make_manpage ${HELP2MAN} $<TARGET_FILE:anguilla> ${man}
    COMMAND ${GZIP} -9nf ${man}
    DEPENDS anguilla ${packaging}/make_manpage
    COMMENT "help2man: the manual page anguilla(1)"
    VERBATIM)
  add_custom_target(anguilla_manpage ALL DEPENDS ${man}.gz)
  install(FILES ${man}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT runtime)
else()
  message(STATUS "help2man not found: no manual page (scripts/setup installs it)")
endif()
# changelog.Debian.gz, compressed reproducibly (no name, no time stamp).
set(changelog ${PROJECT_BINARY_DIR}/packaging/changelog.Debian)
configure_file(${packaging}/changelog.Debian.in ${changelog} @ONLY)
add_custom_command(
  OUTPUT ${changelog}.gz
  COMMAND ${GZIP} -9nc ${changelog} > ${changelog}.gz
  DEPENDS ${changelog}
  VERBATIM)
add_custom_target(anguilla_changelog ALL DEPENDS ${changelog}.gz)
install(FILES ${changelog}.gz DESTINATION ${doc} COMPONENT runtime)

# --- dev: headers, static libraries, the CMake package ----------------------------------
set(ANGUILLA_EXPORTED clock model gait estimate idl bus can sim config control mission teleop)
set(exported_targets "")
foreach(name IN LISTS ANGUILLA_EXPORTED)
  list(APPEND exported_targets anguilla_${name})
  set_target_properties(anguilla_${name} PROPERTIES EXPORT_NAME ${name})
endforeach()
# Anguilla::runtime: every library at once.
add_library(anguilla_runtime INTERFACE)
target_link_libraries(anguilla_runtime INTERFACE ${exported_targets})
set_target_properties(anguilla_runtime PROPERTIES EXPORT_NAME runtime)
install(TARGETS ${exported_targets} anguilla_runtime EXPORT AnguillaTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${ANGUILLA_INSTALL_INCLUDEDIR})
foreach(folder runtime/clock runtime/model runtime/gait runtime/estimate runtime/bus drivers/can
               drivers/sim runtime/config runtime/control runtime/mission runtime/teleop)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${ANGUILLA_INSTALL_INCLUDEDIR}/${folder}
          COMPONENT dev FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES ${ANGUILLA_IDL_HEADERS} DESTINATION ${ANGUILLA_INSTALL_INCLUDEDIR}/idl COMPONENT dev)
set(cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/Anguilla)
install(EXPORT AnguillaTargets NAMESPACE Anguilla:: DESTINATION ${cmake_dir} COMPONENT dev)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/AnguillaConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/AnguillaConfig.cmake
                              INSTALL_DESTINATION ${cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/AnguillaConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/AnguillaConfig.cmake
              ${PROJECT_BINARY_DIR}/AnguillaConfigVersion.cmake
        DESTINATION ${cmake_dir} COMPONENT dev)
install(FILES ${packaging}/copyright DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/anguilla-dev
        COMPONENT dev)
install(FILES ${changelog}.gz DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/anguilla-dev COMPONENT dev)

# --- the Debian packages ----------------------------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME anguilla)
set(CPACK_PACKAGE_VENDOR "Anguilla developers")
set(CPACK_PACKAGE_CONTACT "Anguilla developers <anguilla-dev@anguilla.invalid>")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
# No CPACK_PACKAGE_DESCRIPTION_SUMMARY: each package's description opens with its synopsis.
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
# Debian revision 1 (a package, not a native one: changelog.Debian.gz); the files keep the
# upstream version: build/anguilla_<version>_<arch>.deb.
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
execute_process(COMMAND dpkg --print-architecture OUTPUT_VARIABLE deb_arch
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT deb_arch)
  set(deb_arch amd64)
endif()
set(CPACK_DEBIAN_RUNTIME_FILE_NAME anguilla_${PROJECT_VERSION}_${deb_arch}.deb)
set(CPACK_DEBIAN_DEV_FILE_NAME anguilla-dev_${PROJECT_VERSION}_${deb_arch}.deb)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME anguilla)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
# What the command runs rather than links: systemd (the system user from sysusers.d, the unit);
# Debian's python3 with matplotlib and numpy for --plot.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "systemd")
# Only --plot runs them: recommended, so a robot's computer may go without the plotting stack.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "python3, python3-matplotlib, python3-numpy")
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION
    "runtime that swims the robotic eel REEL II
Anguilla computes near-optimal gaits with the Basis Algorithm (Ceres), plays
them to CiA 402 joint drives over SocketCAN at a fixed rate, runs Lua missions
that chain gaits, and carries state estimates and teleoperation commands on a
DDS bus (Fast DDS, ROS 2 naming). A simulated joint driver runs every mission
and test without the robot. Includes the systemd unit anguilla-teleop@.service
(not enabled on installation).")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA
    "${packaging}/conffiles;${packaging}/postinst;${packaging}/prerm;${packaging}/postrm")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME anguilla-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_DESCRIPTION
    "C++ libraries of the eel runtime Anguilla (headers, CMake package)
find_package(Anguilla REQUIRED) gives the imported targets Anguilla::runtime
(everything) and one per library (Anguilla::model, Anguilla::gait, ...), with
the headers under /usr/include/anguilla.")
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "libeigen3-dev, libceres-dev, libgoogle-glog-dev, liblua5.4-dev, libfastrtps-dev, libfastcdr-dev, nlohmann-json3-dev, libfmt-dev, libspdlog-dev, libyaml-cpp-dev, pkg-config")
include(CPack)
