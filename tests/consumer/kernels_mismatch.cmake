# The kernels library and a program compiled for different instruction sets must not link
# (include/hympo/nn/gemm.hpp's inline namespace), and the error must name the program's set;
# compiled for the same set, they link and compute the right product.
#   cmake -DHYMPO_SOURCE=<root> -DEIGEN_INCLUDE=<dir> -DWORK=<dir> -DCXX=<compiler> -P kernels_mismatch.cmake
include(${CMAKE_CURRENT_LIST_DIR}/compile_objects.cmake)
compile(kernels_sse2.o ${HYMPO_SOURCE}/src/hympo_kernels.cpp)
compile(user_sse2.o -DHYMPO_COMPILED_KERNELS ${HYMPO_SOURCE}/tests/consumer/kernels_user.cpp)
compile(user_avx2.o -mavx2 -mfma -DHYMPO_COMPILED_KERNELS ${HYMPO_SOURCE}/tests/consumer/kernels_user.cpp)

execute_process(COMMAND ${CXX} ${WORK}/user_sse2.o ${WORK}/kernels_sse2.o -o ${WORK}/same RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "the same instruction set should link: ${err}")
endif()
execute_process(COMMAND ${WORK}/same RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(rc)
  message(FATAL_ERROR "the product through the kernels library is wrong: ${out}")
endif()

execute_process(COMMAND ${CXX} ${WORK}/user_avx2.o ${WORK}/kernels_sse2.o -o ${WORK}/mixed RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(NOT rc)
  message(FATAL_ERROR "an AVX2 program linked against SSE2 kernels: the mismatch went unnoticed")
endif()
if(NOT err MATCHES "isa_avx2_fma")
  message(FATAL_ERROR "the link error does not name the program's instruction set (isa_avx2_fma): ${err}")
endif()
message(STATUS "mismatch refused at link time, naming isa_avx2_fma")
