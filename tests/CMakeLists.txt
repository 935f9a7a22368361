find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(underact_tests
  test_elements.cpp
  test_error_left.cpp
  test_forces.cpp
  test_joints.cpp
  test_sketch.cpp
  test_layout.cpp
  test_benchmarks.cpp
  test_spatial.cpp
  test_spatial_control.cpp
  test_linear_expr.cpp
  test_simulator.cpp
  test_acroboter.cpp
  test_crane.cpp
  test_bad_input.cpp
  test_trajectory.cpp
  test_closed_form.cpp
  test_controller_state.cpp
  test_inverse_dynamics.cpp
  test_discretisation.cpp
  test_gain_design.cpp
  test_lqr.cpp
  test_parametric_model.cpp
  test_runs.cpp
  test_vocabulary.cpp
  test_budget.cpp
  test_error_estimate.cpp
  test_path_stability.cpp
  test_path_lqr.cpp
  test_feedforward_recursion.cpp
  test_plant.cpp
  test_integral.cpp
  test_family_lqr.cpp
  test_feasibility.cpp
  test_saturation.cpp
  test_equilibrium.cpp
  test_zero_dynamics.cpp
  test_bounded_inverse.cpp
  test_slung_load_quadrotor.cpp
  test_trajectory_kinds.cpp
  test_path_governor.cpp
  test_sparse_rows.cpp
  test_equilibration.cpp
  test_lu_substitution.cpp
  test_sparse_lu.cpp
  test_newton_convergence.cpp
  test_spread_refresh.cpp
)
target_link_libraries(underact_tests PRIVATE underact::underact GTest::gtest_main)
target_compile_options(underact_tests PRIVATE ${UNDERACT_WARNINGS})
target_include_directories(underact_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench  # fleet.hpp
  ${PROJECT_SOURCE_DIR}/examples/cpp)  # own_plant.hpp
