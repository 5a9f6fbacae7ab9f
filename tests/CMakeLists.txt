# unit/<folder>/<unit>_test.cpp mirror runtime/ and drivers/; integration/ runs whole
# subsystems together; uml/ runs binaries against real SocketCAN inside user-mode Linux;
# benchmarks/ holds the Google Benchmark targets.
if(ANGUILLA_BUILD_TESTS)
  add_subdirectory(unit)
  add_subdirectory(integration)
  add_subdirectory(uml)
endif()
if(ANGUILLA_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
