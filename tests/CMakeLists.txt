# unit/<folder>/<unit>_test.cpp mirror runtime/ and drivers/; integration/ runs whole
# subsystems together; uml/ runs binaries against real SocketCAN inside user-mode Linux;
# dds/ runs DDS processes inside private network namespaces; docs/ checks the manual against
# the program; benchmarks/ holds the Google Benchmark targets and bench programs.
if(ANGUILLA_BUILD_TESTS)
  add_subdirectory(unit)
  add_subdirectory(integration)
  add_subdirectory(uml)
  add_subdirectory(dds)
  add_subdirectory(idl)
  add_subdirectory(missions)
  add_subdirectory(docs)
endif()
if(ANGUILLA_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# The installed package (tests/install): a C++ program on a staging install of anguilla-dev,
# and both Debian packages built, linted, installed, used and purged in a throwaway root
# (root only; skipped, exit 77, otherwise).
anguilla_add_test(install_consumer_test
  SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.sh ARGS ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
  LABELS integration TIMEOUT 600)
anguilla_add_test(install_package_test
  SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/install/package_test.sh ARGS ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
  LABELS integration TIMEOUT 900)
# Both install the build's results: they run alone, after the build, never beside a relink.
set_tests_properties(install_consumer_test install_package_test PROPERTIES RUN_SERIAL TRUE)
