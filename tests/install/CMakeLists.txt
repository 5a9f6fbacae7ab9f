# An out-of-tree C++ program on the installed package (anguilla-dev): find_package(Anguilla)
# and a forward gait solved through the installed headers and static libraries.
# Built by tests/install/consumer_test.sh against a staging install, never the source tree.
cmake_minimum_required(VERSION 3.25)
project(anguilla_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Anguilla 0.1 REQUIRED)
add_executable(forward_gait forward_gait.cpp)
target_link_libraries(forward_gait PRIVATE Anguilla::gait)
