anguilla_add_library(sim SOURCES DEPS anguilla_can)
