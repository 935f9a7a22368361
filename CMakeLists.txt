cmake_minimum_required(VERSION 3.25)
project(underact VERSION 0.1.0 DESCRIPTION "Computed-torque control of under-actuated multibody systems in natural coordinates" LANGUAGES CXX)

# The test suite and the CLI are built by default only when underact is the top-level project:
# a project that pulls it in with add_subdirectory or FetchContent gets the library alone.
option(UNDERACT_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(UNDERACT_BUILD_CLI "Build the underact command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(UNDERACT_BUILD_PYTHON "Build the Python module (pybind11, python3-dev)" ${PROJECT_IS_TOP_LEVEL})
option(UNDERACT_BUILD_BENCHMARKS "Build the Google Benchmark targets in bench/" OFF)
option(UNDERACT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(UNDERACT_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang; sanitizers on)" OFF)
option(UNDERACT_EIGEN_MALLOC_CHECK "Define EIGEN_RUNTIME_NO_MALLOC (the allocation fence of the tests)" OFF)
option(UNDERACT_CCACHE "Compile through ccache when it is installed and no launcher is set" ${PROJECT_IS_TOP_LEVEL})

# ccache: rebuilds of an unchanged file, in this tree or a clone elsewhere (scripts/test.sh sets
# CCACHE_BASEDIR), come from its cache.
if(UNDERACT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(UNDERACT_CCACHE_PROGRAM ccache)
  if(UNDERACT_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${UNDERACT_CCACHE_PROGRAM})
  endif()
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

set(UNDERACT_WARNINGS -Wall -Wextra -Wpedantic)
if(UNDERACT_SANITIZE)
  # -O1 as the ASan documentation recommends for speed; asserts stay on (Debug, no NDEBUG).
  add_compile_options(-O1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(UNDERACT_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "UNDERACT_BUILD_FUZZERS needs clang (libFuzzer): use the fuzz preset")
  endif()
  # coverage for libFuzzer in every object; ASan and UBSan abort on the first finding
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g -O1)
  add_link_options(-fsanitize=address,undefined)
endif()

add_library(underact
  src/core/budget.cpp
  src/core/equilibration.cpp
  src/core/error.cpp
  src/core/parallel.cpp
  src/core/record.cpp
  src/core/lu_substitution.cpp
  src/core/pivoted_lu.cpp
  src/core/sparse_lu.cpp
  src/core/sparse_rows.cpp
  src/core/time_grid.cpp
  src/model/body_inputs.cpp
  src/model/builder.cpp
  src/model/builder_3d.cpp
  src/model/builder_joints.cpp
  src/model/dot_constraint.cpp
  src/model/derivative_check.cpp
  src/model/elements.cpp
  src/model/force_elements.cpp
  src/model/builder_forces.cpp
  src/model/linear_expr.cpp
  src/model/model.cpp
  src/model/model_checks.cpp
  src/model/parametric_model.cpp
  src/model/point_map.cpp
  src/model/sketch.cpp
  src/model/trajectory.cpp
  src/model/rest_to_rest.cpp
  src/model/periodic_trajectory.cpp
  src/model/spline_trajectory.cpp
  src/model/two_point_length.cpp
  src/dynamics/analysis.cpp
  src/dynamics/hidden_state_plant.cpp
  src/dynamics/mujoco_plant.cpp
  src/dynamics/plant_follows.cpp
  src/dynamics/zero_dynamics.cpp
  src/dynamics/simulator.cpp
  src/control/bounded_inverse.cpp
  src/control/bounded_runs.cpp
  src/control/internal_dynamics.cpp
  src/control/closed_loop.cpp
  src/control/consistent_start.cpp
  src/control/constraint_rates.cpp
  src/control/projected_inverse_dynamics.cpp
  src/control/controller.cpp
  src/control/discretisation.cpp
  src/control/error_estimate.cpp
  src/control/feedforward_recursion.cpp
  src/control/full_inverse_dynamics.cpp
  src/control/gains.cpp
  src/control/inverse_dynamics.cpp
  src/control/newton.cpp
  src/control/partitioned_inverse_dynamics.cpp
  src/control/path_governor.cpp
  src/control/path_stability.cpp
  src/control/plant_along_path.cpp
  src/control/runs.cpp
  src/control/sampled_loop.cpp
  src/control/stability.cpp
  src/control/task.cpp
  src/design/family_lqr.cpp
  src/design/gain_design.cpp
  src/design/lqr.cpp
  src/design/path_lqr.cpp
  src/design/sweep.cpp
  src/studies/benchmarks.cpp
  src/studies/climber_reference.cpp
  src/studies/closed_form.cpp
  src/studies/slung_load_quadrotor.cpp
  src/studies/closed_form_table.cpp
  src/studies/feedforward.cpp
  src/studies/pendulum.cpp
  src/io/closed_form_scenario.cpp
  src/io/control_scenario.cpp
  src/io/csv.cpp
  src/io/gains_file.cpp
  src/io/locate.cpp
  src/io/mujoco_files.cpp
  src/io/element_readers.cpp
  src/io/model_yaml.cpp
  src/io/scenario_sections.cpp
  src/io/text_file.cpp
  src/io/trajectory_yaml.cpp
  src/io/yaml_reader.cpp
  src/scenario/closed_form_study.cpp
  src/scenario/control_scenario.cpp
  src/scenario/feasibility.cpp
  src/scenario/governor.cpp
)
add_library(underact::underact ALIAS underact)
target_include_directories(underact PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(underact PUBLIC Eigen3::Eigen Threads::Threads PRIVATE yaml-cpp)
target_compile_options(underact PRIVATE ${UNDERACT_WARNINGS})
target_compile_features(underact PUBLIC cxx_std_20)
# MuJoCo as a plant (dynamics/mujoco_plant.hpp), when Debian's libmujoco-dev is installed. Its
# CMake package names an include directory Debian does not ship: the header and library found
# directly.
option(UNDERACT_MUJOCO "Build the MuJoCo plant adapter when libmujoco-dev is present" ON)
if(UNDERACT_MUJOCO)
  find_path(UNDERACT_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(UNDERACT_MUJOCO_LIBRARY mujoco)
endif()
if(UNDERACT_MUJOCO AND UNDERACT_MUJOCO_INCLUDE_DIR AND UNDERACT_MUJOCO_LIBRARY)
  message(STATUS "underact: MuJoCo plant adapter on (${UNDERACT_MUJOCO_LIBRARY})")
  target_include_directories(underact SYSTEM PRIVATE ${UNDERACT_MUJOCO_INCLUDE_DIR})
  target_link_libraries(underact PRIVATE ${UNDERACT_MUJOCO_LIBRARY})
  target_compile_definitions(underact PUBLIC UNDERACT_HAVE_MUJOCO)
  set(UNDERACT_HAVE_MUJOCO ON)
else()
  message(STATUS "underact: MuJoCo plant adapter off (libmujoco-dev not found)")
  set(UNDERACT_HAVE_MUJOCO OFF)
endif()
if(UNDERACT_EIGEN_MALLOC_CHECK)
  # PUBLIC: the library and every target using it must agree on Eigen's allocation hooks.
  target_compile_definitions(underact PUBLIC EIGEN_RUNTIME_NO_MALLOC)
endif()
set_target_properties(underact PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(UNDERACT_BUILD_CLI)
  # The replay page's script (web/): bundled by esbuild from the Node.js packages that
  # scripts/install_deps.sh installs (web/package-lock.json); without them the tool writes no
  # view.html and says so.
  set(UNDERACT_VIEW_BUNDLE ${PROJECT_BINARY_DIR}/web/view.js)
  find_program(UNDERACT_NODE node)
  set(UNDERACT_HAVE_VIEW OFF)
  if(UNDERACT_NODE AND EXISTS ${PROJECT_SOURCE_DIR}/web/node_modules/esbuild)
    set(UNDERACT_HAVE_VIEW ON)
    file(GLOB UNDERACT_VIEW_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/src/*.js)
    add_custom_command(
      OUTPUT ${UNDERACT_VIEW_BUNDLE}
      COMMAND ${UNDERACT_NODE} ${PROJECT_SOURCE_DIR}/web/build.mjs ${UNDERACT_VIEW_BUNDLE}
      DEPENDS ${UNDERACT_VIEW_SOURCES} ${PROJECT_SOURCE_DIR}/web/build.mjs
              ${PROJECT_SOURCE_DIR}/web/package-lock.json
      COMMENT "Bundling the replay page's script")
    add_custom_target(underact_view_bundle ALL DEPENDS ${UNDERACT_VIEW_BUNDLE})
    install(FILES ${UNDERACT_VIEW_BUNDLE} DESTINATION ${CMAKE_INSTALL_DATADIR}/underact)
    message(STATUS "underact: replay page on (${UNDERACT_NODE})")
  else()
    message(STATUS "underact: replay page off (no node, or web/node_modules not installed: "
                   "scripts/install_deps.sh)")
  endif()
  add_subdirectory(apps/underact)
  add_subdirectory(apps/accuracy)
endif()

if(UNDERACT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(UNDERACT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(UNDERACT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(UNDERACT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Install rules and the exported CMake package (find_package(underact)).
install(TARGETS underact EXPORT underactTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/underact DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT underactTargets NAMESPACE underact:: FILE underactTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/underact)
configure_package_config_file(cmake/underactConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/underactConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/underact)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/underactConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/underactConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/underactConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/underact)
