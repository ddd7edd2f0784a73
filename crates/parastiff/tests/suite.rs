//! The integration tests, compiled as one test binary: every file beside this one is a module
//! (one file per subject, `issue_*` for one bug class each, its doc comment saying what broke).
//! One binary instead of one per file: each would link faer and nalgebra again, and the link
//! steps were most of `cargo test`'s build time. Run one file's tests with its module path,
//! e.g. `cargo test -p parastiff --test suite issue_hostile_inputs::`.

mod common;

mod analysis;
mod batch;
mod beam;
mod block_rows;
mod deflection_solve;
mod errors;
mod issue_array_lengths;
mod issue_error_method_names;
mod issue_hostile_inputs;
mod issue_ik_accuracy;
mod issue_ik_branch;
mod issue_ik_settings;
mod issue_ill_conditioned;
mod issue_input_limits;
mod issue_lane_mismatch;
mod issue_ldlt_scaling;
mod issue_leg_dof_limit;
mod issue_lossless_models;
mod issue_out_of_memory;
mod issue_posed_leg_checks;
mod issue_solver_accuracy;
mod issue_soundness_accumulation;
mod issue_special_files;
mod issue_unheld_platform;
mod kinematics;
mod map_solves;
mod model_format;
mod model_format_errors;
mod model_gough_stewart;
mod model_placement_turns;
mod model_platform;
mod model_presets;
mod model_tripteron;
mod models;
