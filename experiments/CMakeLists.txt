# The experiment programs over the task models (tasks/). Each follows the example conventions:
# --seed --steps --out --config --quick, a progress line on stderr, a CSV learning curve, and a
# last stdout line that is one JSON object.
#
#   pendulum/     hympo_pendulum, the quick-start program (scripts/demo): the pendulum swing-up
#   *.cpp         hympo_validate, hympo_furuta, hympo_arm_lift, hympo_peg_in_hole, hympo_pamdp,
#                 hympo_mpi_train, hympo_env_bench
#   hardware/     the UDP robot bridge, its adapter, and the programs that train and deploy through it
#   common/       what the programs share (flags, the run, the sweep, reports), compiled once
#   tests/        the end-to-end checks the ctests below run (cmake -P scripts)
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 QUIET)
if(NOT CLI11_FOUND OR NOT nlohmann_json_FOUND)
  message(STATUS "hympo: examples need CLI11 and nlohmann-json (Debian: libcli11-dev nlohmann-json3-dev); skipped")
  return()
endif()
find_package(Threads REQUIRED)

# The programs share one precompiled header (Eigen and hympo: about 3 s of every program
# translation unit), built with their flags. It pays off over many programs; scripts/demo,
# which builds one, turns it off (building it would be on that build's critical path).
option(HYMPO_EXAMPLES_PCH "Precompile Eigen and hympo for the example programs" ON)
if(HYMPO_EXAMPLES_PCH)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/pch_anchor.cpp CONTENT "// the example programs' precompiled header\n")
  add_library(hympo_examples_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/pch_anchor.cpp)
  target_link_libraries(hympo_examples_pch PUBLIC hympo::hympo)
  hympo_target_defaults(hympo_examples_pch NATIVE)
  target_precompile_headers(hympo_examples_pch PRIVATE <hympo/hympo.hpp> <Eigen/Core> <vector> <string>)
endif()

