# Copies include/ to a fresh folder and compiles MAIN with -std=c++20 -I <copy> -I <eigen> only.
file(REMOVE_RECURSE ${WORK})
file(COPY ${HYMPO_INCLUDE}/ DESTINATION ${WORK}/include)
execute_process(COMMAND ${CXX} -std=c++20 -I ${WORK}/include -I ${EIGEN_INCLUDE} ${MAIN} -o ${WORK}/newcomer
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "compiling the newcomer program failed (${rc})")
endif()
execute_process(COMMAND ${WORK}/newcomer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "newcomer printed: ${out}")
if(rc)
  message(FATAL_ERROR "newcomer exited with ${rc}")
endif()
