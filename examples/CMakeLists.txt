# Example programs. Each follows the same conventions: --seed --steps --out --config --quick,
# a progress line on stderr, a CSV learning curve, and a last stdout line that is one JSON object.
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 QUIET)
if(NOT CLI11_FOUND OR NOT nlohmann_json_FOUND)
  message(STATUS "hympo: examples need CLI11 and nlohmann-json (Debian: libcli11-dev nlohmann-json3-dev); skipped")
  return()
endif()

function(hympo_example name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hympo::hympo CLI11::CLI11 nlohmann_json::nlohmann_json)
  hympo_target_defaults(${name} NATIVE)
endfunction()

hympo_example(hympo_pendulum pendulum/main.cpp)