# hympo_example(<name> [SWEEP] <sources>...): a program; SWEEP links the sweep driver.
function(hympo_example name)
  cmake_parse_arguments(ARG "SWEEP" "" "" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  if(ARG_SWEEP)
    target_link_libraries(${name} PRIVATE hympo_examples_sweep)
  else()
    target_link_libraries(${name} PRIVATE hympo_examples_common)
  endif()
  hympo_target_defaults(${name} NATIVE)
  if(HYMPO_EXAMPLES_PCH)
    target_precompile_headers(${name} REUSE_FROM hympo_examples_pch)
  endif()
endfunction()

# The Catch2 tests of the programs' parts (the UDP bridge's; the task models' tests are in
# tasks/), through hympo_catch_test (cmake/hympo_warnings.cmake).
set(hympo_example_tests OFF)
if(HYMPO_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  set(hympo_example_tests ON)
endif()

set(data ${PROJECT_SOURCE_DIR}/tests/data)
set(check ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_example.cmake)
set(check_resume ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_resume.cmake)

hympo_example(hympo_pendulum pendulum/main.cpp pendulum/train_gears.cpp pendulum/train_bins.cpp)
target_link_libraries(hympo_pendulum PRIVATE hympo::tasks_classic)

# Defined after hympo_pendulum: Ninja starts ready files in the order of the build file, so the
# quick-start program's two long translation units (the agent stacks) start first and the
# shared files fill the other core (scripts/demo: docs/benchmarks.md, "Build times").
# What the programs share and is not a template (the flags and the reporting: CSV, gnuplot,
# markdown, JSON; the sweep driver apart, for the experiment programs), compiled once at -O1
# (none of it is on a hot path): the programs' own files parse neither CLI11 nor nlohmann-json.
add_library(hympo_examples_common STATIC common/cli.cpp common/report.cpp)
target_link_libraries(hympo_examples_common PUBLIC hympo::hympo CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
hympo_target_defaults(hympo_examples_common NATIVE)
target_compile_options(hympo_examples_common PRIVATE -O1)
add_library(hympo_examples_sweep STATIC common/sweep.cpp)
target_link_libraries(hympo_examples_sweep PUBLIC hympo_examples_common)
hympo_target_defaults(hympo_examples_sweep NATIVE)
target_compile_options(hympo_examples_sweep PRIVATE -O1)

# The validation experiments on the Box2D tasks (hympo::tasks_box2d).
# The Box2D experiment program is the slowest example to build.
option(HYMPO_BUILD_VALIDATE "Build hympo_validate (the paper's validation experiments)" ON)
if(box2d_FOUND)
  if(HYMPO_BUILD_VALIDATE)
    hympo_example(hympo_validate SWEEP validate.cpp validate_cartpole.cpp
                  validate_cartpole_bins.cpp validate_cartpole_argmax.cpp
                  validate_lander.cpp validate_reacher.cpp
                  validate_acrobot.cpp validate_swimmer.cpp)
    target_link_libraries(hympo_validate PRIVATE hympo::tasks_box2d)
    # The seven task files compile as three unity groups: every file pays about 10-15 s for
    # what all agent stacks share (networks, Eigen's kernels), an extra stack costs 1-3 s.
    set_target_properties(hympo_validate PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
    set_source_files_properties(validate_cartpole.cpp validate_cartpole_bins.cpp
                                validate_cartpole_argmax.cpp PROPERTIES UNITY_GROUP cartpole)
    set_source_files_properties(validate_lander.cpp validate_acrobot.cpp
                                PROPERTIES UNITY_GROUP lander)
    set_source_files_properties(validate_reacher.cpp validate_swimmer.cpp
                                PROPERTIES UNITY_GROUP arms)
  endif()
  if(hympo_example_tests)
      if(HYMPO_BUILD_VALIDATE)
      add_test(NAME "experiment: hympo_validate runs, writes --out, ends with a JSON line"
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_validate> -DCONFIG=${data}/pendulum_tiny.json
                       -DOUT=${CMAKE_CURRENT_BINARY_DIR}/validate_out -DSUBDIR=cartpole-swingup
                       "-DFILES=curves.csv;config.json;result.json;results.md" "-DEXTRA=--experiments continuous --jobs 1 --protocol-episodes 1"
                       -P ${check})
      set(validate_sweep_args "--task cartpole-swingup --experiments continuous --seeds 5 --jobs 1 --eval-every 500 --periodic-eval-episodes 1 --eval-episodes 1 --protocol-episodes 1 --config ${data}/pendulum_tiny.json")
      # A sweep split by --checkpoint-every and --resume DIR prints the uninterrupted sweep's
      # results (1000-step cartpole episodes: the checkpoint at 1000 is an episode end).
      add_test(NAME "experiment: hympo_validate resumed from its checkpoints prints the uninterrupted results"
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_validate> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/validate_resume
                       -DSTEPS=2000 -DHALF=1000 -DSWEEP=1
                       "-DARGS=${validate_sweep_args}"
                       -P ${check_resume})
      # A full disk (RLIMIT_FSIZE) is an error naming the file; a failed checkpoint save keeps
      # the last good checkpoint. A hostile --out path is only a directory name (no shell).
      add_test(NAME "experiment: hympo_validate on a full disk fails naming the file, keeps the last checkpoint"
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_validate> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/validate_disk_full
                       -DSTEPS=2000 -DHALF=1000 -DSWEEP=1
                       "-DARGS=${validate_sweep_args}"
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_disk_full.cmake)
      add_test(NAME "experiment: hympo_validate takes an --out path with quotes and shell code as a plain name"
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_validate> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/validate_out_path
                       -DSUBDIR=cartpole-swingup "-DFILES=curves.csv;config.json;result.json;results.md"
                       "-DARGS=--task cartpole-swingup --experiments continuous --seeds 1 --jobs 1 --steps 600 --eval-every 300 --periodic-eval-episodes 1 --eval-episodes 1 --protocol-episodes 1 --config ${data}/pendulum_tiny.json"
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_out_path.cmake)
      # The protocol (protocol_return) after training, reproduced by --evaluate from the exported
      # policy, through a meta-action wrapper (act-or-repeat on the lunar lander).
      add_test(NAME "experiment: hympo_validate --evaluate reproduces the protocol from the policy file (lunar lander, act-or-repeat)"
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_validate>
                       "-DARGS=--task lunar-lander --steps 600 --eval-every 0 --eval-episodes 1 --protocol-episodes 2 --jobs 1 --config ${data}/pendulum_tiny.json"
                       -DVARIANT=repeat -DSEED=2 -DSUBDIR=lunar-lander -DWORK=${CMAKE_CURRENT_BINARY_DIR}/validate_evaluate
                       "-DEVAL_ARGS=--task lunar-lander --protocol-episodes 2"
                       "-DKEYS=protocol_return=protocol_return"
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_evaluate.cmake)
      # --record: the cartpole's protocol episodes (both), the same figures as without; the
      # lunar lander's terrain changes every episode, so its recording keeps the first only.
      add_test(NAME "experiment: hympo_validate --record in a training run records the protocol and changes no figure"
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_validate>
                       "-DARGS=--task cartpole-swingup --experiments discrete --seeds 1 --steps 600 --eval-every 0 --eval-episodes 1 --protocol-episodes 2 --jobs 1 --config ${data}/pendulum_tiny.json --out ${CMAKE_CURRENT_BINARY_DIR}/validate_record"
                       -DOUT=${CMAKE_CURRENT_BINARY_DIR}/validate_record.json -DEPISODES=2 -DCOMPARE=ON
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_train_record.cmake)
      add_test(NAME "experiment: hympo_validate --record on the lunar lander keeps the one episode of its terrain"
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_validate>
                       "-DARGS=--task lunar-lander --experiments hybrid --seeds 1 --steps 600 --eval-every 0 --eval-episodes 1 --protocol-episodes 3 --jobs 1 --config ${data}/pendulum_tiny.json --out ${CMAKE_CURRENT_BINARY_DIR}/validate_record_lander"
                       -DOUT=${CMAKE_CURRENT_BINARY_DIR}/validate_record_lander.json -DEPISODES=1
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_train_record.cmake)
      # The committed cartpole policy (docs/viewer.md): its recording through the viewer's format
      # tests, the same figures with and without --record.
      find_program(HYMPO_NODE node)
      add_test(NAME "experiment: hympo_validate --evaluate --record changes no figure and writes a cartpole recording the viewer reads"
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_validate>
                       -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/cartpole-swingup_discrete_50k_seed1.policy "-DARGS=--episodes 3"
                       -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cartpole_recording.json -DNODE=${HYMPO_NODE} "-DCATEGORICAL=choice 0"
                       -DVIEWER=${PROJECT_SOURCE_DIR}/viewer -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_recording.cmake)
      add_test(NAME "experiment: hympo_validate --evaluate --record changes no figure and writes a lander recording with its engine track"
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_validate>
                       -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/lunar-lander_hybrid_500k_seed1.policy "-DARGS=--episodes 3"
                       -DOUT=${CMAKE_CURRENT_BINARY_DIR}/lander_recording.json -DNODE=${HYMPO_NODE} -DCATEGORICAL=engine
                       -DCONTINUOUS=throttle -DVIEWER=${PROJECT_SOURCE_DIR}/viewer -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_recording.cmake)
      add_test(NAME "experiment: hympo_validate --resume of a bad file says why"
               COMMAND hympo_validate --task cartpole-swingup --experiments continuous --seeds 1 --steps 900
                       --resume ${data}/bad_key.json --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_bad)
      set_tests_properties("experiment: hympo_validate --resume of a bad file says why" PROPERTIES
                           PASS_REGULAR_EXPRESSION "not a hympo file")
      add_test(NAME "experiment: hympo_validate rejects an unknown variant before any run"
               COMMAND hympo_validate --task cartpole-swingup --experiments continuous,bins7 --seeds 1 --steps 900
                       --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_variant)
      set_tests_properties("experiment: hympo_validate rejects an unknown variant before any run" PROPERTIES
                           PASS_REGULAR_EXPRESSION "variant \"bins7\" does not apply to cartpole-swingup")
    endif()
  endif()
else()
  message(STATUS "hympo: Box2D not found (Debian: libbox2d-dev); hympo_validate skipped")
endif()

# ODE robot tasks (Debian: libode-dev, found by cmake/hympo_engines.cmake; hympo::tasks_ode).
if(ODE_FOUND)
  foreach(p furuta arm_lift peg_in_hole)
    hympo_example(hympo_${p} SWEEP ${p}.cpp)
    target_link_libraries(hympo_${p} PRIVATE hympo::tasks_ode)
  endforeach()
  if(hympo_example_tests)
    foreach(p arm_lift peg_in_hole furuta)
      set(extra_arm_lift "--experiments both --jobs 1 --robot flange")
      set(extra_peg_in_hole "--experiments hybrid --jobs 1")
      set(extra_furuta "--task furuta-shaped --experiments repeat --jobs 1 --protocol-episodes 1")
      set(sub_arm_lift arm-lift)
      set(sub_peg_in_hole peg-in-hole-sawyer)
      set(sub_furuta furuta-shaped)
      add_test(NAME "experiment: hympo_${p} runs, writes --out, ends with a JSON line"
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_${p}> -DCONFIG=${data}/pendulum_tiny.json
                       -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${p}_out -DSUBDIR=${sub_${p}}
                       "-DFILES=curves.csv;config.json;result.json;results.md" "-DEXTRA=${extra_${p}}" -P ${check})
    endforeach()
    # --evaluate FILE reproduces the evaluation protocol from the policy file a run exported.
    set(eval_run_args "--steps 600 --eval-every 0 --eval-episodes 1 --jobs 1 --config ${data}/pendulum_tiny.json")
    add_test(NAME "experiment: hympo_peg_in_hole --evaluate reproduces the 100-episode protocol from the policy file"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_peg_in_hole> "-DARGS=${eval_run_args} --robot flange"
                     -DVARIANT=hybrid_stiff -DSEED=2 -DSUBDIR=peg-in-hole -DWORK=${CMAKE_CURRENT_BINARY_DIR}/peg_evaluate
                     "-DEVAL_ARGS=--robot flange"
                     "-DKEYS=successes=successes;early_terminations=early_terminations;mean_return_200=eval_return;steps_to_insert=steps_to_insert"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_evaluate.cmake)
    add_test(NAME "experiment: hympo_arm_lift --evaluate reproduces the lift protocol from the policy file"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_arm_lift> "-DARGS=${eval_run_args} --protocol-episodes 5 --robot flange"
                     -DVARIANT=both -DSEED=2 -DSUBDIR=arm-lift -DWORK=${CMAKE_CURRENT_BINARY_DIR}/lift_evaluate
                     "-DEVAL_ARGS=--protocol-episodes 5 --robot flange"
                     "-DKEYS=successes=successes;height_only_successes=height_only_successes;force_limit_terminations=force_limit_terminations;mean_return_protocol=eval_return"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_evaluate.cmake)
    # The Furuta's protocol (protocol_return) after training, reproduced from the policy file;
    # --record in training: the protocol's episodes (both), the same figures as without.
    add_test(NAME "experiment: hympo_furuta --evaluate reproduces the protocol from the policy file"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_furuta>
                     "-DARGS=${eval_run_args} --task furuta-sparse-back --protocol-episodes 2"
                     -DVARIANT=continuous -DSEED=3 -DSUBDIR=furuta-sparse-back -DWORK=${CMAKE_CURRENT_BINARY_DIR}/furuta_evaluate
                     "-DEVAL_ARGS=--task furuta-sparse-back --protocol-episodes 2"
                     "-DKEYS=protocol_return=protocol_return"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_evaluate.cmake)
    add_test(NAME "experiment: hympo_furuta --record in a training run records the protocol and changes no figure"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_furuta>
                     "-DARGS=${eval_run_args} --task furuta-shaped --experiments repeat --seeds 1 --protocol-episodes 2 --out ${CMAKE_CURRENT_BINARY_DIR}/furuta_record"
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/furuta_record.json -DEPISODES=2 -DCOMPARE=ON
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_train_record.cmake)
    # The committed Furuta policy (docs/viewer.md): its recording through the viewer's format tests.
    find_program(HYMPO_NODE node)
    add_test(NAME "experiment: hympo_furuta --evaluate --record changes no figure and writes a Furuta recording the viewer reads"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_furuta>
                     -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/furuta-shaped_repeat_40k_seed1.policy "-DARGS=--episodes 2"
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/furuta_recording.json -DNODE=${HYMPO_NODE} -DCATEGORICAL=repeat
                     "-DCONTINUOUS=speed set-point" -DVIEWER=${PROJECT_SOURCE_DIR}/viewer
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_recording.cmake)
    # --record on the lift: the same figures, and a recording with the gripper's track that the
    # viewer's format tests read.
    find_program(HYMPO_NODE node)
    add_test(NAME "experiment: hympo_arm_lift --evaluate --record changes no figure and writes a recording with the gripper track"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_arm_lift>
                     -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/lift_discrete_150k_seed1.policy
                     "-DARGS=--robot flange --experiments discrete --seed 1 --episodes 4"
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/lift_recording.json -DNODE=${HYMPO_NODE} -DCATEGORICAL=gripper
                     "-DCONTINUOUS=vx,vy,vz,yaw rate" -DVIEWER=${PROJECT_SOURCE_DIR}/viewer
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_recording.cmake)
    add_test(NAME "experiment: hympo_arm_lift --task arm-lift-sawyer (the articulated arm) --evaluate reproduces the protocol"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_arm_lift>
                     "-DARGS=--task arm-lift-sawyer ${eval_run_args} --protocol-episodes 3"
                     -DVARIANT=discrete -DSEED=2 -DSUBDIR=arm-lift-sawyer -DWORK=${CMAKE_CURRENT_BINARY_DIR}/lift_sawyer_evaluate
                     "-DEVAL_ARGS=--task arm-lift-sawyer --protocol-episodes 3"
                     "-DKEYS=successes=successes;height_only_successes=height_only_successes;force_limit_terminations=force_limit_terminations;mean_return_protocol=eval_return"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_evaluate.cmake)
    add_test(NAME "experiment: hympo_peg_in_hole --robot arm (the articulated arm) --evaluate reproduces the protocol"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_peg_in_hole>
                     "-DARGS=--robot arm ${eval_run_args} --protocol-episodes 3"
                     -DVARIANT=hybrid -DSEED=2 -DSUBDIR=peg-in-hole-sawyer -DWORK=${CMAKE_CURRENT_BINARY_DIR}/peg_sawyer_evaluate
                     "-DEVAL_ARGS=--robot arm --protocol-episodes 3"
                     "-DKEYS=successes=successes;early_terminations=early_terminations;mean_return_200=eval_return"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_evaluate.cmake)
    # --robot and a task named for the other robot contradict each other: a clear error.
    add_test(NAME "experiment: hympo_peg_in_hole --task peg-in-hole-sawyer --robot flange is refused, naming both"
             COMMAND hympo_peg_in_hole --task peg-in-hole-sawyer --robot flange --steps 10)
    set_tests_properties("experiment: hympo_peg_in_hole --task peg-in-hole-sawyer --robot flange is refused, naming both"
                         PROPERTIES PASS_REGULAR_EXPRESSION "peg-in-hole-sawyer is the task on the arm; --robot flange")
    # --record: the same figures, and a recording the viewer's format tests read (node, when found).
    find_program(HYMPO_NODE node)
    add_test(NAME "experiment: hympo_peg_in_hole --evaluate --record changes no figure and writes a recording the viewer reads"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_peg_in_hole>
                     -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/peg_sawyer_hybrid_seed2.policy
                     "-DARGS=--task peg-in-hole-sawyer --experiments hybrid --seed 2 --episodes 12"
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/peg_recording.json -DNODE=${HYMPO_NODE}
                     -DCATEGORICAL=mode -DCONTINUOUS=vx,vy,vz
                     -DVIEWER=${PROJECT_SOURCE_DIR}/viewer
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_recording.cmake)
    set_tests_properties("experiment: hympo_peg_in_hole --evaluate --record changes no figure and writes a recording the viewer reads"
                         PROPERTIES FIXTURES_SETUP peg_recording)
    # The viewer in headless chromium on that recording (viewer/test/browser.test.mjs; skipped
    # without chromium or `npm ci` unless HYMPO_REQUIRE_BROWSER is set, as scripts/test does).
    if(HYMPO_NODE)
      add_test(NAME "viewer: headless chromium draws the recorded peg insertion, plays it and shows its mode switch, no console error"
               COMMAND ${HYMPO_NODE} --test ${PROJECT_SOURCE_DIR}/viewer/test/browser.test.mjs)
      set_tests_properties("viewer: headless chromium draws the recorded peg insertion, plays it and shows its mode switch, no console error"
                           PROPERTIES FIXTURES_REQUIRED peg_recording TIMEOUT 180
                           ENVIRONMENT "HYMPO_RECORDING=${CMAKE_CURRENT_BINARY_DIR}/peg_recording.json")
    endif()
    # The committed hybrid peg-in-hole policy shows the successes docs/results-robotics.md reports.
    add_test(NAME "experiment: the committed hybrid peg-in-hole policy (seed 1) inserts in 100 of 100 protocol episodes"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_peg_in_hole>
                     -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/peg_hybrid_seed1.policy
                     "-DARGS=--robot flange --experiments hybrid --seed 1" "-DEXPECT=successes=100;early_terminations=0"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_committed_policy.cmake)
    # Under a real insertion's conditions (docs/results-robotics.md): calibration error, force noise.
    add_test(NAME "experiment: the committed hybrid policy of the noisy Sawyer peg task (seed 1) inserts in 99 of 100 protocol episodes"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_peg_in_hole>
                     -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/peg-in-hole-noisy-sawyer_hybrid_seed1.policy
                     "-DARGS=--task peg-in-hole-noisy-sawyer --experiments hybrid --seed 1" "-DEXPECT=successes=99;early_terminations=0"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_committed_policy.cmake)
    add_test(NAME "experiment: the committed hybrid peg-in-hole policy on the Sawyer arm (seed 2) inserts in 100 of 100 protocol episodes"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_peg_in_hole>
                     -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/peg_sawyer_hybrid_seed2.policy
                     "-DARGS=--task peg-in-hole-sawyer --experiments hybrid --seed 2"
                     "-DEXPECT=successes=100;early_terminations=0"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_committed_policy.cmake)
    add_test(NAME "experiment: the committed discrete-gripper lift policy (seed 2, 300k steps) holds the cube lifted in 58 of 100 protocol episodes (81 by height alone)"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_arm_lift>
                     -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/lift_discrete_seed2.policy
                     "-DARGS=--robot flange --experiments discrete --seed 2" "-DEXPECT=successes=58;height_only_successes=81;force_limit_terminations=10"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_committed_policy.cmake)
    # 60k env steps (27 s at -O1): start it first, so that it does not end the ctest run alone.
    set_tests_properties(
      "experiment: the committed discrete-gripper lift policy (seed 2, 300k steps) holds the cube lifted in 58 of 100 protocol episodes (81 by height alone)"
      PROPERTIES COST 900)
    # 20k env steps on the arm (about 20 s at -O1).
    set_tests_properties(
      "experiment: the committed hybrid peg-in-hole policy on the Sawyer arm (seed 2) inserts in 100 of 100 protocol episodes"
      PROPERTIES COST 600)
  endif()
else()
  message(STATUS "hympo: ODE not found (Debian: libode-dev); the Furuta, arm-lift and peg-in-hole examples skipped")
endif()

# The parameterised-action benchmarks (plain C++ kinematics): hympo_pamdp and the models' tests.
hympo_example(hympo_pamdp SWEEP pamdp.cpp pamdp_goal.cpp pamdp_hard_goal.cpp pamdp_moving.cpp pamdp_hard_move_4.cpp pamdp_hard_move_6.cpp pamdp_hard_move_8.cpp
              pamdp_hard_move_10.cpp)
target_link_libraries(hympo_pamdp PRIVATE hympo::tasks_pamdp)
# The yardstick for Goal's learned agents: what a search over the simulator scores (no agent).
add_executable(hympo_goal_search goal_search.cpp)
target_link_libraries(hympo_goal_search PRIVATE hympo::tasks_pamdp CLI11::CLI11 nlohmann_json::nlohmann_json)
hympo_target_defaults(hympo_goal_search NATIVE)
if(hympo_example_tests)
  foreach(v argmax bins5)  # (hybrid: the --evaluate test below)
    add_test(NAME "experiment: hympo_pamdp --experiments ${v} runs, writes the sweep files, ends with a JSON line"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp> -DCONFIG=${data}/pendulum_tiny.json
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/pamdp_${v}_out -DSUBDIR=platform
                     "-DFILES=curves.csv;config.json;result.json;results.md" "-DEXTRA=--experiments ${v} --jobs 1" -P ${check})
  endforeach()
  add_test(NAME "experiment: hympo_goal_search --depth 1 scores and ends with a JSON line"
           COMMAND hympo_goal_search --depth 1 --episodes 20)
  set_tests_properties("experiment: hympo_goal_search --depth 1 scores and ends with a JSON line" PROPERTIES
                       PASS_REGULAR_EXPRESSION "\\{\"depth\":1,\"episodes\":20,\"goal_probability\":0\\.[1-9][^\n]*\\}\n*$")
  # docs/results-pamdp.md, "What the agent found": the committed 300k policy of seed 2 on its
  # own protocol's 100 starts scores 25 of the 30 in [-10, 0] and 0.34 in all.
  add_test(NAME "experiment: hympo_goal_search --policy reports where the committed Goal policy scores"
           COMMAND hympo_goal_search --policy ${PROJECT_SOURCE_DIR}/docs/results/policies/goal_hybrid_300k_seed2.policy
                   --episodes 100 --seed 15939)
  set_tests_properties("experiment: hympo_goal_search --policy reports where the committed Goal policy scores"
                       PROPERTIES PASS_REGULAR_EXPRESSION
                       "\"-10 to 0\":\\{\"episodes\":30,\"scored\":25\\}[^\n]*\"goal_probability\":0\\.34,")
  # CLI11 reads "-1" into a uint64 as 2^64 - 1 unless told otherwise (issue 35).
  add_test(NAME "experiment: hympo_pamdp refuses a negative --seed" COMMAND hympo_pamdp --seed -1 --steps 10)
  add_test(NAME "experiment: hympo_goal_search refuses a negative --seed" COMMAND hympo_goal_search --seed -5)
  set_tests_properties("experiment: hympo_pamdp refuses a negative --seed" PROPERTIES PASS_REGULAR_EXPRESSION
                       "--seed: a seed is a non-negative integer \\(0 to 2\\^64 - 1\\), not \"-1\"")
  set_tests_properties("experiment: hympo_goal_search refuses a negative --seed" PROPERTIES PASS_REGULAR_EXPRESSION
                       "--seed: a seed is a non-negative integer \\(0 to 2\\^64 - 1\\), not \"-5\"")
  # A policy file names the environment it was trained on; --evaluate on another task of the
  # same shape says so (the committed goal-kick-xy policy was trained when the task was "goal").
  add_test(NAME "experiment: hympo_pamdp --evaluate names the task a policy was trained on when it is another"
           COMMAND hympo_pamdp --evaluate ${PROJECT_SOURCE_DIR}/docs/results/policies/goal-kick-xy_hybrid_seed1.policy
                   --episodes 1)
  set_tests_properties("experiment: hympo_pamdp --evaluate names the task a policy was trained on when it is another"
                       PROPERTIES PASS_REGULAR_EXPRESSION "the policy was trained on \"goal\", this task is \"goal-kick-xy\"")
  add_test(NAME "experiment: hympo_pamdp rejects a seed given twice before any run"
           COMMAND hympo_pamdp --task platform --experiments hybrid --seeds 1,2,1 --steps 600
                   --out ${CMAKE_CURRENT_BINARY_DIR}/pamdp_seed_twice)
  set_tests_properties("experiment: hympo_pamdp rejects a seed given twice before any run" PROPERTIES
                       PASS_REGULAR_EXPRESSION "--seeds: seed 1 is given twice")
  # The newer benchmarks' three agent stacks each run (Hard Goal; Sliding, which shares
  # Moving's stacks; Hard Move at its largest n).
  foreach(t hard-goal sliding hard-move-10)
    foreach(v hybrid argmax bins5)
      add_test(NAME "experiment: hympo_pamdp --task ${t} --experiments ${v} runs, ends with a JSON line"
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp> -DCONFIG=${data}/pendulum_tiny.json
                       -DOUT=${CMAKE_CURRENT_BINARY_DIR}/pamdp_${t}_${v}_out -DSUBDIR=${t}
                       "-DFILES=curves.csv;config.json;result.json;results.md"
                       "-DEXTRA=--task ${t} --experiments ${v} --jobs 1" -P ${check})
    endforeach()
  endforeach()
  # docs/results-pamdp.md: the committed hybrid Platform policy (seed 1, 300k steps) reaches the
  # end in all 100 protocol episodes; given only the file, the task, variant and seed come from
  # its name.
  add_test(NAME "experiment: the committed hybrid Platform policy (seed 1) reaches the goal in 100 of 100 protocol episodes"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp>
                   -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/platform_hybrid_seed1.policy
                   "-DARGS=--episodes 100" "-DEXPECT=goal_rate=1;success_rate=1;episodes=100"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_committed_policy.cmake)
  # docs/results-pamdp.md: the committed argmax Platform policy of seed 4 at 200k steps reaches
  # the end in all 100 protocol episodes; task, variant and seed come from a name with a run
  # label after the variant (platform_argmax_200k_seed4: "argmax_200k" was not a variant).
  add_test(NAME "experiment: the committed argmax Platform policy (seed 4, 200k) reaches the goal in 100 of 100, named by its file alone"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp>
                   -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/platform_argmax_200k_seed4.policy
                   "-DARGS=--episodes 100" "-DEXPECT=goal_rate=1;success_rate=1;episodes=100"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_committed_policy.cmake)
  add_test(NAME "experiment: hympo_pamdp --evaluate reproduces the Platform protocol from the policy file"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp>
                   "-DARGS=--steps 600 --eval-every 0 --eval-episodes 1 --jobs 1 --config ${data}/pendulum_tiny.json"
                   -DVARIANT=hybrid -DSEED=2 -DSUBDIR=platform -DWORK=${CMAKE_CURRENT_BINARY_DIR}/pamdp_evaluate
                   "-DKEYS=protocol_return=eval_return;goal_rate=goal_rate" -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_evaluate.cmake)
  # docs/results-pamdp.md: the committed hybrid goal-kick-xy policy (our variant, seed 1, 100k
  # steps) scores in all 100 protocol episodes.
  add_test(NAME "experiment: the committed hybrid goal-kick-xy policy (seed 1) scores in 100 of 100 protocol episodes"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp>
                   -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/goal-kick-xy_hybrid_seed1.policy
                   "-DARGS=--task goal-kick-xy --experiments hybrid --seed 1 --episodes 100"
                   "-DEXPECT=goal_probability=1;episodes=100" -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_committed_policy.cmake)
  # --record: the same figures, and a planar recording (the committed hybrid Goal policy of
  # seed 2 at 300k) that the viewer's format tests read and headless chromium draws.
  find_program(HYMPO_NODE node)
  add_test(NAME "experiment: hympo_pamdp --evaluate --record changes no figure and writes a Goal recording the viewer reads"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp>
                   -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/goal_hybrid_300k_seed2.policy "-DARGS=--episodes 100"
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/goal_recording.json -DNODE=${HYMPO_NODE} -DCATEGORICAL=action
                   "-DCONTINUOUS=kick-to x,kick-to y,shoot-left y,shoot-right y"
                   -DVIEWER=${PROJECT_SOURCE_DIR}/viewer -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_recording.cmake)
  add_test(NAME "experiment: hympo_pamdp --evaluate --record changes no figure and writes a Moving recording the viewer reads"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp>
                   -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/moving_hybrid_300k_seed1.policy "-DARGS=--episodes 20"
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/moving_recording.json -DNODE=${HYMPO_NODE} -DCATEGORICAL=action
                   "-DCONTINUOUS=accelerate a,turn r"
                   -DVIEWER=${PROJECT_SOURCE_DIR}/viewer -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_recording.cmake)
  set_tests_properties("experiment: hympo_pamdp --evaluate --record changes no figure and writes a Goal recording the viewer reads"
                       PROPERTIES FIXTURES_SETUP goal_recording)
  if(HYMPO_NODE)
    add_test(NAME "viewer: headless chromium draws a recorded Goal episode in 2-D, plays it and shows its action track, no console error"
             COMMAND ${HYMPO_NODE} --test ${PROJECT_SOURCE_DIR}/viewer/test/browser_planar.test.mjs)
    set_tests_properties("viewer: headless chromium draws a recorded Goal episode in 2-D, plays it and shows its action track, no console error"
                         PROPERTIES FIXTURES_REQUIRED goal_recording TIMEOUT 180
                         ENVIRONMENT "HYMPO_PLANAR_RECORDING=${CMAKE_CURRENT_BINARY_DIR}/goal_recording.json")
  endif()
  # The learning-curves tab: its parsing and statistics in node, the tab in headless chromium.
  if(HYMPO_NODE)
    add_test(NAME "viewer: the learning curves' grouping, mean and spread against hand-computed values (node)"
             COMMAND ${HYMPO_NODE} --test ${PROJECT_SOURCE_DIR}/viewer/test/curves.test.mjs)
    add_test(NAME "viewer: headless chromium plots the learning-curves tab, seeds grouped with their mean, no console error"
             COMMAND ${HYMPO_NODE} --test ${PROJECT_SOURCE_DIR}/viewer/test/browser_curves.test.mjs)
    set_tests_properties("viewer: headless chromium plots the learning-curves tab, seeds grouped with their mean, no console error"
                         PROPERTIES TIMEOUT 180)
  endif()
  # --record in training: the final protocol's first episodes (here all 3) as a recording.
  add_test(NAME "experiment: hympo_pamdp --record in a training run records its final evaluation protocol"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp>
                   "-DARGS=--task platform --experiments hybrid --seed 1 --steps 600 --eval-every 0 --episodes 3 --config ${data}/pendulum_tiny.json --out ${CMAKE_CURRENT_BINARY_DIR}/pamdp_train_record"
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/pamdp_train_record.json -DEPISODES=3
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_train_record.cmake)
  # Hard Move records too: a track per actuator (the policy switches them within an episode).
  if(HYMPO_NODE)
    add_test(NAME "experiment: hympo_pamdp --evaluate --record changes no figure and writes a Hard Move recording, a track per actuator"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp>
                     -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/hard-move-8_hybrid_seed1.policy "-DARGS=--episodes 20"
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/hard_move_recording.json -DNODE=${HYMPO_NODE}
                     "-DCATEGORICAL=actuator 0,actuator 1,actuator 2,actuator 3,actuator 4,actuator 5,actuator 6,actuator 7"
                     -DCONTINUOUS=push -DVIEWER=${PROJECT_SOURCE_DIR}/viewer -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_recording.cmake)
  endif()
  # docs/results-pamdp.md: the committed hybrid policy of the benchmark's Goal (seed 2, 100k
  # steps) scores in 23 of 100 protocol episodes; task, variant and seed come from the name.
  add_test(NAME "experiment: the committed hybrid Goal policy (the benchmark's rule, seed 2) scores in 23 of 100 protocol episodes"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp>
                   -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/goal_hybrid_seed2.policy
                   "-DARGS=--episodes 100" "-DEXPECT=goal_probability=0.23;episodes=100;seed=2"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_committed_policy.cmake)
  # ... and the 300k-step run of seed 2 scores in 34 of 100 (--experiments: the name carries the budget).
  add_test(NAME "experiment: the committed 300k-step hybrid Goal policy (the benchmark's rule, seed 2) scores in 34 of 100 protocol episodes"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp>
                   -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/goal_hybrid_300k_seed2.policy
                   "-DARGS=--experiments hybrid --episodes 100" "-DEXPECT=goal_probability=0.34;episodes=100;seed=2"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_committed_policy.cmake)
  # ... and with uniform exploration (e = 0.1) seed 2 scores in 54 of 100, from the file's name alone.
  add_test(NAME "experiment: the committed Goal policy trained with uniform exploration (seed 2, 300k) scores in 54 of 100"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp>
                   -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/goal_hybrid_explore010_300k_seed2.policy
                   "-DARGS=--episodes 100" "-DEXPECT=goal_probability=0.54;episodes=100;seed=2"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_committed_policy.cmake)
  # docs/results-pamdp.md: Hard Move(n), seed 1 of each n's five committed hybrid policies (50k
  # steps); task, variant and seed come from the name.
  foreach(pair "4=0.97" "6=0.98" "8=1" "10=0.99")
    string(REPLACE "=" ";" nv "${pair}")
    list(GET nv 0 n)
    list(GET nv 1 rate)
    add_test(NAME "experiment: the committed hybrid Hard Move(${n}) policy (seed 1) reaches the target in ${rate} of 100 protocol episodes"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp>
                     -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/hard-move-${n}_hybrid_seed1.policy
                     "-DARGS=--episodes 100" "-DEXPECT=success_rate=${rate};episodes=100;seed=1"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_committed_policy.cmake)
  endforeach()
  add_test(NAME "experiment: hympo_pamdp --task goal --evaluate reproduces the Goal protocol (goal_probability) from the policy file"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pamdp>
                   "-DARGS=--task goal --steps 600 --eval-every 0 --eval-episodes 1 --jobs 1 --config ${data}/pendulum_tiny.json"
                   "-DEVAL_ARGS=--task goal" -DVARIANT=hybrid -DSEED=2 -DSUBDIR=goal
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/pamdp_goal_evaluate
                   "-DKEYS=protocol_return=eval_return;goal_probability=goal_probability"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_evaluate.cmake)
endif()

# Distributed training over MPI (docs/distributed.md): a learner rank and actor ranks.
if(HYMPO_MPI_FOUND)
  hympo_example(hympo_mpi_train mpi_train.cpp)
  target_link_libraries(hympo_mpi_train PRIVATE hympo::dist hympo::tasks_classic)
  if(ODE_FOUND)  # --task peg-in-hole
    target_link_libraries(hympo_mpi_train PRIVATE hympo::tasks_ode)
    target_compile_definitions(hympo_mpi_train PRIVATE HYMPO_EXAMPLE_ODE)
    target_compile_options(hympo_mpi_train PRIVATE -ffp-contract=off)
  endif()
  if(hympo_example_tests AND HYMPO_MPIEXEC)
    set(mpi_args "--seed 3 --eval-every 300 --periodic-eval-episodes 1 --eval-episodes 3 --config ${data}/pendulum_tiny.json")
    add_test(NAME "mpi: 1 learner and 2 actors train, write --out, --evaluate reproduces the result"
             COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${HYMPO_MPIEXEC} -DNP=3 -DEXE=$<TARGET_FILE:hympo_mpi_train>
                     "-DARGS=${mpi_args}" -DSTEPS=1200 -DMIN_DROPPED=0 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi_out
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_mpi.cmake)
    add_test(NAME "mpi: corrupt chunks are counted and dropped, the run goes on"
             COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${HYMPO_MPIEXEC} -DNP=3 -DEXE=$<TARGET_FILE:hympo_mpi_train>
                     "-DARGS=${mpi_args} --corrupt-every 20" -DSTEPS=2400 -DMIN_DROPPED=1
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi_corrupt -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_mpi.cmake)
    add_test(NAME "mpi: 2 learner replicas and 2 actors train, the replicas end bit-identical"
             COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${HYMPO_MPIEXEC} -DNP=4 -DEXE=$<TARGET_FILE:hympo_mpi_train>
                     "-DARGS=${mpi_args} --learners 2" -DSTEPS=1200 -DMIN_DROPPED=0 -DACTORS=2
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi_learners -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_mpi.cmake)
    add_test(NAME "mpi: a killed actor rank ends the job naming it, --resume finishes the run"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_mpi_kill.sh ${HYMPO_MPIEXEC} $<TARGET_FILE:hympo_mpi_train>
                     ${data}/pendulum_tiny.json ${CMAKE_CURRENT_BINARY_DIR}/mpi_kill ${data}/pendulum_tiny_batch24.json)
    # docs/distributed.md's learning table: the committed seed-1 policy reproduces its
    # eval_return (-142.99346257798143 at -O2; matched to 0.01: other optimisation levels may
    # round differently).
    # --record with --evaluate: the protocol's first 5 episodes, the same figures as without.
    find_program(HYMPO_NODE node)
    add_test(NAME "mpi: hympo_mpi_train --evaluate --record changes no figure and writes a pendulum recording the viewer reads"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_mpi_train>
                     -DFILE=${PROJECT_SOURCE_DIR}/docs/results/policies/mpi_pendulum_seed1.policy "-DARGS=--eval-episodes 6"
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi_pendulum_recording.json -DNODE=${HYMPO_NODE}
                     "-DCATEGORICAL=torque range" "-DCONTINUOUS=torque command" -DVIEWER=${PROJECT_SOURCE_DIR}/viewer
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_recording.cmake)
    add_test(NAME "mpi: the committed 4-rank pendulum policy (seed 1) reproduces its eval_return"
             COMMAND hympo_mpi_train --evaluate ${PROJECT_SOURCE_DIR}/docs/results/policies/mpi_pendulum_seed1.policy
                     --seed 1 --eval-episodes 50)
    set_tests_properties("mpi: the committed 4-rank pendulum policy (seed 1) reproduces its eval_return" PROPERTIES
                         PASS_REGULAR_EXPRESSION "\"eval_return\":-142\\.99")
    # Actors whose environment takes 3 s a step: the learner hears nothing, says so naming
    # the rank after 1 s, and gives up after 2 s (the job ends through MPI_Abort).
    add_test(NAME "mpi: a learner that hears nothing says so, naming the actor, and gives up at its timeout"
             COMMAND ${CMAKE_COMMAND} -E env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
                     ${HYMPO_MPIEXEC} --oversubscribe -np 2 $<TARGET_FILE:hympo_mpi_train> --task pendulum-slow
                     --step-us 3000000 --steps 100 --eval-every 0 --config ${data}/pendulum_tiny.json
                     --silence-warning 1 --silence-timeout 2)
    set_tests_properties("mpi: a learner that hears nothing says so, naming the actor, and gives up at its timeout"
                         PROPERTIES PASS_REGULAR_EXPRESSION
                         "received nothing for [0-9]+ s; waiting for actor ranks 1.*rank 0: hympo::dist: the learner received nothing")
    if(ODE_FOUND)
      add_test(NAME "mpi: peg-in-hole (ODE) trains on 2 actor ranks, --evaluate reproduces its protocol"
               COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${HYMPO_MPIEXEC} -DNP=3 -DEXE=$<TARGET_FILE:hympo_mpi_train>
                       "-DARGS=--task peg-in-hole ${mpi_args}" -DSTEPS=1000 -DMIN_DROPPED=0
                       -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi_peg -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_mpi.cmake)
      set_tests_properties("mpi: peg-in-hole (ODE) trains on 2 actor ranks, --evaluate reproduces its protocol"
                           PROPERTIES RESOURCE_LOCK mpi LABELS mpi)
    endif()
    # Replicas each with their own observation statistics are refused (they ran, silently
    # normalising each batch with another replica's statistics).
    add_test(NAME "mpi: 2 learner replicas with normalize_observations are refused, naming both"
             COMMAND ${CMAKE_COMMAND} -E env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
                     ${HYMPO_MPIEXEC} --oversubscribe -np 3 $<TARGET_FILE:hympo_mpi_train> --learners 2 --steps 200
                     --eval-every 0 --config ${data}/pendulum_tiny_normalized.json)
    set_tests_properties("mpi: 2 learner replicas with normalize_observations are refused, naming both" PROPERTIES
                         PASS_REGULAR_EXPRESSION "learners = 2 with AgentConfig.normalize_observations")
    add_test(NAME "mpi: hympo_mpi_train refuses to run as one rank"
             COMMAND ${CMAKE_COMMAND} -E env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
                     ${HYMPO_MPIEXEC} --oversubscribe -np 1 $<TARGET_FILE:hympo_mpi_train> --steps 10)
    set_tests_properties("mpi: hympo_mpi_train refuses to run as one rank" PROPERTIES
                         PASS_REGULAR_EXPRESSION "needs at least 2 ranks")
    # mpirun starts its ranks on every core: one MPI test at a time.
    set_tests_properties("mpi: 1 learner and 2 actors train, write --out, --evaluate reproduces the result"
                         "mpi: corrupt chunks are counted and dropped, the run goes on"
                         "mpi: 2 learner replicas and 2 actors train, the replicas end bit-identical"
                         "mpi: a killed actor rank ends the job naming it, --resume finishes the run"
                         "mpi: a learner that hears nothing says so, naming the actor, and gives up at its timeout"
                         "mpi: hympo_mpi_train refuses to run as one rank"
                         "mpi: 2 learner replicas with normalize_observations are refused, naming both"
                         PROPERTIES RESOURCE_LOCK mpi LABELS mpi)
  endif()
endif()

# Environment throughput of every model (needs both engines).
if(box2d_FOUND AND ODE_FOUND)
  hympo_example(hympo_env_bench env_bench.cpp)
  target_link_libraries(hympo_env_bench PRIVATE hympo::tasks_box2d hympo::tasks_ode hympo::tasks_classic)
  if(hympo_example_tests)
    add_test(NAME "experiment: hympo_env_bench measures every model" COMMAND hympo_env_bench --seconds 0.05)
    set_tests_properties("experiment: hympo_env_bench measures every model" PROPERTIES
                         PASS_REGULAR_EXPRESSION "\"peg-in-hole\":[0-9]")
  endif()
endif()

if(hympo_example_tests)
  # The example conventions, checked by ctest: --config overrides, --out files, last stdout line
  # is one JSON object with the required keys; a typo in a config file is an error naming it.
  add_test(NAME "experiment: hympo_pendulum runs, writes --out, ends with a JSON line"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pendulum> -DCONFIG=${data}/pendulum_tiny.json
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/pendulum_out -P ${check})
  # --record: 5 episodes of the trained policy for the viewer, and the run's figures unchanged.
  add_test(NAME "experiment: hympo_pendulum --record writes 5 recorded episodes and changes no figure"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pendulum>
                   "-DARGS=--seed 3 --steps 600 --eval-every 0 --eval-episodes 2 --config ${data}/pendulum_tiny.json"
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/pendulum_recording.json -DEPISODES=5 -DCOMPARE=1
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_train_record.cmake)
  add_test(NAME "experiment: hympo_pendulum --evaluate reproduces protocol_return from the exported file and its name"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pendulum> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/pendulum_evaluate
                   "-DARGS=--steps 600 --eval-every 0 --eval-episodes 2 --config ${data}/pendulum_tiny.json"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_pendulum_evaluate.cmake)
  add_test(NAME "experiment: hympo_pendulum --record with --act-or-repeat is refused, naming what records"
           COMMAND hympo_pendulum --act-or-repeat --steps 10 --record ${CMAKE_CURRENT_BINARY_DIR}/never.json)
  set_tests_properties("experiment: hympo_pendulum --record with --act-or-repeat is refused, naming what records"
                       PROPERTIES PASS_REGULAR_EXPRESSION "--record records --mode gears or --mode continuous")
  set(pendulum_split_args "--seed 7 --eval-every 200 --periodic-eval-episodes 1 --eval-episodes 2 --config ${data}/pendulum_tiny.json")
  # Exact resume of the run: --steps 800 against --steps 400 --checkpoint-every 400 followed
  # by --resume to 800 (200-step episodes): the same JSON result and curve rows.
  add_test(NAME "experiment: hympo_pendulum resumed from its checkpoint prints the uninterrupted result"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pendulum> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/pendulum_resume
                   -DSTEPS=800 -DHALF=400
                   "-DARGS=${pendulum_split_args}"
                   -P ${check_resume})
  # The learner's thread pool changes nothing: 1 and 2 threads print the same result, bit for
  # bit (the default small() networks: every split of the step has several tasks).
  add_test(NAME "experiment: hympo_pendulum prints the same result at 1 and 2 learner threads"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pendulum>
                   "-DARGS=--seed 3 --steps 2000 --eval-every 1000 --periodic-eval-episodes 1 --eval-episodes 2"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_threads.cmake)
  add_test(NAME "experiment: hympo_pendulum on a full disk fails naming the file, keeps the last checkpoint"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_pendulum> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/pendulum_disk_full
                   -DSTEPS=800 -DHALF=400
                   "-DARGS=${pendulum_split_args}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_disk_full.cmake)
  add_test(NAME "experiment: hympo_pendulum --resume of a bad file says why"
           COMMAND hympo_pendulum --resume ${data}/bad_key.json --steps 10)
  set_tests_properties("experiment: hympo_pendulum --resume of a bad file says why" PROPERTIES
                       PASS_REGULAR_EXPRESSION "not a hympo file")
  add_test(NAME "experiment: hympo_pendulum names the unknown config key"
           COMMAND hympo_pendulum --steps 10 --config ${data}/bad_key.json)
  set_tests_properties("experiment: hympo_pendulum names the unknown config key" PROPERTIES
                       PASS_REGULAR_EXPRESSION "config key \"batch_sise\" is not an AgentConfig or TrainOptions field")
  # A dotted key ("mpo.action_samples") is the nested one: it is applied (here, validated),
  # never silently ignored; the same field given both ways is an error.
  add_test(NAME "experiment: hympo_pendulum applies a dotted config key"
           COMMAND hympo_pendulum --steps 10 --config ${data}/dotted_key.json)
  set_tests_properties("experiment: hympo_pendulum applies a dotted config key" PROPERTIES
                       PASS_REGULAR_EXPRESSION "AgentConfig.mpo.action_samples = 0")
  add_test(NAME "experiment: hympo_pendulum rejects a config key given twice"
           COMMAND hympo_pendulum --steps 10 --config ${data}/twice_key.json)
  set_tests_properties("experiment: hympo_pendulum rejects a config key given twice" PROPERTIES
                       PASS_REGULAR_EXPRESSION "config key \"mpo.epsilon\": is given twice")
  # The parser keeps the last of two equal keys silently, and the key expansion recursed into
  # any depth (30,000 levels overflowed the stack): both are refused when the file is read.
  add_test(NAME "experiment: hympo_pendulum rejects the same config key written twice in one object"
           COMMAND hympo_pendulum --steps 10 --config ${data}/same_key_twice.json)
  set_tests_properties("experiment: hympo_pendulum rejects the same config key written twice in one object"
                       PROPERTIES PASS_REGULAR_EXPRESSION "key \"batch_size\" is given twice in one object")
  add_test(NAME "experiment: hympo_pendulum rejects a config nested deeper than 32 levels"
           COMMAND hympo_pendulum --steps 10 --config ${data}/deep_nesting.json)
  set_tests_properties("experiment: hympo_pendulum rejects a config nested deeper than 32 levels" PROPERTIES
                       PASS_REGULAR_EXPRESSION "nested deeper than 32 levels")
  add_test(NAME "experiment: hympo_pendulum rejects a fractional integer in a config file"
           COMMAND hympo_pendulum --steps 10 --config ${data}/fractional_batch.json)
  set_tests_properties("experiment: hympo_pendulum rejects a fractional integer in a config file" PROPERTIES
                       PASS_REGULAR_EXPRESSION "config key \"batch_size\": expected an integer, got 1.5")
  add_test(NAME "experiment: hympo_pendulum rejects a negative --steps before any work"
           COMMAND hympo_pendulum --steps -5)
  set_tests_properties("experiment: hympo_pendulum rejects a negative --steps before any work" PROPERTIES
                       PASS_REGULAR_EXPRESSION "--steps: Value -5 not in range")
  add_test(NAME "experiment: hympo_pendulum rejects --eval-episodes 0 before any work"
           COMMAND hympo_pendulum --eval-episodes 0 --steps 100000)
  set_tests_properties("experiment: hympo_pendulum rejects --eval-episodes 0 before any work" PROPERTIES
                       PASS_REGULAR_EXPRESSION "--eval-episodes: Value 0 not in range" TIMEOUT 20)
endif()

# The UDP robot bridge (a simulated robot process), the agent's UdpAdapter, and the two
# demos: training through the bridge and deploying a policy file through it.
hympo_example(hympo_robot_bridge hardware/bridge.cpp)
hympo_example(hympo_udp_train hardware/train_udp.cpp)
hympo_example(hympo_udp_deploy hardware/deploy_udp.cpp)
hympo_example(hympo_udp_flood hardware/flood.cpp)
foreach(t hympo_robot_bridge hympo_udp_train hympo_udp_deploy)
  target_link_libraries(${t} PRIVATE hympo::tasks_classic)
endforeach()
# Packet authentication (--key-file): libsodium's crypto_auth, when installed (libsodium-dev).
if(PkgConfig_FOUND)
  pkg_check_modules(SODIUM QUIET IMPORTED_TARGET libsodium)
endif()
set(hympo_udp_targets hympo_robot_bridge hympo_udp_train hympo_udp_deploy)
if(SODIUM_FOUND)
  foreach(t IN LISTS hympo_udp_targets)
    target_link_libraries(${t} PRIVATE PkgConfig::SODIUM)
    target_compile_definitions(${t} PRIVATE HYMPO_WITH_SODIUM)
  endforeach()
else()
  message(STATUS "hympo: libsodium not found (Debian: libsodium-dev); the UDP demos cannot authenticate packets")
endif()
if(hympo_example_tests)
  hympo_catch_test(test_hardware hardware/hardware.test.cpp PREFIX hardware LIBS hympo::tasks_classic nlohmann_json::nlohmann_json Threads::Threads)
  if(SODIUM_FOUND)
    target_link_libraries(test_hardware PRIVATE PkgConfig::SODIUM)
    target_compile_definitions(test_hardware PRIVATE HYMPO_WITH_SODIUM)
  endif()
  target_compile_definitions(test_hardware PRIVATE HYMPO_BRIDGE_EXE="$<TARGET_FILE:hympo_robot_bridge>")
  add_dependencies(test_hardware hympo_robot_bridge)
  # The demos end to end: train through the bridge (a short run), then deploy its policy file.
  add_test(NAME "experiment: hympo_udp_train trains through the bridge, writes a policy, ends with a JSON line"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_udp_train> -DCONFIG=${data}/pendulum_tiny.json
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/udp_train_out
                   "-DFILES=curve.csv;config.json;result.json;policy.hympo" "-DEXTRA=--speed 20" -P ${check})
  set_tests_properties("experiment: hympo_udp_train trains through the bridge, writes a policy, ends with a JSON line"
                       PROPERTIES FIXTURES_SETUP udp_policy)
  add_test(NAME "experiment: hympo_udp_deploy runs the policy file through the bridge"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hympo_udp_deploy> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/udp_deploy_out
                   "-DFILES=episodes.csv;result.json"
                   -DPLAIN=1 "-DEXTRA=--policy ${CMAKE_CURRENT_BINARY_DIR}/udp_train_out/policy.hympo --episodes 2 --speed 20"
                   -P ${check})
  set_tests_properties("experiment: hympo_udp_deploy runs the policy file through the bridge" PROPERTIES FIXTURES_REQUIRED udp_policy)
  # 15 episodes while another process floods the bridge (about 8 s of robot time at --speed 20).
  add_test(NAME "experiment: hympo_udp_deploy completes 15 episodes while another process floods the bridge"
           COMMAND ${CMAKE_COMMAND} -DBRIDGE=$<TARGET_FILE:hympo_robot_bridge> -DFLOOD=$<TARGET_FILE:hympo_udp_flood>
                   -DDEPLOY=$<TARGET_FILE:hympo_udp_deploy> -DPORT=47391 -DSECONDS=12 -DEPISODES=15
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/udp_flood_out
                   "-DARGS=--policy ${CMAKE_CURRENT_BINARY_DIR}/udp_train_out/policy.hympo --episodes 15"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_flood.cmake)
  set_tests_properties("experiment: hympo_udp_deploy completes 15 episodes while another process floods the bridge"
                       PROPERTIES FIXTURES_REQUIRED udp_policy RUN_SERIAL ON)
endif()
