find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(underact_tests
  test_elements.cpp
  test_linear_expr.cpp
  test_simulator.cpp
  test_acroboter.cpp
  test_crane.cpp
  test_bad_input.cpp
  test_trajectory.cpp
  test_closed_form.cpp
  test_inverse_dynamics.cpp
)
target_link_libraries(underact_tests PRIVATE underact::underact GTest::gtest_main)
target_compile_options(underact_tests PRIVATE ${UNDERACT_WARNINGS})
target_include_directories(underact_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)  # fleet.hpp
target_compile_definitions(underact_tests PRIVATE
  UNDERACT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  UNDERACT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(underact_tests DISCOVERY_TIMEOUT 60)

# The allocation fence (a separate binary: it interposes malloc).
add_executable(underact_alloc_tests test_allocation.cpp)
target_link_libraries(underact_alloc_tests PRIVATE underact::underact GTest::gtest_main)
target_compile_definitions(underact_alloc_tests PRIVATE
  UNDERACT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  UNDERACT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  $<$<NOT:$<BOOL:${UNDERACT_SANITIZE}>>:UNDERACT_COUNT_MALLOC>)
gtest_discover_tests(underact_alloc_tests DISCOVERY_TIMEOUT 60)

# End-to-end checks of the command-line tool: exit code and message.
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.sh)
set(DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(EX ${PROJECT_SOURCE_DIR}/examples)
set(CLI $<TARGET_FILE:underact_cli>)
function(cli_test name code regex)
  add_test(NAME cli.${name} COMMAND bash ${EXPECT} ${code} "${regex}" ${CLI} ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli;bad_input" ENVIRONMENT UNDERACT_NO_PLOTS=1)
endfunction()
cli_test(check_acroboter 0 "n \\(coordinates\\) +7.*m \\(constraints\\) +1.*l \\(inputs\\) +4.*degrees of freedom +6.*under-actuation +2" check ${EX}/acroboter_planar.yaml)
cli_test(check_crane 0 "under-actuation +1" check ${EX}/overhead_crane.yaml)
cli_test(malformed_yaml 2 "malformed.yaml:5: .*malformed YAML" check ${DATA}/bad/malformed.yaml)
cli_test(unknown_kind 2 "unknown_kind.yaml:9: field 'elements\\[1\\].kind': unknown element kind 'spring'" check ${DATA}/bad/unknown_kind.yaml)
cli_test(missing_field 2 "missing_field.yaml:5: field 'elements\\[0\\].coordinates': missing required field" check ${DATA}/bad/missing_field.yaml)
cli_test(mistyped_field 2 "mistyped_field.yaml:6: field 'elements\\[0\\].mass': not a number" check ${DATA}/bad/mistyped_field.yaml)
cli_test(negative_mass 2 "negative_mass.yaml:6: field 'elements\\[0\\].mass': mass must not be negative" check ${DATA}/bad/negative_mass.yaml)
cli_test(zero_length_link 2 "zero_length_link.yaml:10: field 'elements\\[2\\].length': link length must be positive" check ${DATA}/bad/zero_length_link.yaml)
cli_test(cable_same_point 2 "cable_same_point.yaml:9: field 'elements\\[2\\].points': the two end points are the same point 'A'" check ${DATA}/bad/cable_same_point.yaml)
cli_test(cable_coincident 2 "cable_coincident.yaml:7: field 'elements\\[2\\]': the end points 'A' and 'B' coincide" check ${DATA}/bad/cable_coincident.yaml)
cli_test(csv_wrong_column 2 "wrong_columns.csv:1: field 'F9': unknown input column" simulate-open ${EX}/acroboter_planar.yaml --inputs ${DATA}/bad/wrong_columns.csv -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/wrong_columns)
cli_test(csv_bad_number 2 "bad_number.csv:3: field 'F2': not a finite number: 'abc'" simulate-open ${EX}/acroboter_planar.yaml --inputs ${DATA}/bad/bad_number.csv -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/bad_number)
cli_test(sparse_needs_full 2 "sparse_partitioned.yaml:13: field .controller.newton.linear_solver.: the sparse linear solver needs formulation: full" simulate ${DATA}/bad/sparse_partitioned.yaml -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/sparse_partitioned)
cli_test(missing_file 2 "no_such_file.yaml: cannot open file" check ${DATA}/bad/no_such_file.yaml)
cli_test(slack_cable_keeps_results 1 "cable 'F2' is given tension -1.* at t = 0.03" simulate-open ${EX}/acroboter_planar.yaml --inputs ${DATA}/slack_inputs.csv -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/slack)
add_test(NAME cli.slack_cable_partial_csv COMMAND bash -c "test $(wc -l < ${CMAKE_CURRENT_BINARY_DIR}/cli_out/slack/timeseries.csv) -eq 5 && grep -q '\"status\": \"slack_cable\"' ${CMAKE_CURRENT_BINARY_DIR}/cli_out/slack/summary.json")
set_tests_properties(cli.slack_cable_partial_csv PROPERTIES DEPENDS cli.slack_cable_keeps_results LABELS "cli")

# A downstream project builds against the installed package with find_package(underact).
add_test(NAME install.find_package_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer_work)
set_tests_properties(install.find_package_consumer PROPERTIES LABELS "install" TIMEOUT 600)

# Closed-form scenarios end to end (plots skipped: they are checked by the README commands).
set(CF_OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
add_test(NAME scenario.rectangle_experiment COMMAND ${CMAKE_COMMAND} -E env UNDERACT_NO_PLOTS=1
  ${CLI} closed-form ${EX}/rectangle_experiment.yaml -o ${CF_OUT}/rectangle)
add_test(NAME scenario.rectangle_summary COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py
  ${CF_OUT}/rectangle/summary.json
  "s['status'] == 'ok'"
  "s['sixth_degree']['path_continuity_at_corners'] == 2"
  "s['c4']['path_continuity_at_corners'] == 4"
  "s['sixth_degree']['single_climber_acceleration_jump_max'] > 1e-2"
  "s['c4']['single_climber_acceleration_jump_max'] < 1e-9"
  "s['c6']['double_climber_acceleration_jump_max'] < 1e-9"
  "s['c6']['open_loop_feedforward_double']['deviation_max_m'] < 1e-8"
  "max(s[k]['open_loop_feedforward_' + f]['deviation_max_m'] for k in ('sixth_degree', 'c4') for f in ('single', 'double')) < 0.06")
set_tests_properties(scenario.rectangle_summary PROPERTIES DEPENDS scenario.rectangle_experiment)
# the longest scenario (six 12.5 s plant runs): skipped under the sanitizers (scripts/test.sh)
set_tests_properties(scenario.rectangle_experiment scenario.rectangle_summary PROPERTIES LABELS slow)
add_test(NAME scenario.pendulum_fig3 COMMAND ${CMAKE_COMMAND} -E env UNDERACT_NO_PLOTS=1
  ${CLI} closed-form ${EX}/pendulum_fig3.yaml -o ${CF_OUT}/fig3)
add_test(NAME scenario.pendulum_fig3_summary COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py
  ${CF_OUT}/fig3/summary.json "s['status'] == 'ok'" "s['path']['single_vs_double_x_cu_abs_max'] > 0")
set_tests_properties(scenario.pendulum_fig3_summary PROPERTIES DEPENDS scenario.pendulum_fig3)
cli_test(closed_form_slack 1 "single pendulum: a cable would go slack at t = 0.5 s" closed-form ${DATA}/bad/slack_path.yaml -o ${CF_OUT}/closed_form_slack)
cli_test(bad_trajectory_kind 2 "bad_trajectory.yaml:7: field 'closed_form.path.x.kind': unknown trajectory kind 'spline'" closed-form ${DATA}/bad/bad_trajectory.yaml -o ${CF_OUT}/bad)

# The Section 6 scenario end to end: the SPEC section 5 figures from the tool's own summary.
# Tolerances are the SPEC's; the values reached are quoted in the issue notes.
add_test(NAME scenario.acroboter_simulate COMMAND ${CMAKE_COMMAND} -E env UNDERACT_NO_PLOTS=1
  ${CLI} simulate ${EX}/acroboter_planar.yaml -o ${CF_OUT}/acroboter)
add_test(NAME scenario.acroboter_spec_figures COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py
  ${CF_OUT}/acroboter/summary.json
  "s['status'] == 'ok'"
  "abs(s['t_end'] - 12) < 1e-9"
  "s['constraint_violation_max_after_1s'] < 1e-10"
  "s['cable_tension_min'] > 20"
  "s['input_abs_max']['F_L'] < 10"
  "s['output_error_abs_max_last_1s']['z'] < 1e-3"
  "s['output_error_abs_max_last_1s']['x'] < 1e-3"
  "s['output_error_abs_max']['tilt'] < 5e-3"
  "s['newton_iterations_max'] <= 20")
set_tests_properties(scenario.acroboter_spec_figures PROPERTIES DEPENDS scenario.acroboter_simulate)
cli_test(paper_gains_diverge 1 "diverged at t = [0-9.]+ s: max \\|q - q\\^d\\|" simulate ${EX}/acroboter_planar_paper_gains.yaml -o ${CF_OUT}/paper_gains)
add_test(NAME cli.paper_gains_partial_results COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py
  ${CF_OUT}/paper_gains/summary.json "s['status_code'] == 'diverged'" "2 < s['t_end'] < 12" "s['steps'] > 100")
set_tests_properties(cli.paper_gains_partial_results PROPERTIES DEPENDS cli.paper_gains_diverge)
cli_test(stability_default 0 "spectral radius 0\\.9[0-9]+: asymptotically stable" stability ${EX}/acroboter_planar.yaml)
cli_test(stability_paper_gains 0 "spectral radius 1\\.[0-9]+: UNSTABLE.*moves most: z[34] \\(1\\.00\\), z[34] \\(1\\.00, [+-]180 deg\\)" stability ${EX}/acroboter_planar_paper_gains.yaml)
cli_test(simulate_slack_cable 1 "cable 'F[123]' would need tension -[0-9.e-]+ N <= 0 at t = 0.4 s: cables only pull" simulate ${DATA}/slack_scenario.yaml -o ${CF_OUT}/slack_sim)
add_test(NAME cli.simulate_slack_partial_results COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py
  ${CF_OUT}/slack_sim/summary.json "s['status_code'] == 'slack_cable'" "s['steps'] == 40"
  "sum(1 for _ in open('${CF_OUT}/slack_sim/timeseries.csv')) == 42")
set_tests_properties(cli.simulate_slack_partial_results PROPERTIES DEPENDS cli.simulate_slack_cable)
add_test(NAME scenario.crane_inverse_full COMMAND ${CMAKE_COMMAND} -E env UNDERACT_NO_PLOTS=1
  ${CLI} inverse ${EX}/overhead_crane.yaml -o ${CF_OUT}/crane)
add_test(NAME scenario.crane_inverse_summary COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py
  ${CF_OUT}/crane/summary.json "s['status'] == 'ok'" "s['formulation'] == 'full'" "s['steps'] == 600")
set_tests_properties(scenario.crane_inverse_summary PROPERTIES DEPENDS scenario.crane_inverse_full)
add_test(NAME scenario.acroboter_inverse COMMAND ${CMAKE_COMMAND} -E env UNDERACT_NO_PLOTS=1
  ${CLI} inverse ${EX}/acroboter_planar.yaml -o ${CF_OUT}/acroboter_inverse)
add_test(NAME scenario.acroboter_inverse_summary COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py
  ${CF_OUT}/acroboter_inverse/summary.json "s['status'] == 'ok'"
  "s['climber_vs_double_pendulum_closed_form_abs_max'] < 2.5e-3" "s['input_abs_max']['F_L'] < 10")
set_tests_properties(scenario.acroboter_inverse_summary PROPERTIES DEPENDS scenario.acroboter_inverse)

# The hostile-input suite (tests/hostile/cases.py, docs/reliability.md): one CTest test per case,
# listed when CMake configures.
set(HOSTILE ${CMAKE_CURRENT_SOURCE_DIR}/hostile)
if(EXISTS /usr/bin/python3)
  execute_process(COMMAND /usr/bin/python3 ${HOSTILE}/run.py ${CLI} --list
    OUTPUT_VARIABLE hostile_cases RESULT_VARIABLE hostile_rc OUTPUT_STRIP_TRAILING_WHITESPACE)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HOSTILE}/cases.py ${HOSTILE}/run.py)
  if(NOT hostile_rc EQUAL 0)
    message(FATAL_ERROR "tests/hostile/run.py --list failed")
  endif()
  string(REPLACE "\n" ";" hostile_cases "${hostile_cases}")
  foreach(c IN LISTS hostile_cases)
    add_test(NAME hostile.${c} COMMAND /usr/bin/python3 ${HOSTILE}/run.py ${CLI} --case ${c})
    set_tests_properties(hostile.${c} PROPERTIES LABELS "hostile;bad_input" TIMEOUT 300)
    if(UNDERACT_SANITIZE)
      set_tests_properties(hostile.${c} PROPERTIES ENVIRONMENT UNDERACT_SANITIZED=1)
    endif()
  endforeach()
endif()
