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
