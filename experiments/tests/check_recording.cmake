# --record changes no figure and writes a recording the viewer reads: EXE --evaluate FILE ARGS
# prints the same JSON line (but the "recording" and "wall_s" keys) with and without
# --record OUT, and NODE (when given) runs the viewer's format tests (viewer/test) on OUT, which
# check its channels' names against CATEGORICAL and CONTINUOUS (comma lists) when given.
separate_arguments(args UNIX_COMMAND "${ARGS}")
include(${CMAKE_CURRENT_LIST_DIR}/run_last_line.cmake)
run_last_line(plain ${EXE} --evaluate ${FILE} ${args})
file(REMOVE ${OUT})
run_last_line(recorded ${EXE} --evaluate ${FILE} ${args} --record ${OUT})
if(NOT EXISTS ${OUT})
  message(FATAL_ERROR "--record ${OUT} wrote no file\n${recorded}")
endif()
string(JSON plain REMOVE "${plain}" wall_s)
string(JSON recorded REMOVE "${recorded}" wall_s)
string(JSON recorded REMOVE "${recorded}" recording)
string(JSON same EQUAL "${plain}" "${recorded}")
if(NOT same)
  message(FATAL_ERROR "--record changed the figures:\nwithout: ${plain}\nwith:    ${recorded}")
endif()
file(SIZE ${OUT} bytes)
message(STATUS "${OUT}: ${bytes} bytes; the figures: ${plain}")
if(NODE)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env HYMPO_RECORDING=${OUT} HYMPO_EXPECT_SWITCHES=1
                          "HYMPO_EXPECT_CATEGORICAL=${CATEGORICAL}" "HYMPO_EXPECT_CONTINUOUS=${CONTINUOUS}"
                          ${NODE} --test ${VIEWER}/test/format.test.mjs
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the viewer's format tests failed on ${OUT}:\n${out}")
  endif()
  string(REGEX MATCH "# pass [0-9]+" passed "${out}")
  string(REGEX MATCH "# skipped [0-9]+" skipped "${out}")
  if(skipped MATCHES "# skipped [1-9]")
    message(FATAL_ERROR "a format test was skipped:\n${out}")
  endif()
  message(STATUS "viewer/test: ${passed}")
endif()
