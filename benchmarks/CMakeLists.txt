find_package(CLI11 CONFIG QUIET)
if(CLI11_FOUND)
  add_executable(hympo_learner_bench learner_bench.cpp)
  target_link_libraries(hympo_learner_bench PRIVATE hympo::hympo CLI11::CLI11)
  hympo_target_defaults(hympo_learner_bench NATIVE)
  # The same program with the humanoid-sized spaces of the paper's learner-time claim (4 more
  # learner instantiations, about a minute of compile): built on request only,
  # `cmake --build build --target hympo_learner_bench_humanoid`.
  add_executable(hympo_learner_bench_humanoid EXCLUDE_FROM_ALL learner_bench.cpp)
  target_link_libraries(hympo_learner_bench_humanoid PRIVATE hympo::hympo CLI11::CLI11)
  target_compile_definitions(hympo_learner_bench_humanoid PRIVATE HYMPO_BENCH_HUMANOID)
  hympo_target_defaults(hympo_learner_bench_humanoid NATIVE)
  add_executable(hympo_policy_latency policy_latency.cpp)
  target_link_libraries(hympo_policy_latency PRIVATE hympo::hympo CLI11::CLI11)
  hympo_target_defaults(hympo_policy_latency NATIVE)
endif()

find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "hympo: Google Benchmark not found (Debian: libbenchmark-dev); benchmarks are skipped")
  return()
endif()
add_executable(hympo_network_bench network_bench.cpp)
target_link_libraries(hympo_network_bench PRIVATE hympo::hympo benchmark::benchmark)
hympo_target_defaults(hympo_network_bench NATIVE)