target_compile_definitions(underact_tests PRIVATE
  UNDERACT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  UNDERACT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  UNDERACT_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
gtest_discover_tests(underact_tests DISCOVERY_TIMEOUT 60)

# MuJoCo as a plant: only in a build that has it.
if(UNDERACT_HAVE_MUJOCO)
  target_sources(underact_tests PRIVATE test_mujoco.cpp)
endif()

# The spatial robot from 10 ms to 1 ms: long runs, a binary of its own labelled slow (the
# default build runs it, the sanitizer build leaves it out).
add_executable(underact_kilohertz_tests test_kilohertz.cpp)
target_link_libraries(underact_kilohertz_tests PRIVATE underact::underact GTest::gtest_main)
target_compile_options(underact_kilohertz_tests PRIVATE ${UNDERACT_WARNINGS})
target_compile_definitions(underact_kilohertz_tests PRIVATE
  UNDERACT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  UNDERACT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(underact_kilohertz_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow)

# The allocation fence (a separate binary: it interposes malloc). It counts allocations with
# its own malloc where there are no sanitizers (which bring their own allocator), and uses
# Eigen's EIGEN_RUNTIME_NO_MALLOC assertion where UNDERACT_EIGEN_MALLOC_CHECK is on (the dev and
# asan presets); a sanitizer build without the latter has no fence and leaves it out.
if(UNDERACT_EIGEN_MALLOC_CHECK OR NOT UNDERACT_SANITIZE)
  add_executable(underact_alloc_tests test_allocation.cpp)
  target_link_libraries(underact_alloc_tests PRIVATE underact::underact GTest::gtest_main)
  target_compile_definitions(underact_alloc_tests PRIVATE
    UNDERACT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
    UNDERACT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    $<$<NOT:$<BOOL:${UNDERACT_SANITIZE}>>:UNDERACT_COUNT_MALLOC>)
  gtest_discover_tests(underact_alloc_tests DISCOVERY_TIMEOUT 60)
else()
  message(STATUS "underact: the allocation tests under the sanitizers need "
                 "-DUNDERACT_EIGEN_MALLOC_CHECK=ON (the asan preset); left out")
endif()

# End-to-end checks of the command-line tool: exit code and message. Every command that writes
# results gets a directory of its own under cli_out/, emptied before it runs (cli_expect.sh
# --fresh DIR), and the tests that read its results require it as a fixture: they run only
# after it, and a stale file from an earlier build can never pass for a fresh one.
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.sh)
set(DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(EX ${PROJECT_SOURCE_DIR}/examples)
set(CLI $<TARGET_FILE:underact_cli>)
set(OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
set(CHECK /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py)
# cli_test(NAME EXIT_CODE REGEX ARGS...): runs the CLI in a fresh OUT/NAME (its -o, if any,
# points there), requires the exit code and a match of the output; it sets up fixture NAME.
function(cli_test name code regex)
  add_test(NAME cli.${name} COMMAND bash ${EXPECT} --fresh ${OUT}/${name} ${code} "${regex}" ${CLI} ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli;bad_input" ENVIRONMENT UNDERACT_NO_PLOTS=1
    FIXTURES_SETUP ${name})
endfunction()
# check_test(NAME FIXTURE COMMAND...): reads what the fixture's command wrote.
function(check_test name fixture)
  add_test(NAME ${name} COMMAND ${ARGN})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED ${fixture} LABELS cli)
endfunction()

cli_test(check_acroboter 0 "n \\(coordinates\\) +7.*m \\(constraints\\) +1.*l \\(inputs\\) +4.*degrees of freedom +6.*under-actuation +2" check ${EX}/acroboter_planar.yaml)
cli_test(check_crane 0 "under-actuation +1" check ${EX}/overhead_crane.yaml)
cli_test(check_cart_pole_served 0 "largest: radius 0.92.*stable: the feedforward" check ${EX}/cart_pole_hanging.yaml)
cli_test(check_cart_pole_not_served 1 "UNSTABLE: the feedforward amplifies its own errors.*not served at dt = 0.001 s" check ${EX}/cart_pole_inverted.yaml --dt 0.001)
# what the method differences, and the layout that defeats a choice of coordinates
# The trajectories users have (docs/trajectories.md): a figure-eight from hover (sine-based), a
# waypoint path for the spatial ACROBOTER (its climber against the double pendulum's closed form
# along the same splines), a planner's samples fitted with the fit's residual reported
cli_test(check_figure_eight 0 "stable: the feedforward.*error estimate: every row vouched for" check ${EX}/quadrotor_figure_eight.yaml)
cli_test(check_spatial_waypoints 0 "task output 'x': a spline of degree 7 \\(C6\\) on 10 knot intervals through 5 waypoints.*along the task \\(their rests at 9 instants, t = 0 .. 12 s\\): flat.*error estimate: every row vouched for" check ${EX}/acroboter_spatial_waypoints.yaml)
cli_test(inverse_spatial_waypoints 0 "wrote" inverse ${EX}/acroboter_spatial_waypoints.yaml -o ${OUT}/inverse_spatial_waypoints)
check_test(scenario.spatial_waypoints_climber inverse_spatial_waypoints ${CHECK} ${OUT}/inverse_spatial_waypoints/summary.json
  "s['status'] == 'ok'" "s['climber_vs_double_pendulum_closed_form_abs_max'] < 1e-4")
cli_test(check_sampled_reference 0 "task output 'x_load': a spline of degree 7 \\(C6\\) on 30 knot intervals fitted to 301 samples of crane_plan.csv, column x_load: the largest residual [0-9.]+e-0[78] at t = [0-9.]+ s.*error estimate: every row vouched for" check ${DATA}/sampled/crane_sampled.yaml)
cli_test(inverse_figure_eight_governed 0 "wrote" inverse ${DATA}/figure_eight_governed.yaml -o ${OUT}/inverse_figure_eight_governed)
check_test(scenario.figure_eight_governed inverse_figure_eight_governed ${CHECK} ${OUT}/inverse_figure_eight_governed/summary.json
  "s['status'] == 'ok'" "s['governor']['time_lost'] > 0.5" "s['input_abs_max']['thrust'] <= 6.2")
cli_test(check_choice_unstable 1 "differenced: all but the prescribed .*chosen at the initial positions.*UNSTABLE.*servo_constraints: projected chooses none" check ${DATA}/layouts/quadrotor_axes.yaml)
cli_test(check_projected_served 0 "differenced: no coordinates chosen.*the constraints' rows \\[Phi_q; A_h\\]: condition.*stable: the feedforward.*error estimate: every row vouched for" check ${DATA}/layouts/quadrotor_axes.yaml --servo-constraints projected --discretisation bdf2)
cli_test(inverse_projected_holds 0 "wrote" inverse ${DATA}/layouts/quadrotor_axes.yaml --servo-constraints projected --discretisation bdf2 -o ${OUT}/inverse_projected_holds)
# check says what inverse says at the same options: backward Euler's torques are not vouched for
cli_test(check_projected_backward_euler_not_vouched 1 "stable: the feedforward.*error estimate: NOT VOUCHED FOR: .* the size of 'M_[xy]'" check ${DATA}/layouts/quadrotor_axes.yaml --servo-constraints projected)
cli_test(check_model_refuses_dt 2 "field '--dt': .*acroboter_spatial.yaml' has no task: .*check uses --dt on a scenario's servo problem only" check ${EX}/acroboter_spatial.yaml --dt 0.001)
cli_test(stability_every_needs_along_path 2 "--every requires --along-path" stability ${EX}/acroboter_planar.yaml --every 5)
# a governed scenario's feasibility scales the task (12 s), not the governed run's allowance (13.2 s)
cli_test(feasibility_governed_task_duration 1 "x0.5866.*\\(the task in 20.46 s instead of 12 s" feasibility ${EX}/acroboter_planar_fast.yaml -o ${OUT}/feasibility_governed_task_duration)
check_test(scenario.feasibility_governed_summary feasibility_governed_task_duration ${CHECK} ${OUT}/feasibility_governed_task_duration/feasibility.json
  "s['time_scaling']['scenario_duration'] == 12" "abs(s['time_scaling']['duration'] - 12 / s['time_scaling']['speed']) < 1e-9")
cli_test(feasibility_slow_speed_blames_the_option 2 "field '--speed': at --speed 1e-06, the feedforward would write 1.2e\\+09 rows" feasibility ${EX}/acroboter_planar_fast.yaml --speed 1e-6 -o ${OUT}/feasibility_slow_speed_blames_the_option)
# non-minimum-phase outputs: check names them and the bounded inverse the runs use; inverse
# and simulate report its pre-actuation; the flat bob output of the same cart-pole stays causal
cli_test(check_cart_output_nonminimum_phase 0 "along the task.*: non-minimum phase.*eigenvalues at t = 0 s: 4.429, -4.429 1/s.*they move x_b.*the runs use the bounded inverse.*the robot moves from t = 0.46 s, 0.55 s before the outputs" check ${EX}/cart_pole_cart_output.yaml)
cli_test(inverse_cart_output_bounded 0 "bounded inverse \\(non-minimum-phase outputs, internal dynamics growing at 4.429.* 1/s\\): over t = -3.67 .. 7.67 s; the robot moves from t = 0.46 s" inverse ${EX}/cart_pole_cart_output.yaml -o ${OUT}/inverse_cart_output_bounded)
cli_test(check_bob_output_flat 0 "along the task.*: flat" check ${EX}/cart_pole_inverted.yaml)
# check says what inverse says at the same options: the quadrotor's torques with BDF2 at 1 ms are
# vouched for (the frozen radius above 1 bounds the growth from above only; the run measures
# it), at 0.5 ms the positions' round-off through four differences makes them wrong, and both say
# so (exit 1)
cli_test(check_quadrotor_1ms_bdf2_served 0 "the bound exceeds tenfold.*vouches for every row.*served: .*error estimate: every row vouched for" check ${EX}/quadrotor_slung_load.yaml --dt 0.001 --discretisation bdf2)
cli_test(inverse_quadrotor_1ms_bdf2_vouched 0 "wrote" inverse ${EX}/quadrotor_slung_load.yaml --dt 0.001 --discretisation bdf2 -o ${OUT}/inverse_quadrotor_1ms_bdf2_vouched)
cli_test(check_quadrotor_half_ms_bdf2_unstable 1 "UNSTABLE" check ${EX}/quadrotor_slung_load.yaml --dt 0.0005 --discretisation bdf2)
cli_test(inverse_quadrotor_half_ms_bdf2_flagged 1 "not vouched for .* the size of 'M_[xyz]'" inverse ${EX}/quadrotor_slung_load.yaml --dt 0.0005 --discretisation bdf2 -o ${OUT}/inverse_quadrotor_half_ms_bdf2_flagged)
cli_test(check_benchmarks_forces 0 "force elements +2: k12, k23" check ${EX}/mass_spring_chain.yaml)
cli_test(check_tower_crane 0 "m \\(constraints\\) +8.*degrees of freedom +5.*stable: the feedforward" check ${EX}/tower_crane.yaml)
cli_test(malformed_yaml 2 "malformed.yaml:5: .*malformed YAML" check ${DATA}/bad/malformed.yaml)
cli_test(unknown_kind 2 "unknown_kind.yaml:9: field 'elements\\[1\\].kind': unknown element kind 'bungee'" check ${DATA}/bad/unknown_kind.yaml)
cli_test(missing_field 2 "missing_field.yaml:5: field 'elements\\[0\\].coordinates': missing required field" check ${DATA}/bad/missing_field.yaml)
cli_test(mistyped_field 2 "mistyped_field.yaml:6: field 'elements\\[0\\].mass': not a number" check ${DATA}/bad/mistyped_field.yaml)
cli_test(negative_mass 2 "negative_mass.yaml:6: field 'elements\\[0\\].mass': mass must not be negative" check ${DATA}/bad/negative_mass.yaml)
cli_test(zero_length_link 2 "zero_length_link.yaml:10: field 'elements\\[2\\].length': link length must be positive" check ${DATA}/bad/zero_length_link.yaml)
cli_test(cable_same_point 2 "cable_same_point.yaml:9: field 'elements\\[2\\].points': the two end points are the same point 'A'" check ${DATA}/bad/cable_same_point.yaml)
cli_test(cable_coincident 2 "cable_coincident.yaml:7: field 'elements\\[2\\]': the end points 'A' and 'B' coincide" check ${DATA}/bad/cable_coincident.yaml)
cli_test(csv_wrong_column 2 "wrong_columns.csv:1: field 'F9': unknown input column" simulate-open ${EX}/acroboter_planar.yaml --inputs ${DATA}/bad/wrong_columns.csv -o ${OUT}/csv_wrong_column)
cli_test(csv_bad_number 2 "bad_number.csv:3: field 'F2': not a finite number: 'abc'" simulate-open ${EX}/acroboter_planar.yaml --inputs ${DATA}/bad/bad_number.csv -o ${OUT}/csv_bad_number)
cli_test(sparse_needs_full 2 "sparse_partitioned.yaml:13: field .controller.newton.linear_solver.: the sparse linear solver needs formulation: full" simulate ${DATA}/bad/sparse_partitioned.yaml -o ${OUT}/sparse_needs_full)
cli_test(missing_file 2 "bad/no_such_file.yaml: cannot open file \\(No such file or directory\\)" check ${DATA}/bad/no_such_file.yaml)
cli_test(slack_cable_keeps_results 1 "cable 'F2' is given tension -1.* at t = 0.03" simulate-open ${EX}/acroboter_planar.yaml --inputs ${DATA}/slack_inputs.csv -o ${OUT}/slack_cable_keeps_results)
check_test(cli.slack_cable_partial_csv slack_cable_keeps_results bash -c "test $(wc -l < ${OUT}/slack_cable_keeps_results/timeseries.csv) -eq 5 && grep -q '\"status\": \"slack_cable\"' ${OUT}/slack_cable_keeps_results/summary.json")
# plots for any model, and a plotting failure's own cause: the quadrotor's paths and time series
# (names from the run); a script that fails prints its error, not a guess
cli_test(plots_any_model 0 "wrote .*paths.png.*wrote .*timeseries.png" simulate ${EX}/quadrotor_slung_load.yaml -o ${OUT}/plots_any_model)
set_tests_properties(cli.plots_any_model PROPERTIES ENVIRONMENT UNDERACT_NO_PLOTS=0)
cli_test(plot_failure_says_why 0 "plotting failed: plot_spatial.py exited with status 1, saying:.*looking for p:x.*KeyError: 'p:x'.*the CSV results are complete" simulate ${EX}/quadrotor_slung_load.yaml -o ${OUT}/plot_failure_says_why)
set_tests_properties(cli.plot_failure_says_why PROPERTIES ENVIRONMENT "UNDERACT_NO_PLOTS=0;UNDERACT_SCRIPTS_DIR=${DATA}/failing_scripts")
# the replay page: written for a stopped run too; `view` writes it again for a run folder, names
# what is missing, and takes the model from --model for a folder without scene.json
check_test(cli.slack_cable_scene slack_cable_keeps_results bash -c "grep -q '\"model\":\"acroboter_planar\"' ${OUT}/slack_cable_keeps_results/scene.json")
cli_test(view_not_a_folder 2 "field 'RUN_DIR': not a run folder .*no_such_dir" view ${DATA}/bad/no_such_dir)
cli_test(view_no_csv 2 "field 'RUN_DIR': .*holds no timeseries.csv" view ${DATA}/bad)
set(VIEW_COPY ${OUT}/view_copy)
check_test(cli.view_without_scene slack_cable_keeps_results bash -c "rm -rf ${VIEW_COPY} && cp -r ${OUT}/slack_cable_keeps_results ${VIEW_COPY} && rm ${VIEW_COPY}/scene.json && ${CLI} view ${VIEW_COPY} 2>&1 | grep -q 'holds no scene.json.*give the run.s model or scenario file with --model' && test ! -e ${VIEW_COPY}/scene.json")
check_test(cli.view_bad_scene slack_cable_keeps_results bash -c "rm -rf ${VIEW_COPY}_bad && cp -r ${OUT}/slack_cable_keeps_results ${VIEW_COPY}_bad && echo '{' > ${VIEW_COPY}_bad/scene.json; ${CLI} view ${VIEW_COPY}_bad; test $? -eq 2 && ${CLI} view ${VIEW_COPY}_bad 2>&1 | grep -q 'scene.json: not a scene description'")
if(UNDERACT_HAVE_VIEW)  # the page's script built
check_test(cli.view_with_model slack_cable_keeps_results bash -c "rm -rf ${VIEW_COPY}_model && cp -r ${OUT}/slack_cable_keeps_results ${VIEW_COPY}_model && rm ${VIEW_COPY}_model/scene.json ${VIEW_COPY}_model/view.html && ${CLI} view ${VIEW_COPY}_model --model ${EX}/acroboter_planar.yaml | grep -q 'wrote .*view.html' && test -s ${VIEW_COPY}_model/scene.json")
endif()

# A small robustness sweep end to end: both gain sets on the same 8 draws; the scenario's gains
# survive every draw of the example's section (500 of 500 in docs/control.md).
cli_test(sweep_small 0 "runs to the end \\(success rate\\) +8 \\(100 %\\)" sweep ${EX}/acroboter_planar.yaml --runs 8 -o ${OUT}/sweep_small)
check_test(scenario.sweep_small_summary sweep_small ${CHECK} ${OUT}/sweep_small/summary.json
  "s['runs'] == 8" "s['gains']['scenario']['success_rate'] == 1.0"
  "0 < s['gains']['scenario']['output_error_peak']['x']['median'] < 0.1"
  "s['gains']['scenario']['tension_min']['min'] > 0")
check_test(cli.sweep_small_rows sweep_small bash -c "test $(wc -l < ${OUT}/sweep_small/runs_scenario.csv) -eq 9")

# The layers drawn in docs/architecture.md against every include of the library.
add_test(NAME architecture.layers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.py ${PROJECT_SOURCE_DIR})

# Every mutation patch still applies to the sources (a stale one is a check lost).
add_test(NAME mutations.apply
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_mutations_apply.py ${PROJECT_SOURCE_DIR})
set_tests_properties(mutations.apply PROPERTIES SKIP_RETURN_CODE 77)

# A downstream project builds against the installed package with find_package(underact).
add_test(NAME install.find_package_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer_work)
set_tests_properties(install.find_package_consumer PROPERTIES LABELS "install" TIMEOUT 600)
# underact inside another project (add_subdirectory, FetchContent): the library target only,
# no tests and no CLI (configure only: the build is the find_package consumer's)
add_test(NAME subproject.add_subdirectory_consumer
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/consumer_subdirectory
          -B ${CMAKE_CURRENT_BINARY_DIR}/consumer_subdirectory_work -DUNDERACT_SOURCE=${PROJECT_SOURCE_DIR})
set_tests_properties(subproject.add_subdirectory_consumer PROPERTIES
  PASS_REGULAR_EXPRESSION "underact as a subproject: the library only" TIMEOUT 120)

# Closed-form scenarios end to end (plots skipped: they are checked by the README commands).
cli_test(rectangle_experiment 0 "wrote" closed-form ${EX}/rectangle_experiment.yaml -o ${OUT}/rectangle_experiment)
check_test(scenario.rectangle_summary rectangle_experiment ${CHECK} ${OUT}/rectangle_experiment/summary.json
  "s['status'] == 'ok'"
  "s['sixth_degree']['path_continuity_at_corners'] == 2"
  "s['c4']['path_continuity_at_corners'] == 4"
  "s['sixth_degree']['single_climber_acceleration_jump_max'] > 1e-2"
  "s['c4']['single_climber_acceleration_jump_max'] < 1e-9"
  "s['c6']['double_climber_acceleration_jump_max'] < 1e-9"
  "s['c6']['open_loop_feedforward_double']['deviation_max_m'] < 1e-8"
  "max(s[k]['open_loop_feedforward_' + f]['deviation_max_m'] for k in ('sixth_degree', 'c4') for f in ('single', 'double')) < 0.06")
# the longest scenario (six 12.5 s plant runs): skipped under the sanitizers (scripts/test.sh)
set_tests_properties(cli.rectangle_experiment scenario.rectangle_summary PROPERTIES LABELS slow)
cli_test(pendulum_fig3 0 "wrote" closed-form ${EX}/pendulum_fig3.yaml -o ${OUT}/pendulum_fig3)
check_test(scenario.pendulum_fig3_summary pendulum_fig3 ${CHECK} ${OUT}/pendulum_fig3/summary.json
  "s['status'] == 'ok'" "s['path']['corners'] == 2" "s['path']['path_continuity_at_corners'] == 2")
# the closed forms against Newton's law, by finite differences of the CSV (the path's corners at
# t0 = 0.5 s and t1 = 3.5 s of examples/pendulum_fig3.yaml; m_su 5 kg, m_cc 0.5 kg, g 9.81)
check_test(scenario.pendulum_fig3_newton pendulum_fig3 /usr/bin/python3
  ${CMAKE_CURRENT_SOURCE_DIR}/check_closed_form_csv.py ${OUT}/pendulum_fig3/closed_form.csv 5 0.5 9.81 0.5,3.5)
cli_test(closed_form_slack 1 "single pendulum: a cable would go slack at t = 0.5 s" closed-form ${DATA}/bad/slack_path.yaml -o ${OUT}/closed_form_slack)
cli_test(bad_trajectory_kind 2 "bad_trajectory.yaml:7: field 'closed_form.path.x.kind': unknown trajectory kind 'spline'" closed-form ${DATA}/bad/bad_trajectory.yaml -o ${OUT}/bad_trajectory_kind)

# The Section 6 scenario end to end: the figures it must reach (docs/assumptions.md, "The
# figures the Section 6 run is held to") from the tool's own summary; the values reached are in
# docs/control.md.
cli_test(acroboter_simulate 0 "wrote" simulate ${EX}/acroboter_planar.yaml -o ${OUT}/acroboter_simulate)
check_test(scenario.acroboter_spec_figures acroboter_simulate ${CHECK} ${OUT}/acroboter_simulate/summary.json
  "s['status'] == 'ok'"
  "abs(s['t_end'] - 12) < 1e-9"
  "s['constraint_violation_max_after_1s'] < 1e-10"
  "s['cable_tension_min'] > 20"
  "s['input_abs_max']['F_L'] < 10"
  "s['output_error_abs_max_last_1s']['z'] < 1e-3"
  "s['output_error_abs_max_last_1s']['x'] < 1e-3"
  "s['output_error_abs_max']['tilt'] < 5e-3"
  "s['newton_iterations_max'] <= 20")
cli_test(paper_gains_diverge 1 "diverged at t = [0-9.]+ s: max \\|q - q\\^d\\|" simulate ${EX}/acroboter_planar_paper_gains.yaml -o ${OUT}/paper_gains_diverge)
check_test(cli.paper_gains_partial_results paper_gains_diverge ${CHECK} ${OUT}/paper_gains_diverge/summary.json
  "s['status'] == 'diverged'" "2 < s['t_end'] < 12" "s['steps'] > 100")
cli_test(stability_default 0 "spectral radius 0\\.9[0-9]+: asymptotically stable" stability ${EX}/acroboter_planar.yaml)
cli_test(stability_paper_gains 0 "spectral radius 1\\.[0-9]+: UNSTABLE.*moves most: z[34] \\(1\\.00\\), z[34] \\(1\\.00, [+-]180 deg\\)" stability ${EX}/acroboter_planar_paper_gains.yaml)
cli_test(simulate_slack_cable 1 "cable 'F[123]' would need tension -[0-9.e-]+ N <= 0 at t = 0.4 s: cables only pull" simulate ${DATA}/slack_scenario.yaml -o ${OUT}/simulate_slack_cable)
check_test(cli.simulate_slack_partial_results simulate_slack_cable ${CHECK} ${OUT}/simulate_slack_cable/summary.json
  "s['status'] == 'slack_cable'" "s['steps'] == 40"
  "sum(1 for _ in open('${OUT}/simulate_slack_cable/timeseries.csv')) == 42")
# the position-level servo constraints (43), whose difference equations the check below writes out
cli_test(crane_inverse 0 "wrote" inverse ${EX}/overhead_crane.yaml --servo-constraints position -o ${OUT}/crane_inverse)
cli_test(crane_inverse_default 0 "wrote" inverse ${EX}/overhead_crane.yaml -o ${OUT}/crane_inverse_default)
check_test(scenario.crane_inverse_default_projected crane_inverse_default ${CHECK} ${OUT}/crane_inverse_default/summary.json
  "s['status'] == 'ok'" "s['servo_constraints'] == 'projected'")
# Simplified Newton from the extrapolated warm start: a correct Newton matrix contracts each
# update by at least reuse_contraction = 0.2 or is refreshed, so the 1e-6 step tolerance is met
# within a handful of updates (a wrong block or sign of the matrix slows or stops that).
check_test(scenario.crane_inverse_summary crane_inverse ${CHECK} ${OUT}/crane_inverse/summary.json
  "s['status'] == 'ok'" "s['formulation'] == 'full'" "s['steps'] == 600"
  "s['newton_iterations_max'] <= 6" "s['newton_matrices_per_step'] < 0.5")
# the discretisation chosen on the command line, with its default servo-constraint treatment
cli_test(crane_inverse_bdf2 0 "wrote" inverse ${EX}/overhead_crane.yaml --discretisation bdf2 --dt 0.005 -o ${OUT}/crane_inverse_bdf2)
check_test(scenario.crane_inverse_bdf2_summary crane_inverse_bdf2 ${CHECK} ${OUT}/crane_inverse_bdf2/summary.json
  "s['status'] == 'ok'" "s['discretisation'] == 'bdf2'" "s['servo_constraints'] == 'projected'"
  "s['steps'] == 1200")
cli_test(inverse_bad_discretisation 2 "field '--discretisation': must be backward_euler, bdf2 or bdf3" inverse ${EX}/overhead_crane.yaml --discretisation rk4 -o ${OUT}/inverse_bad_discretisation)
# the equations of motion of the crane, written out independently (examples/overhead_crane.yaml:
# m_t 5 kg, J_d 0.01 kg m^2, r_d 0.05 m, m_L 2 kg, g 9.81), hold at every step
check_test(scenario.crane_inverse_newton crane_inverse /usr/bin/python3
  ${CMAKE_CURRENT_SOURCE_DIR}/check_crane_inverse_csv.py ${OUT}/crane_inverse/timeseries.csv 5 0.01 0.05 2 9.81)
cli_test(acroboter_inverse 0 "wrote" inverse ${EX}/acroboter_planar.yaml -o ${OUT}/acroboter_inverse)
check_test(scenario.acroboter_inverse_summary acroboter_inverse ${CHECK} ${OUT}/acroboter_inverse/summary.json "s['status'] == 'ok'"
  "s['climber_vs_double_pendulum_closed_form_abs_max'] < 2.5e-3" "s['input_abs_max']['F_L'] < 10")

# The robust controller on the planar Section 6 family (docs/control.md, "Robust LQR over a family
# of plants"): 500 draws of m_SU +-20 %, m_CC +-50 %, L34 +-5 %, noise and a 0/1-sample delay;
# the targets it is held to (docs/assumptions.md, "The robust scenarios"): every run to the end,
# x and z errors after 3 s at most 1 mm at the median and 3 mm at the 95th percentile, peak
# |F_L| at most 60 N at the median, every cable at 5 N or more throughout. Long: skipped under
# the sanitizers.
cli_test(robust_sweep 0 "wrote" sweep ${EX}/acroboter_planar_robust.yaml -o ${OUT}/robust_sweep)
check_test(scenario.robust_sweep_targets robust_sweep ${CHECK} ${OUT}/robust_sweep/summary.json
  "s['runs'] == 500" "s['gains']['scenario']['succeeded'] == 500"
  "max(s['gains']['scenario']['output_error_peak'][k]['median'] for k in ('x', 'z')) <= 1e-3"
  "max(s['gains']['scenario']['output_error_peak'][k]['p95'] for k in ('x', 'z')) <= 3e-3"
  "s['gains']['scenario']['input_peak']['F_L']['median'] <= 60"
  "s['gains']['scenario']['tension_min']['min'] >= 5")
set_tests_properties(cli.robust_sweep scenario.robust_sweep_targets PROPERTIES LABELS slow)

# Feasibility before the run: the fast planar task leaves |F_L| <= 20 N (exit 1, the results
# written), and the fastest uniform time scaling found is slower than the task as written.
cli_test(governed_planar 0 "governed path: completed at t = [0-9.]+ s .*time lost [0-9.]+ s" simulate ${EX}/acroboter_planar_fast.yaml -o ${OUT}/governed_planar)
cli_test(feasibility_planar 1 "NOT feasible.*fastest uniform time scaling that keeps every input inside its bounds: x0\\.[0-9]+" feasibility ${EX}/acroboter_planar_fast.yaml -o ${OUT}/feasibility_planar)
check_test(scenario.feasibility_planar_summary feasibility_planar ${CHECK} ${OUT}/feasibility_planar/feasibility.json
  "s['feasible'] == False" "s['limits']['F_L']['steps_outside'] > 0"
  "s['limits']['F1']['steps_outside'] == 0" "0 < s['time_scaling']['speed'] < 1"
  "s['time_scaling']['faster_infeasible'] <= 1.001 * s['time_scaling']['speed']"
  "sum(1 for _ in open('${OUT}/feasibility_planar/feedforward_fastest.csv')) > 1201")
cli_test(feasibility_without_limits 2 "field 'limits': bounds no input" feasibility ${EX}/acroboter_planar.yaml -o ${OUT}/feasibility_without_limits)

# The hostile-input suite (tests/hostile/cases.py, docs/reliability.md): one CTest test per case,
# listed when CMake configures.
set(HOSTILE ${CMAKE_CURRENT_SOURCE_DIR}/hostile)
if(EXISTS /usr/bin/python3)
  # the MuJoCo plant's cases only where the build has it
  set(hostile_env UNDERACT_HOSTILE_MUJOCO=0)
  if(UNDERACT_HAVE_MUJOCO)
    set(hostile_env UNDERACT_HOSTILE_MUJOCO=1)
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env ${hostile_env}
    /usr/bin/python3 ${HOSTILE}/run.py ${CLI} --list
    OUTPUT_VARIABLE hostile_cases RESULT_VARIABLE hostile_rc OUTPUT_STRIP_TRAILING_WHITESPACE)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HOSTILE}/cases.py ${HOSTILE}/run.py)
  if(NOT hostile_rc EQUAL 0)
    message(FATAL_ERROR "tests/hostile/run.py --list failed")
  endif()
  string(REPLACE "\n" ";" hostile_cases "${hostile_cases}")
  foreach(c IN LISTS hostile_cases)
    add_test(NAME hostile.${c} COMMAND ${CMAKE_COMMAND} -E env ${hostile_env}
      /usr/bin/python3 ${HOSTILE}/run.py ${CLI} --case ${c})
    set_tests_properties(hostile.${c} PROPERTIES LABELS "hostile;bad_input" TIMEOUT 300)
    if(UNDERACT_SANITIZE)
      set_tests_properties(hostile.${c} PROPERTIES ENVIRONMENT UNDERACT_SANITIZED=1)
    endif()
  endforeach()
  # `check` refuses a case's scenario exactly when `inverse` or `simulate` refuses it: a
  # property of the logic, run outside the sanitizers (label slow), where the 400 whole runs
  # take some 20 s (under ASan, tens of minutes)
  add_test(NAME hostile_agreement COMMAND ${CMAKE_COMMAND} -E env ${hostile_env}
    /usr/bin/python3 ${HOSTILE}/run.py ${CLI} --agree)
  set_tests_properties(hostile_agreement PROPERTIES LABELS "hostile;bad_input;slow" TIMEOUT 900)
