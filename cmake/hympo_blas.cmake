# hympo::blas (optional, HYMPO_BLAS=openblas): OpenBLAS behind nn::gemm instead of Eigen's own
# GEMM kernel. Chosen at configure time; the default (empty) keeps the core Eigen-only.
#
# The library is Debian's pthread flavour (libopenblas-pthread-dev), which is safe to call from
# several threads at once (its buffer allocator locks; the serial flavour in Debian 12 is built
# without locking and is not), and gemm sets it to one thread per call
# (openblas_set_num_threads(1), for the whole process): the learner's own thread pool splits a
# step into the same tasks at any thread count, each task calls a single-threaded BLAS, so a
# step stays bit-identical at any learner thread count and from run to run. The bits differ from
# Eigen's kernel's, and between the kernels OpenBLAS picks for a CPU (OPENBLAS_CORETYPE).
# HYMPO_OPENBLAS_LIBRARY and HYMPO_OPENBLAS_INCLUDE_DIR override the paths.
set(HYMPO_BLAS "" CACHE STRING "A BLAS behind nn::gemm: openblas (Debian: libopenblas-pthread-dev); empty: Eigen's kernel")
set_property(CACHE HYMPO_BLAS PROPERTY STRINGS "" openblas)
if(HYMPO_BLAS STREQUAL "")
  return()
elseif(NOT HYMPO_BLAS STREQUAL "openblas")
  message(FATAL_ERROR "hympo: HYMPO_BLAS=${HYMPO_BLAS} is not supported; use openblas or leave it empty")
endif()
set(_arch_dirs "${CMAKE_LIBRARY_ARCHITECTURE}/openblas-pthread" "openblas-pthread")
find_path(HYMPO_OPENBLAS_INCLUDE_DIR cblas.h PATHS /usr/include PATH_SUFFIXES ${_arch_dirs} NO_DEFAULT_PATH)
find_library(HYMPO_OPENBLAS_LIBRARY NAMES openblas PATHS /usr/lib PATH_SUFFIXES ${_arch_dirs} NO_DEFAULT_PATH)
if(NOT HYMPO_OPENBLAS_INCLUDE_DIR OR NOT HYMPO_OPENBLAS_LIBRARY)
  message(FATAL_ERROR "hympo: HYMPO_BLAS=openblas, but OpenBLAS's pthread flavour was not found "
                      "(Debian: apt-get install libopenblas-pthread-dev; or set HYMPO_OPENBLAS_LIBRARY and "
                      "HYMPO_OPENBLAS_INCLUDE_DIR)")
endif()
message(STATUS "hympo: nn::gemm on OpenBLAS (${HYMPO_OPENBLAS_LIBRARY})")
add_library(hympo_blas INTERFACE)
add_library(hympo::blas ALIAS hympo_blas)
set_target_properties(hympo_blas PROPERTIES EXPORT_NAME blas)
target_include_directories(hympo_blas SYSTEM INTERFACE ${HYMPO_OPENBLAS_INCLUDE_DIR})
target_link_libraries(hympo_blas INTERFACE ${HYMPO_OPENBLAS_LIBRARY})
target_compile_definitions(hympo_blas INTERFACE HYMPO_BLAS_OPENBLAS=1)
# Every hympo target (and a consumer of this build or of its install) uses the same GEMM: the
# kernels library's symbols carry the backend (nn/gemm.hpp), so a mix fails to link.
target_link_libraries(hympo INTERFACE hympo_blas)
