# Example programs. Each follows the same conventions: --seed --steps --out --config --quick,
# a progress line on stderr, a CSV learning curve, and a last stdout line that is one JSON object.
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 QUIET)
if(NOT CLI11_FOUND OR NOT nlohmann_json_FOUND)
  message(STATUS "hympo: examples need CLI11 and nlohmann-json (Debian: libcli11-dev nlohmann-json3-dev); skipped")
  return()
endif()

find_package(Threads REQUIRED)
# What the programs share and is not a template: the sweep driver and the reporting (CSV,
# gnuplot, markdown, JSON), compiled once.
add_library(hympo_examples_common STATIC common/report.cpp common/sweep.cpp)
target_link_libraries(hympo_examples_common PUBLIC hympo::hympo CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
hympo_target_defaults(hympo_examples_common NATIVE)

function(hympo_example name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hympo_examples_common)
  hympo_target_defaults(${name} NATIVE)
endfunction()

hympo_example(hympo_pendulum pendulum/main.cpp)

# Box2D tasks (Debian: libbox2d-dev) and the validation experiments.
find_package(box2d CONFIG QUIET)
# The Box2D experiment program is the slowest example to build; a second compiler's suite may
# leave it out (the Box2D model tests still build).
option(HYMPO_BUILD_VALIDATE "Build hympo_validate (the paper's validation experiments)" ON)
if(box2d_FOUND)
  if(HYMPO_BUILD_VALIDATE)
    hympo_example(hympo_validate control/validate.cpp control/experiments_cartpole.cpp
                  control/experiments_cartpole_bins.cpp control/experiments_cartpole_argmax.cpp
                  control/experiments_lander.cpp control/experiments_reacher.cpp
                  control/experiments_acrobot.cpp control/experiments_swimmer.cpp)
    target_link_libraries(hympo_validate PRIVATE box2d::box2d Threads::Threads)
  endif()
  if(HYMPO_BUILD_TESTS)
    find_package(Catch2 2 REQUIRED)
    include(Catch)
    add_executable(test_control control/control.test.cpp $<TARGET_OBJECTS:hympo_test_main>)
    target_link_libraries(test_control PRIVATE hympo::hympo Catch2::Catch2 box2d::box2d)
    hympo_target_defaults(test_control)
    catch_discover_tests(test_control TEST_PREFIX "control: ")
    if(HYMPO_BUILD_VALIDATE)
      add_test(NAME "example: hympo_validate runs, writes --out, ends with a JSON line"
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_validate> -DCONFIG=${PROJECT_SOURCE_DIR}/tests/data/pendulum_tiny.json
                       -DOUT=${CMAKE_CURRENT_BINARY_DIR}/validate_out -DSUBDIR=cartpole-swingup
                       "-DFILES=curves.csv;config.json;result.json;results.md" "-DEXTRA=--experiments continuous --jobs 1"
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/check_example.cmake)
      # The experiment programs' checkpoints: one file per run in <out>/<task>/runs/, --resume
      # with the earlier --out continues every run to --steps; a bad file exits non-zero.
      set(sweep_args --task cartpole-swingup --experiments continuous --seeds 1 --eval-every 300 --eval-episodes 1
                     --periodic-eval-episodes 1 --jobs 1 --config ${PROJECT_SOURCE_DIR}/tests/data/pendulum_tiny.json)
      add_test(NAME "example: hympo_validate --checkpoint-every writes one checkpoint per run"
               COMMAND hympo_validate ${sweep_args} --steps 600 --checkpoint-every 200 --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_ckpt)
      set_tests_properties("example: hympo_validate --checkpoint-every writes one checkpoint per run" PROPERTIES
                           FIXTURES_SETUP sweep_ckpt)
      add_test(NAME "example: hympo_validate --resume DIR continues each run to --steps in total"
               COMMAND hympo_validate ${sweep_args} --steps 900 --resume ${CMAKE_CURRENT_BINARY_DIR}/sweep_ckpt
                       --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_resumed)
      set_tests_properties("example: hympo_validate --resume DIR continues each run to --steps in total" PROPERTIES
                           FIXTURES_REQUIRED sweep_ckpt PASS_REGULAR_EXPRESSION "\"env_steps\":900")
      add_test(NAME "example: hympo_validate --resume of a bad file exits non-zero"
               COMMAND hympo_validate ${sweep_args} --steps 900 --resume ${PROJECT_SOURCE_DIR}/tests/data/bad_key.json
                       --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_bad)
      set_tests_properties("example: hympo_validate --resume of a bad file exits non-zero" PROPERTIES WILL_FAIL TRUE)
      add_test(NAME "example: hympo_validate --resume of a bad file says why"
               COMMAND hympo_validate ${sweep_args} --steps 900 --resume ${PROJECT_SOURCE_DIR}/tests/data/bad_key.json
                       --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_bad2)
      set_tests_properties("example: hympo_validate --resume of a bad file says why" PROPERTIES
                           PASS_REGULAR_EXPRESSION "not a hympo file")
    endif()
  endif()
else()
  message(STATUS "hympo: Box2D not found (Debian: libbox2d-dev); hympo_validate skipped")
endif()

# ODE robot tasks (Debian: libode-dev; no CMake config, so pkg-config). -ffp-contract=off keeps
# ODE examples reproducible across -march (FMA contraction in our code changed grasp results).
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(ODE QUIET IMPORTED_TARGET ode)
endif()
if(ODE_FOUND)
  hympo_example(hympo_furuta furuta/main.cpp)
  target_link_libraries(hympo_furuta PRIVATE PkgConfig::ODE Threads::Threads)
  target_compile_options(hympo_furuta PRIVATE -ffp-contract=off)
  hympo_example(hympo_arm_lift arm_lift/main.cpp)
  target_link_libraries(hympo_arm_lift PRIVATE PkgConfig::ODE Threads::Threads)
  target_compile_options(hympo_arm_lift PRIVATE -ffp-contract=off)
  hympo_example(hympo_peg_in_hole peg_in_hole/main.cpp)
  target_link_libraries(hympo_peg_in_hole PRIVATE PkgConfig::ODE Threads::Threads)
  target_compile_options(hympo_peg_in_hole PRIVATE -ffp-contract=off)
  if(HYMPO_BUILD_TESTS)
    find_package(Catch2 2 REQUIRED)
    include(Catch)
    add_executable(test_furuta furuta/furuta.test.cpp $<TARGET_OBJECTS:hympo_test_main>)
    target_link_libraries(test_furuta PRIVATE hympo::hympo Catch2::Catch2 PkgConfig::ODE Threads::Threads)
    hympo_target_defaults(test_furuta)
    target_compile_options(test_furuta PRIVATE -ffp-contract=off)
    catch_discover_tests(test_furuta TEST_PREFIX "furuta: ")
    add_executable(test_arm_lift arm_lift/arm_lift.test.cpp $<TARGET_OBJECTS:hympo_test_main>)
    target_link_libraries(test_arm_lift PRIVATE hympo::hympo Catch2::Catch2 PkgConfig::ODE)
    hympo_target_defaults(test_arm_lift)
    target_compile_options(test_arm_lift PRIVATE -ffp-contract=off)
    catch_discover_tests(test_arm_lift TEST_PREFIX "arm_lift: ")
    add_test(NAME "example: hympo_arm_lift runs, writes --out, ends with a JSON line"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_arm_lift> -DCONFIG=${PROJECT_SOURCE_DIR}/tests/data/pendulum_tiny.json
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/arm_lift_out -DSUBDIR=arm-lift
                     "-DFILES=curves.csv;config.json;result.json;results.md" "-DEXTRA=--experiments both --jobs 1"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_example.cmake)
    add_executable(test_peg_in_hole peg_in_hole/peg_in_hole.test.cpp $<TARGET_OBJECTS:hympo_test_main>)
    target_link_libraries(test_peg_in_hole PRIVATE hympo::hympo Catch2::Catch2 PkgConfig::ODE)
    hympo_target_defaults(test_peg_in_hole)
    target_compile_options(test_peg_in_hole PRIVATE -ffp-contract=off)
    catch_discover_tests(test_peg_in_hole TEST_PREFIX "peg: ")
    add_test(NAME "example: hympo_peg_in_hole runs, writes --out, ends with a JSON line"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_peg_in_hole> -DCONFIG=${PROJECT_SOURCE_DIR}/tests/data/pendulum_tiny.json
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/peg_out -DSUBDIR=peg-in-hole
                     "-DFILES=curves.csv;config.json;result.json;results.md" "-DEXTRA=--experiments hybrid --jobs 1"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_example.cmake)
    add_test(NAME "example: hympo_furuta runs, writes --out, ends with a JSON line"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_furuta> -DCONFIG=${PROJECT_SOURCE_DIR}/tests/data/pendulum_tiny.json
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/furuta_out -DSUBDIR=furuta-shaped
                     "-DFILES=curves.csv;config.json;result.json;results.md" "-DEXTRA=--task furuta-shaped --experiments repeat --jobs 1"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_example.cmake)
  endif()
else()
  message(STATUS "hympo: ODE not found (Debian: libode-dev); the Furuta, arm-lift and peg-in-hole examples skipped")
endif()

# Environment throughput of every model (needs both engines).
if(box2d_FOUND AND ODE_FOUND)
  hympo_example(hympo_env_bench env_bench.cpp)
  target_link_libraries(hympo_env_bench PRIVATE box2d::box2d PkgConfig::ODE)
  target_compile_options(hympo_env_bench PRIVATE -ffp-contract=off)
  if(HYMPO_BUILD_TESTS)
    add_test(NAME "example: hympo_env_bench measures every model" COMMAND hympo_env_bench --seconds 0.05)
    set_tests_properties("example: hympo_env_bench measures every model" PROPERTIES
                         PASS_REGULAR_EXPRESSION "\"peg-in-hole\":[0-9]")
  endif()
endif()

if(HYMPO_BUILD_TESTS)
  # The example conventions, checked by ctest: --config overrides, --out files, last stdout line
  # is one JSON object with the required keys; a typo in a config file is an error naming it.
  set(data ${PROJECT_SOURCE_DIR}/tests/data)
  add_test(NAME "example: hympo_pendulum runs, writes --out, ends with a JSON line"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pendulum> -DCONFIG=${data}/pendulum_tiny.json
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/pendulum_out -P ${CMAKE_CURRENT_SOURCE_DIR}/check_example.cmake)
  # Checkpoints: --checkpoint-every writes <out>/checkpoint.hympo; --resume continues it to
  # --steps in total; a file that is not a checkpoint is an error that says so.
  add_test(NAME "example: hympo_pendulum writes a checkpoint"
           COMMAND hympo_pendulum --steps 600 --eval-every 0 --eval-episodes 1 --config ${data}/pendulum_tiny.json
                   --checkpoint-every 200 --out ${CMAKE_CURRENT_BINARY_DIR}/pendulum_ckpt)
  set_tests_properties("example: hympo_pendulum writes a checkpoint" PROPERTIES FIXTURES_SETUP pendulum_ckpt)
  add_test(NAME "example: hympo_pendulum resumes from its checkpoint to --steps in total"
           COMMAND hympo_pendulum --resume ${CMAKE_CURRENT_BINARY_DIR}/pendulum_ckpt/checkpoint.hympo --steps 800
                   --eval-every 0 --eval-episodes 1 --config ${data}/pendulum_tiny.json)
  set_tests_properties("example: hympo_pendulum resumes from its checkpoint to --steps in total" PROPERTIES
                       FIXTURES_REQUIRED pendulum_ckpt PASS_REGULAR_EXPRESSION "\"env_steps\":800.*\"resumed_at\":600")
  add_test(NAME "example: hympo_pendulum --resume of a bad file exits non-zero"
           COMMAND hympo_pendulum --resume ${data}/bad_key.json --steps 10)
  set_tests_properties("example: hympo_pendulum --resume of a bad file exits non-zero" PROPERTIES WILL_FAIL TRUE)
  add_test(NAME "example: hympo_pendulum --resume of a bad file says why"
           COMMAND hympo_pendulum --resume ${data}/bad_key.json --steps 10)
  set_tests_properties("example: hympo_pendulum --resume of a bad file says why" PROPERTIES
                       PASS_REGULAR_EXPRESSION "not a hympo file")
  add_test(NAME "example: hympo_pendulum rejects an unknown config key"
           COMMAND hympo_pendulum --steps 10 --config ${data}/bad_key.json)
  set_tests_properties("example: hympo_pendulum rejects an unknown config key" PROPERTIES
                       WILL_FAIL TRUE)
  add_test(NAME "example: hympo_pendulum names the unknown config key"
           COMMAND hympo_pendulum --steps 10 --config ${data}/bad_key.json)
  set_tests_properties("example: hympo_pendulum names the unknown config key" PROPERTIES
                       PASS_REGULAR_EXPRESSION "config key \"batch_sise\" is not an AgentConfig or TrainOptions field")
endif()

# The UDP robot bridge (a simulated robot process), the agent's UdpAdapter, and the two
# demos: training through the bridge and deploying a policy file through it (issue 6).
hympo_example(hympo_robot_bridge hardware/bridge.cpp)
hympo_example(hympo_udp_train hardware/train_udp.cpp)
hympo_example(hympo_udp_deploy hardware/deploy_udp.cpp)
foreach(t hympo_robot_bridge hympo_udp_train hympo_udp_deploy)
  target_link_libraries(${t} PRIVATE Threads::Threads)
endforeach()
if(HYMPO_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  add_executable(test_hardware hardware/hardware.test.cpp $<TARGET_OBJECTS:hympo_test_main>)
  target_link_libraries(test_hardware PRIVATE hympo::hympo Catch2::Catch2 nlohmann_json::nlohmann_json Threads::Threads)
  target_compile_definitions(test_hardware PRIVATE HYMPO_BRIDGE_EXE="$<TARGET_FILE:hympo_robot_bridge>")
  add_dependencies(test_hardware hympo_robot_bridge)
  hympo_target_defaults(test_hardware)
  catch_discover_tests(test_hardware TEST_PREFIX "hardware: ")
  # The demos end to end: train through the bridge (a short run), then deploy its policy file.
  add_test(NAME "example: hympo_udp_train trains through the bridge, writes a policy, ends with a JSON line"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_udp_train> -DCONFIG=${PROJECT_SOURCE_DIR}/tests/data/pendulum_tiny.json
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/udp_train_out
                   "-DFILES=curve.csv;config.json;result.json;policy.hympo" "-DEXTRA=--speed 20"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_example.cmake)
  set_tests_properties("example: hympo_udp_train trains through the bridge, writes a policy, ends with a JSON line"
                       PROPERTIES FIXTURES_SETUP udp_policy)
  add_test(NAME "example: hympo_udp_deploy runs the policy file through the bridge"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_udp_deploy> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/udp_deploy_out
                   "-DFILES=episodes.csv;result.json"
                   -DPLAIN=1 "-DEXTRA=--policy ${CMAKE_CURRENT_BINARY_DIR}/udp_train_out/policy.hympo --episodes 2 --speed 20"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_example.cmake)
  set_tests_properties("example: hympo_udp_deploy runs the policy file through the bridge" PROPERTIES FIXTURES_REQUIRED udp_policy)
endif()
