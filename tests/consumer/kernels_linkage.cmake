# The compiled part defines hympo's cold non-template functions once (include/hympo/core/linkage.hpp):
# a program compiled with HYMPO_COMPILED_KERNELS must only reference them, and link and run
# with the library; compiled header-only, the same program defines them itself and runs alone.
#   cmake -DHYMPO_SOURCE=<root> -DEIGEN_INCLUDE=<dir> -DWORK=<dir> -DCXX=<compiler> -DNM=<nm> -P kernels_linkage.cmake
include(${CMAKE_CURRENT_LIST_DIR}/compile_objects.cmake)
function(symbols obj kind out)
  execute_process(COMMAND ${NM} -C ${kind} ${WORK}/${obj} RESULT_VARIABLE rc OUTPUT_VARIABLE text ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "${NM} ${obj} failed: ${err}")
  endif()
  set(${out} "${text}" PARENT_SCOPE)
endfunction()
function(run exe)
  execute_process(COMMAND ${WORK}/${exe} ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "${exe} failed (exit ${rc}): ${out}${err}")
  endif()
endfunction()

set(user ${HYMPO_SOURCE}/tests/consumer/linkage_user.cpp)
compile(kernels.o ${HYMPO_SOURCE}/src/hympo_kernels.cpp)
compile(compiled.o -DHYMPO_COMPILED_KERNELS ${user})
compile(header_only.o ${user})

# One function of each group the program calls.
set(names "hympo::AgentConfig::validate() const" "hympo::TrainOptions::validate() const"
          "hympo::io::atomic_write(" "hympo::io::read_file(" "hympo::io::unseal(" "hympo::io::put_config("
          "hympo::io::get_config(" "hympo::first_difference" "hympo::CsvCurve::CsvCurve("
          "hympo::nn::ThreadPool::ThreadPool(int)")
symbols(compiled.o --defined-only compiled_defined)
symbols(compiled.o --undefined-only compiled_undefined)
symbols(header_only.o --defined-only header_defined)
foreach(name IN LISTS names)
  string(FIND "${compiled_defined}" "${name}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "compiled with HYMPO_COMPILED_KERNELS, the program defines ${name} itself")
  endif()
  string(FIND "${compiled_undefined}" "${name}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "compiled with HYMPO_COMPILED_KERNELS, the program does not reference ${name}")
  endif()
  string(FIND "${header_defined}" "${name}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "compiled header-only, the program does not define ${name}")
  endif()
endforeach()

execute_process(COMMAND ${CXX} ${WORK}/compiled.o ${WORK}/kernels.o -pthread -o ${WORK}/with_library
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "the program compiled with HYMPO_COMPILED_KERNELS does not link with the library: ${err}")
endif()
execute_process(COMMAND ${CXX} ${WORK}/header_only.o -pthread -o ${WORK}/header_only RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "the header-only program does not link alone: ${err}")
endif()
run(with_library)
run(header_only)
message(STATUS "the compiled part defines the cold functions once; header-only, the program defines them")
