# The physics engines of the example tasks, found once for the examples and the Python module:
# Box2D (Debian: libbox2d-dev, a CMake config) and ODE (libode-dev, pkg-config only); and the
# Sawyer arm behind the ODE lift and peg tasks (sawyer::ArmHand, examples/ode/arm_hand.cpp),
# compiled once and position-independent, so that the programs, the tests and the module all
# link the same library.
find_package(box2d CONFIG QUIET)
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(ODE QUIET IMPORTED_TARGET ode)
endif()
if(ODE_FOUND)
  add_library(hympo_ode_arm STATIC ${PROJECT_SOURCE_DIR}/examples/ode/arm_hand.cpp)
  target_link_libraries(hympo_ode_arm PUBLIC hympo::hympo PkgConfig::ODE)
  set_target_properties(hympo_ode_arm PROPERTIES POSITION_INDEPENDENT_CODE ON)
  hympo_target_defaults(hympo_ode_arm NATIVE)
endif()
