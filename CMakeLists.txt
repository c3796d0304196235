cmake_minimum_required(VERSION 3.20)
project(hympo VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only hybrid continuous-discrete reinforcement learning (Hybrid MPO)")

# Defaults that only apply when hympo is the top-level project (nlohmann/json's MAIN_PROJECT idiom).
set(HYMPO_TOP_LEVEL OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(HYMPO_TOP_LEVEL ON)
endif()

option(HYMPO_BUILD_TESTS "Build the unit tests" ${HYMPO_TOP_LEVEL})
option(HYMPO_BUILD_EXAMPLES "Build the examples (examples/) and, by default, the task models and experiments" ${HYMPO_TOP_LEVEL})
option(HYMPO_BUILD_EXPERIMENTS "Build the experiment programs (experiments/)" ${HYMPO_BUILD_EXAMPLES})
option(HYMPO_BUILD_BENCHMARKS "Build the benchmarks" ${HYMPO_TOP_LEVEL})
option(HYMPO_INSTALL "Generate the install target" ${HYMPO_TOP_LEVEL})
option(HYMPO_BUILD_PYTHON "Build the Python module (pybind11; docs/python.md)" OFF)
option(HYMPO_WARNINGS_AS_ERRORS "Treat warnings as errors on hympo's own targets" OFF)
option(HYMPO_NATIVE "Compile hympo's own targets with -march=native" ON)
option(HYMPO_OWN_KERNELS "Link hympo's own tests, examples and benchmarks with the compiled kernels (hympo::kernels)" ON)
set(HYMPO_KERNELS_OPT "-O2" CACHE STRING "Optimisation flag of the compiled kernels, after the build type's (empty: the build type's)")
option(HYMPO_WITH_MPI "Distributed training (include/hympo/dist, hympo_mpi_train) when MPI is found" ON)
set(HYMPO_SANITIZE "" CACHE STRING "Sanitizers for hympo's own targets, e.g. address,undefined")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(GNUInstallDirs)  # before the target: its INSTALL_INTERFACE uses CMAKE_INSTALL_INCLUDEDIR

add_library(hympo INTERFACE)
add_library(hympo::hympo ALIAS hympo)
target_include_directories(hympo INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(hympo INTERFACE cxx_std_20)
target_link_libraries(hympo INTERFACE Eigen3::Eigen)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(hympo_warnings)
include(hympo_blas)  # HYMPO_BLAS: an optional BLAS behind nn::gemm (hympo::blas)

# hympo::kernels (optional): what every network-training translation unit would otherwise
# compile again (the blocked GEMM, the layers, the torso's construction and backward pass, the
# E-step), compiled once. Linking it defines HYMPO_COMPILED_KERNELS for the consumer, whose
# files then declare those instantiations `extern template`. Compile it with the consumer's
# -march: a mismatch fails to link, naming the instruction set (include/hympo/nn/gemm.hpp).
# Built only when something links it, unless it is installed.
if(HYMPO_INSTALL)
  hympo_add_kernels(hympo_kernels FALSE)
else()
  hympo_add_kernels(hympo_kernels FALSE EXCLUDE_FROM_ALL)
endif()
add_library(hympo::kernels ALIAS hympo_kernels)
set_target_properties(hympo_kernels PROPERTIES EXPORT_NAME kernels)

# hympo::dist: the headers of include/hympo/dist that need MPI (Debian: libopenmpi-dev), with
# MPI's C++ target. Without MPI everything else builds and tests as before.
set(HYMPO_MPI_FOUND OFF)
if(HYMPO_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(HYMPO_MPI_FOUND ON)
    add_library(hympo_dist INTERFACE)
    add_library(hympo::dist ALIAS hympo_dist)
    target_link_libraries(hympo_dist INTERFACE hympo MPI::MPI_CXX)
    find_program(HYMPO_MPIEXEC NAMES mpiexec mpirun HINTS ${MPIEXEC_EXECUTABLE})
  else()
    message(STATUS "hympo: MPI not found (Debian: libopenmpi-dev openmpi-bin); distributed training skipped")
  endif()
endif()

# hympo::json: include/hympo/json (AgentConfig and TrainOptions from and to JSON files) with
# nlohmann-json (Debian: nlohmann-json3-dev); not part of hympo.hpp.
find_package(nlohmann_json 3 QUIET)
if(nlohmann_json_FOUND)
  add_library(hympo_json INTERFACE)
  add_library(hympo::json ALIAS hympo_json)
  target_link_libraries(hympo_json INTERFACE hympo nlohmann_json::nlohmann_json)
endif()

set(HYMPO_BUILD_TASKS OFF)
if(HYMPO_BUILD_EXAMPLES OR HYMPO_BUILD_EXPERIMENTS OR HYMPO_BUILD_PYTHON)
  set(HYMPO_BUILD_TASKS ON)
  include(hympo_engines)  # Box2D and ODE, for the task libraries
endif()

if(HYMPO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The layers outside include/ (docs/design.md): tasks/ below experiments/, examples/ and python/.
if(HYMPO_BUILD_TASKS)
  add_subdirectory(tasks)  # hympo::tasks_classic, tasks_pamdp, tasks_box2d, tasks_ode and their tests
endif()
# Before the experiments: Ninja starts edges in the order of the build file, and the module's
# long translation units then overlap the experiments instead of ending the build.
if(HYMPO_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(HYMPO_BUILD_EXPERIMENTS)
  add_subdirectory(experiments)
endif()
if(HYMPO_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(HYMPO_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(HYMPO_INSTALL)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY include/hympo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(_installed hympo hympo_kernels)
  if(TARGET hympo_blas)
    list(APPEND _installed hympo_blas)
  endif()
  install(TARGETS ${_installed} EXPORT hympoTargets)
  install(EXPORT hympoTargets NAMESPACE hympo:: DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/hympo)
  configure_package_config_file(cmake/hympoConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/hympoConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/hympo)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hympoConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hympoConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/hympoConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/hympo)
  install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/hympo)
endif()
