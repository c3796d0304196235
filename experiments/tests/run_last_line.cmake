# run_last_line(<out_var> <command> <args>...): runs the command, fails the test with its
# stderr when it exits non-zero, and sets <out_var> to the last line of its stdout (the
# programs' JSON result). Included by the check_*.cmake scripts.
function(run_last_line out_var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${ARGN}: exit code ${rc}\n${err}")
  endif()
  string(STRIP "${out}" out)
  string(REGEX REPLACE ".*\n" "" last "${out}")
  set(${out_var} "${last}" PARENT_SCOPE)
endfunction()

# expect_same_keys(<left> <right> <left_name> <right_name> <key>...): fails the test when a key's
# value differs between the two JSON lines, naming the key and both values.
function(expect_same_keys left right left_name right_name)
  foreach(key IN LISTS ARGN)
    string(JSON a GET "${left}" ${key})
    string(JSON b GET "${right}" ${key})
    if(NOT a STREQUAL b)
      message(FATAL_ERROR "${key}: ${a} ${left_name}, ${b} ${right_name}\n${left_name}: ${left}\n${right_name}: ${right}")
    endif()
  endforeach()
endfunction()
