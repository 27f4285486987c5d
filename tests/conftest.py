# The test suite's set-up: the slow tier.
"""Test-suite configuration.

- ``slow``: the long simulations (the figures' full runs, the 7-DOF loops), listed in
  :data:`SLOW` by test id. ``pytest -m "not slow"`` (``make test-fast``) leaves them out.
"""

import pytest

import drake_manip  # noqa: F401  (installs the package's cheap template-module lookup first)

# "file::test" (parameters left out) of the tests that take seconds each: whole-figure runs, long
# closed-loop simulations, subprocesses and notebooks; and "file::fixture" of the module fixtures
# that simulate for seconds: every test using one is slow. A name that is not in its file fails
# collection.
SLOW = frozenset([
    "test_actuation.py::test_motor_damping_is_reflected_as_eta_squared_b_m",
    "test_cli.py::test_python_dash_m_and_the_console_script",
    "test_diagram_scripts.py::test_a_script_runs_its_figure",
    "test_energy.py::test_pd_without_gravity_compensation_rests_where_kp_balances_gravity",
    "test_energy.py::test_total_energy_never_increases_under_pd",
    "test_fig_disturbance.py::test_disturbance_is_its_own_signal_not_the_actuation",
    "test_fig_disturbance.py::test_figure_runs_agree_and_name_their_blocks",
    "test_fig_disturbance.py::test_pd_steady_state_error_is_f_dist_over_kp",
    "test_fig_disturbance.py::test_physical_pd_rests_at_x_d_plus_f_dist_over_kp",
    "test_fig_disturbance.py::test_pid_steady_state_error_is_zero",
    "test_fig_independent_pd.py::test_figure_predictions_agree_and_files_are_written",
    "test_fig_joint_space.py::test_figure_predictions_agree_and_files_are_written",
    "test_fig_joint_space.py::test_gear_reduction_numbers_by_hand",
    "test_fig_limits.py::test_flexible_link_rings_near_the_resonance_but_not_below",
    "test_fig_limits.py::test_limit_figures_agree_and_name_their_blocks",
    "test_fig_nonlinear.py::test_figure_run_agrees_and_names_its_blocks",
    "test_fig_nonlinear.py::test_friction_compensated_mass_behaves_as_the_unit_mass",
    "test_fig_nonlinear.py::test_without_beta_the_loop_follows_733_not_the_unit_mass",
    "test_fig_passive.py::test_figure_run_agrees_and_writes_its_files",
    "test_fig_pd.py::test_figure_run_agrees",
    "test_fig_pd.py::test_pd_response_equals_closed_form_722",
    "test_fig_task_space.py::test_figure_predictions_agree_and_files_are_written",
    "test_fig_tracking.py::test_figure_run_agrees_and_names_its_blocks",
    "test_fig_tracking.py::test_initial_error_decays_as_737",
    "test_fig_tracking.py::test_mass_error_and_missing_friction_match_765",
    "test_fig_tracking.py::test_perfect_model_tracks_with_zero_error",
    "test_figure_diagrams.py::test_the_diagram_names_the_systems_of_the_run_diagram",
    "test_figure_registry.py::test_run_figure_writes_its_files",
    "test_friction.py::test_viscous_friction_decays_velocity_exponentially",
    "test_gains.py::test_gain_design_round_trip",
    "test_gains.py::test_pid_is_stable_agrees_with_roots",
    "test_hybrid_force.py::test_sensors_read_the_static_push",
    "test_jacobian_transpose.py::test_seven_dof_energy_never_increases",
    "test_jacobian_transpose.py::test_two_link_energy_decreases_by_the_dissipated_power",
    "test_loop_analysis.py::test_delay_margin_predicts_where_the_simulated_loop_stops_converging",
    "test_loop_analysis.py::test_step_metrics_equal_step_info_of_the_linear_model",
    "test_saturation.py::test_fig7_19_with_omega_100_says_its_actuators_saturated",
    "test_studies_executors.py::test_every_executor_gives_the_serial_table",
    "test_studies_executors.py::test_a_killed_worker_loses_no_run",
    "test_studies_executors.py::test_an_interrupted_study_resumed_equals_one_run_through",
    "test_studies.py::test_unknown_scenario_executor_and_scheduler",
    "test_cli.py::test_demo_exits_1_on_a_disagreement_or_a_failure_and_runs_the_rest",
    "test_cli.py::test_demo_runs_every_figure_prints_the_table_and_writes_the_gallery",
    "test_cli.py::test_run_csv_writes_one_file_per_signal",
    "test_cli.py::test_run_passes_the_options_to_the_figure",
    "test_benchmarks.py::test_interleaved_runs_every_variant_once_per_repetition",
    "test_loop_report.py::test_analyze_text_and_bad_input",
    "test_joint_loops.py::test_joint_space_pid_removes_a_constant_joint_disturbance",
    "test_joint_loops.py::test_delay_and_sampling_options_build_the_blocks_and_keep_the_rest",
    "test_joint_loops.py::test_physical_pd_without_gravity_compensation_rests_where_kp_error_balances_gravity",
    "test_joint_loops.py::test_computed_torque_with_a_constant_disturbance_rests_at_inverse_mhat_kp_times_it",
    "test_anti_windup.py::test_conditional_integration_recovers_sooner_from_a_saturated_start",
    "test_anti_windup.py::test_unsaturated_loop_is_the_plain_pid",
    "test_beta.py::test_mass_spring_damper_with_beta_is_the_unit_mass_loop",
    "test_beta.py::test_without_beta_the_spring_stays_in_the_loop",
    "test_lazy_imports.py::test_a_figure_is_found_by_importing_only_its_own_module",
    "test_cli_quiet.py::test_run_of_a_figure_with_a_3d_replay_prints_no_fontconfig_or_meshcat_line",
    "test_cli_quiet.py::test_diagram_prints_no_fontconfig_line_and_its_png_has_text",
    "test_cli_quiet.py::test_demo_of_one_figure_is_quiet_and_its_table_has_the_criterion_column",
    "test_cli_quiet.py::test_run_suggests_the_zero_padded_name",
    "test_cli_quiet.py::test_options_are_offered_and_taken_exactly_where_a_figure_takes_them",
    "test_discrete_damping.py::test_computed_torque_tracks_the_damped_wrist_at_1khz",
    "test_discrete_damping.py::test_operational_space_control_tracks_the_circle_on_the_damped_wrist_at_1khz",
    "test_loop_report.py::test_analyze_json_has_poles_design_and_margins",
    "test_actuation.py::test_gains_with_reflected_inertia_give_the_designed_response",
    "test_actuation.py::test_gains_without_reflected_inertia_do_not",
    "test_notebooks.py::test_the_notebook_runs",
    "test_operational_space.py::test_each_task_axis_follows_its_own_error_dynamics",
    "test_operational_space.py::test_end_effector_moves_on_a_straight_line",
    "test_operational_space.py::test_posture_target_leaves_the_task_error_unchanged",
    "test_operational_space.py::test_torques_stay_bounded_through_a_singularity",
    "test_readme.py::test_the_python_blocks_run",
    "test_readme.py::test_the_shell_commands_run",
    "test_task_transformation.py::test_damped_resolved_rate_stays_bounded_into_the_singularity",
    "test_cli_catalogue.py::test_the_catalogue_read_from_source_is_the_registry",
    "test_cli_options.py::test_mass_scale_of_fig7_12_sets_the_mass_error_run_to_765",
    "test_cli_options.py::test_mass_scale_of_fig7_19_gives_the_765_motion_of_computed_torque",
    "test_cli_options.py::test_period_of_fig7_13_samples_the_servo_and_keeps_the_rest_error",
    "test_cli_options.py::test_mass_scale_of_fig7_13_scales_the_physical_gain_of_741",
    "test_cli_options.py::test_ki_of_fig7_14_is_the_integral_gain_of_744",
    "test_cli_options.py::test_period_of_fig7_12_samples_the_tracking_servo_with_its_feedforward",
    "test_cli_options.py::test_mass_scale_of_fig7_11_makes_the_compensated_loop_x_dd_s_f_prime",
    "test_cli_options_figures.py::test_mass_scale_of_fig7_15_scales_every_design_and_the_loop_runs_at_omega_sqrt_s",
    "test_cli_options_figures.py::test_period_of_fig7_15_holds_the_pd_force_and_gives_the_exact_sampled_motion",
    "test_cli_options_forces.py::test_mass_scale_of_fig7_20_holds_the_bar_off_its_goal_by_the_gravity_models_error",
    "test_cli_options_forces.py::test_mass_scale_of_fig7_28_moves_the_normal_force_and_the_tangential_error_as_783_predicts",
    "test_cli_options_more.py::test_period_of_fig7_03_holds_each_inverse_kinematics_solution_for_one_period",
    "test_cli_options_more.py::test_mass_scale_of_fig7_21_gives_the_765_motion_in_the_task",
    "test_cli_options_more.py::test_period_of_fig7_04_samples_drakes_differential_ik_and_differences_it",
    "test_probe_cli.py::test_a_bad_command_line_is_refused_with_one_line_and_writes_nothing",
    "test_probe_cli.py::test_an_output_folder_under_a_file_is_refused_before_running",
    "test_probe_cli.py::test_a_refused_option_leaves_an_earlier_output_untouched",
    "test_probe_cli.py::test_a_run_beyond_its_wall_time_stops_with_one_line_and_keeps_the_earlier_output",
    "test_probe_cli.py::test_run_fig_help_lists_exactly_the_figures_own_options_with_their_ranges",
    "test_probe_cli.py::test_run_imports_only_its_figure_module_and_not_python_control",
    "test_workspace_boundary.py::test_iiwa_driven_past_and_to_its_reach_stops_at_the_boundary",
    "test_workspace_boundary.py::test_without_the_handling_the_iiwa_whips_past_its_reach",
    "test_workspace_boundary.py::test_vendor_arm_driven_past_its_reach_stops_at_the_boundary",
    "test_workspace_boundary.py::test_posture_beyond_a_joint_limit_stops_inside_and_leaves_the_task_unchanged",
    "test_workspace_boundary.py::test_a_path_through_the_wrist_singularity_keeps_the_bounds_and_the_designed_error_dynamics",
])
SLOW_FIXTURES = frozenset([
    "test_benchmarks.py::tiny_run",
    "test_cooperative.py::regulation",
    "test_fig_force_and_cooperation.py::written",
    "test_fig_operational_space.py::written",
    "test_gallery.py::out",
    "test_hybrid_force.py::slides",
    "test_task_transformation.py::straight_runs",
    "test_fig_workspace_boundary.py::written",
    "test_workspace_boundary.py::held_posture_run",
])


def pytest_collection_modifyitems(config, items):
    modules = {}
    for item in items:
        file = item.nodeid.split("::", 1)[0].rsplit("/", 1)[-1]
        modules[file] = getattr(item, "module", None)
        name = getattr(item, "originalname", item.name)
        fixtures = {f"{file}::{f}" for f in getattr(item, "fixturenames", ())}
        if f"{file}::{name}" in SLOW or fixtures & SLOW_FIXTURES:
            item.add_marker(pytest.mark.slow)
    stale = sorted(test_id for test_id in SLOW | SLOW_FIXTURES
                   if (file_name := test_id.split("::", 1))[0] in modules
                   and not hasattr(modules[file_name[0]], file_name[1]))
    if stale:
        raise pytest.UsageError("tests/conftest.py names tests or fixtures that do not exist: "
                                + ", ".join(stale))
