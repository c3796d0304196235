cmake_minimum_required(VERSION 3.20)
project(hympo_consumer_add_subdirectory LANGUAGES CXX)
add_subdirectory(${HYMPO_DIR} hympo)
if(HYMPO_BUILD_TESTS OR HYMPO_BUILD_EXAMPLES OR HYMPO_BUILD_BENCHMARKS)
  message(FATAL_ERROR "hympo's tests/examples/benchmarks must default OFF when it is not the top-level project")
endif()
add_executable(consumer ../consumer.cpp)
target_link_libraries(consumer PRIVATE hympo::hympo hympo::kernels)  # the kernels: optional, built on demand
