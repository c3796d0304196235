# The Python module `hympo` (HYMPO_BUILD_PYTHON=ON): Debian's pybind11-dev, python3-dev and,
# for the tests, python3-numpy. The interpreter is /usr/bin/python3 unless Python_EXECUTABLE
# is given (e.g. a venv's python).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)
include(hympo_python)

# HYMPO_PYTHON_SPACES: the module's action spaces (hympo_add_python_module's SPACES), empty for
# the default registry (HYMPO_PYTHON_DEFAULT_SPACES: none; the run-time-sized space, which
# every module has, serves every shape). CI compiles four shapes as well, so that the tests
# cover both paths.
set(HYMPO_PYTHON_SPACES "" CACHE STRING "Action spaces of the Python module, e.g. 1,2;0,3 (empty: none, the run-time-sized space only)")
if(HYMPO_PYTHON_SPACES)
  hympo_add_python_module(hympo_python MODULE hympo SPACES ${HYMPO_PYTHON_SPACES})
else()
  hympo_add_python_module(hympo_python MODULE hympo)
endif()
hympo_target_defaults(hympo_python NATIVE)
# HYMPO_PYTHON_OPT: an optimisation flag for the module alone, e.g. -O2 in a -O1 build (the
# GEMM kernels it links, hympo::kernels, build at -O2 in any case).
set(HYMPO_PYTHON_OPT "" CACHE STRING "Optimisation flag of the Python module (e.g. -O2), after the build type's")
if(HYMPO_PYTHON_OPT)
  target_compile_options(hympo_python PRIVATE ${HYMPO_PYTHON_OPT})
endif()
# hympo's task environments in hympo.envs (tasks/): the pendulum always; when their engines are
# found, the lander (Box2D) and peg-in-hole on the flange and on the Sawyer arm (ODE).
target_link_libraries(hympo_python PRIVATE hympo::tasks_classic)
option(HYMPO_PYTHON_ENVS "Bind the Box2D and ODE environments in hympo.envs when their engines are found" ON)
if(box2d_FOUND AND HYMPO_PYTHON_ENVS)
  target_link_libraries(hympo_python PRIVATE hympo::tasks_box2d)
  target_compile_definitions(hympo_python PRIVATE HYMPO_PYTHON_BOX2D)
endif()
if(ODE_FOUND AND HYMPO_PYTHON_ENVS)
  target_link_libraries(hympo_python PRIVATE hympo::tasks_ode)
  target_compile_definitions(hympo_python PRIVATE HYMPO_PYTHON_ODE)
endif()

if(HYMPO_BUILD_TESTS)
  # The module's tests (unittest, so they also run under pytest), one ctest per file.
  file(GLOB py_tests ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  set(py_env "PYTHONPATH=$<TARGET_FILE_DIR:hympo_python>;PYTHONDONTWRITEBYTECODE=1")
  # test_native_envs compares a run with the C++ program's, bit for bit (experiments/ is
  # configured after this directory, so its target is not known here: its path is).
  if(HYMPO_BUILD_EXPERIMENTS)
    list(APPEND py_env "HYMPO_PENDULUM=${PROJECT_BINARY_DIR}/experiments/hympo_pendulum")
  endif()
  # The packaging test (python/check_pip.sh): pip install into a fresh venv, offline, then the
  # installed module trains. Needs /usr/bin/python3 with venv, ensurepip and setuptools
  # (Debian: python3-venv python3-setuptools python3-wheel; scripts/test installs them).
  execute_process(COMMAND /usr/bin/python3 -c "import venv, ensurepip, setuptools, wheel"
                  RESULT_VARIABLE hympo_pip_missing OUTPUT_QUIET ERROR_QUIET)
  if(hympo_pip_missing EQUAL 0)
    add_test(NAME "python: pip install --no-build-isolation . into a fresh venv, offline, imports and trains; a second install with other spaces installs them"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_pip.sh ${PROJECT_SOURCE_DIR})
    # About 50 CPU-s of compiling: start it first.
    set_tests_properties("python: pip install --no-build-isolation . into a fresh venv, offline, imports and trains; a second install with other spaces installs them"
                         PROPERTIES TIMEOUT 600 COST 2000)
  else()
    message(STATUS "hympo: the pip packaging test is skipped (/usr/bin/python3 lacks venv, ensurepip, setuptools or "
                   "wheel; Debian: python3-venv python3-setuptools python3-wheel)")
  endif()
  foreach(t IN LISTS py_tests)
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME "python: ${name}"
             COMMAND ${Python_EXECUTABLE} -m unittest -v ${name}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties("python: ${name}" PROPERTIES
                         ENVIRONMENT "${py_env}"
                         TIMEOUT 300)
  endforeach()
  # The masked gearbox from Python: a short run never sends a masked gear to the environment.
  add_test(NAME "python: examples/masked_gearbox.py --quick never sends a masked gear"
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/masked_gearbox.py --quick --seed 2)
  set_tests_properties("python: examples/masked_gearbox.py --quick never sends a masked gear" PROPERTIES
                       ENVIRONMENT "${py_env}" TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "\"invalid_gears_train\": 0, \"invalid_gears_eval\": 0, \"scripted_return\"")
  # Three 30k-step training runs (issue 17's acceptance): the longest Python test, started first.
  if(TEST "python: test_solve")
    set_tests_properties("python: test_solve" PROPERTIES TIMEOUT 1200 COST 3000)
  endif()
endif()
