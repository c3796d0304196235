# The consumer scripts' shared part: an empty work directory and compile(<object> <args...>),
# which compiles with hympo's and Eigen's include directories at -O0 (fast; these tests check
# linkage, not speed) and stops the script with the compiler's message on failure.
#   include()d by kernels_mismatch.cmake and kernels_linkage.cmake, with HYMPO_SOURCE,
#   EIGEN_INCLUDE, WORK and CXX set.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(flags -std=c++20 -O0 -I ${HYMPO_SOURCE}/include -I ${EIGEN_INCLUDE})
function(compile out)
  execute_process(COMMAND ${CXX} ${flags} ${ARGN} -c -o ${WORK}/${out} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "compiling ${out} failed: ${err}")
  endif()
endfunction()
