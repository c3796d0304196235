# hympo_pendulum --evaluate reproduces a run's protocol_return from the policy file it exported,
# reading the variant and seed from the name: EXE with ARGS trains the act-or-repeat 3-bin
# variant at seed 3 into WORK; the exported file, and a copy named as committed policies are
# (with a budget: pendulum_bins3-repeat_600_seed3.policy), must print the same protocol_return
# with no flag but --episodes; a copy under a name that says nothing needs --seed.
separate_arguments(args UNIX_COMMAND "${ARGS}")
file(REMOVE_RECURSE ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/run_last_line.cmake)
run_last_line(trained ${EXE} ${args} --discretize 3 --act-or-repeat --seed 3 --protocol-episodes 4 --out ${WORK})
string(JSON want GET "${trained}" protocol_return)
set(policy ${WORK}/pendulum_bins3-repeat_seed3.policy)
if(NOT EXISTS ${policy})
  message(FATAL_ERROR "the run exported no policy file ${policy}:\n${trained}")
endif()
file(COPY_FILE ${policy} ${WORK}/pendulum_bins3-repeat_600_seed3.policy)
foreach(file ${policy} ${WORK}/pendulum_bins3-repeat_600_seed3.policy)
  run_last_line(got ${EXE} --evaluate ${file} --episodes 4)
  string(JSON value GET "${got}" protocol_return)
  string(JSON variant GET "${got}" variant)
  if(NOT value STREQUAL want OR NOT variant STREQUAL "bins3-repeat")
    message(FATAL_ERROR "--evaluate ${file}: protocol_return ${value} (${variant}), the run printed ${want}\n${got}")
  endif()
endforeach()
file(COPY_FILE ${policy} ${WORK}/anonymous.policy)
execute_process(COMMAND ${EXE} --evaluate ${WORK}/anonymous.policy RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(rc EQUAL 0 OR NOT err MATCHES "give --seed")
  message(FATAL_ERROR "--evaluate of a file whose name says nothing: exit ${rc}, ${err}")
endif()
message(STATUS "--evaluate reproduces protocol_return ${want} from the file and from its committed name")
