# The task models as libraries (docs/design.md, "Outside include/"): one folder per engine, each
# model's tests beside it. The experiments, the examples, the Python module and the benchmarks
# use the tasks through these targets; a task includes only include/ and its own folder (the
# layer check, cmake/check_layers.cmake). Users include them as <tasks/pamdp/goal.hpp>.
#
#   hympo::tasks_classic  classic/  the pendulum swing-up (gym Pendulum-v1 dynamics) and the masked gearbox, no engine
#   hympo::tasks_pamdp    pamdp/    Platform, Robot Soccer Goal, Hard Goal, Hard Move(n), Moving and Sliding: plain C++
#   hympo::tasks_box2d    box2d/    cartpole, reacher, acrobot, swimmer6, lunar lander (Box2D 2.4)
#   hympo::tasks_ode      ode/      the Furuta pendulum, reach-grasp-lift, peg-in-hole and the Sawyer
#                                   arm (ODE 0.16); arm_hand.cpp compiled once, position-independent,
#                                   so that the programs, the tests and the module link one library

function(hympo_task_library name)
  add_library(hympo_${name} INTERFACE)
  add_library(hympo::${name} ALIAS hympo_${name})
  target_include_directories(hympo_${name} INTERFACE ${PROJECT_SOURCE_DIR})
  target_link_libraries(hympo_${name} INTERFACE hympo::hympo ${ARGN})
endfunction()

hympo_task_library(tasks_classic)
hympo_task_library(tasks_pamdp)
if(box2d_FOUND)
  hympo_task_library(tasks_box2d box2d::box2d)
else()
  message(STATUS "hympo: Box2D not found (Debian: libbox2d-dev); the Box2D tasks are skipped")
endif()
if(ODE_FOUND)
  # The Sawyer arm behind the ODE lift and peg tasks (sawyer::ArmHand).
  add_library(hympo_tasks_ode STATIC ode/arm_hand.cpp)
  add_library(hympo::tasks_ode ALIAS hympo_tasks_ode)
  target_include_directories(hympo_tasks_ode PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(hympo_tasks_ode PUBLIC hympo::hympo PkgConfig::ODE)
  set_target_properties(hympo_tasks_ode PROPERTIES POSITION_INDEPENDENT_CODE ON)
  hympo_target_defaults(hympo_tasks_ode NATIVE)
else()
  message(STATUS "hympo: ODE not found (Debian: libode-dev); the ODE tasks are skipped")
endif()

if(NOT HYMPO_BUILD_TESTS)
  return()
endif()
find_package(Threads REQUIRED)
find_package(Catch2 2 REQUIRED)
include(Catch)

# Each model's Catch2 test (cmake/hympo_warnings.cmake: hympo_catch_test).
hympo_catch_test(test_gearbox classic/gearbox.test.cpp PREFIX gearbox LIBS hympo::tasks_classic)
hympo_catch_test(test_platform pamdp/platform.test.cpp PREFIX platform LIBS hympo::tasks_pamdp)
hympo_catch_test(test_goal "pamdp/goal.test.cpp;pamdp/goal_rules.test.cpp;pamdp/hard_goal.test.cpp" PREFIX goal
                 LIBS hympo::tasks_pamdp)
hympo_catch_test(test_hard_move pamdp/hard_move.test.cpp PREFIX hard_move LIBS hympo::tasks_pamdp)
hympo_catch_test(test_moving pamdp/moving.test.cpp PREFIX moving LIBS hympo::tasks_pamdp)
# The Sawyer arm's kinematics and Cartesian controller (ode/sawyer.hpp: no engine needed).
hympo_catch_test(test_sawyer ode/sawyer.test.cpp PREFIX sawyer LIBS hympo::hympo)
if(box2d_FOUND)
  hympo_catch_test(test_box2d box2d/box2d.test.cpp PREFIX box2d LIBS hympo::tasks_box2d)
endif()
if(ODE_FOUND)
  hympo_catch_test(test_furuta ode/furuta.test.cpp PREFIX furuta LIBS hympo::tasks_ode Threads::Threads)
  hympo_catch_test(test_arm_lift ode/arm_lift.test.cpp PREFIX arm_lift LIBS hympo::tasks_ode)
  hympo_catch_test(test_peg_in_hole ode/peg_in_hole.test.cpp PREFIX peg LIBS hympo::tasks_ode)
  hympo_catch_test(test_ode_arm ode/arm.test.cpp PREFIX ode_arm LIBS hympo::tasks_ode)
endif()