endif()

# The README's C++ example: Section 6 built in code (no YAML), compared with the CLI's run of the
# example file, figure by figure.
add_executable(underact_example_section6 ${PROJECT_SOURCE_DIR}/examples/cpp/section6.cpp)
target_link_libraries(underact_example_section6 PRIVATE underact::underact)
target_compile_options(underact_example_section6 PRIVATE ${UNDERACT_WARNINGS})
add_test(NAME examples.cpp_section6
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_cpp_example.py
          $<TARGET_FILE:underact_example_section6> $<TARGET_FILE:underact_cli>
          ${PROJECT_SOURCE_DIR}/examples/acroboter_planar.yaml ${CMAKE_CURRENT_BINARY_DIR}/cpp_example_out)
set_tests_properties(examples.cpp_section6 PROPERTIES
  PASS_REGULAR_EXPRESSION "the C\\+\\+ example equals the CLI's summary")

# A plant of one's own (examples/cpp/own_plant.hpp) in the library's loop and sweep.
add_executable(underact_example_own_plant ${PROJECT_SOURCE_DIR}/examples/cpp/own_plant.cpp)
target_link_libraries(underact_example_own_plant PRIVATE underact::underact)
target_compile_options(underact_example_own_plant PRIVATE ${UNDERACT_WARNINGS})
add_test(NAME examples.cpp_own_plant
  COMMAND underact_example_own_plant ${PROJECT_SOURCE_DIR}/examples/acroboter_planar.yaml)
set_tests_properties(examples.cpp_own_plant PROPERTIES
  PASS_REGULAR_EXPRESSION "sweep of 10 draws .* 10 reach the end")

# The replay pages in headless Chromium: needs the page's script (node and web/node_modules,
# scripts/install_deps.sh) and Debian's chromium.
find_program(UNDERACT_CHROMIUM NAMES chromium chromium-browser)
option(UNDERACT_REQUIRE_BROWSER_TESTS "Fail to configure when the browser tests cannot run" OFF)
if(UNDERACT_BUILD_CLI AND UNDERACT_HAVE_VIEW AND UNDERACT_CHROMIUM
   AND EXISTS ${PROJECT_SOURCE_DIR}/web/node_modules/puppeteer-core)
  add_subdirectory(view)
elseif(UNDERACT_REQUIRE_BROWSER_TESTS)
  message(FATAL_ERROR "underact: the browser tests need node, chromium and web/node_modules "
                      "(bash scripts/install_deps.sh installs them)")
else()
  message(STATUS "underact: browser tests off (no chromium, node or web/node_modules)")
endif()
