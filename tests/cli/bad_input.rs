//! The bad-input contract across every command and flag, one test per row of
//! `docs/bad-input.md`: a non-zero exit with exactly one stderr line `error: ...` that names the
//! problem (a batch line instead gets an `{"id", "error"}` output line and the batch goes on), no
//! panic, no `NaN` or `inf` on stdout. Also: a closed stdout pipe ends every command quietly.
//!
//! `cargo test --test cli bad_input::print_table -- --ignored --nocapture` prints the table of
//! `docs/bad-input.md` from the messages as actually printed.

use crate::runner::{Run, legsight, legsight_closed_stdout, legsight_in};
use serde_json::Value;
use std::path::Path;

/// What a row expects.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    /// Non-zero exit, one `error:` line naming the problem.
    Fail,
    /// `fk --batch`: exit 0, an error line for the bad line, then the good line's solution.
    Batch,
    /// Not an error: exit 0 and a report that names the problem (the key) on stdout.
    Report,
}

/// One row of the table.
struct Row {
    name: &'static str,
    kind: Kind,
    flag: &'static str,
    bad: &'static str,
    /// Arguments; `{dir}` stands for a fresh temporary directory holding `files`.
    args: &'static [&'static str],
    files: &'static [(&'static str, &'static [u8])],
    /// A word the message must contain.
    key: &'static str,
}

/// Runs a row's command in a fresh temporary directory holding its files.
fn run(row: &Row) -> Run {
    let dir = tempfile::tempdir().unwrap();
    for (name, content) in row.files {
        std::fs::write(dir.path().join(name), content).unwrap();
    }
    let d = dir.path().to_str().unwrap();
    let args: Vec<String> = row.args.iter().map(|a| a.replace("{dir}", d)).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    legsight_in(dir.path(), &args)
}

/// `NaN`, `inf` or `infinity` as a word (not inside `at_infinity`).
fn has_non_finite(text: &str) -> bool {
    text.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .any(|w| ["nan", "inf", "infinity"].contains(&w.to_ascii_lowercase().as_str()))
}

/// The message a row's user sees: the stderr line, or the batch line's `error`.
fn message(row: &Row, out: &Run) -> String {
    let stdout = &out.stdout;
    match row.kind {
        Kind::Fail => out.stderr.trim_end().to_string(),
        Kind::Batch => {
            let first: Value = serde_json::from_str(stdout.lines().next().unwrap_or("null"))
                .unwrap_or(Value::Null);
            first.to_string()
        }
        Kind::Report => stdout
            .lines()
            .find(|l| l.contains(row.key))
            .unwrap_or_default()
            .to_string(),
    }
}

fn check(row: &Row) {
    let out = run(row);
    let (stdout, stderr) = (&out.stdout, &out.stderr);
    let ctx = format!(
        "{}: {:?}\nstdout: {stdout}\nstderr: {stderr}",
        row.name, row.args
    );
    assert!(!stderr.contains("panicked"), "{ctx}");
    assert!(!has_non_finite(stdout), "non-finite number printed: {ctx}");
    match row.kind {
        Kind::Fail => {
            assert!(!out.success(), "exit 0: {ctx}");
            assert_eq!(out.code, Some(2), "{ctx}");
            assert_eq!(stderr.lines().count(), 1, "not one line: {ctx}");
            assert!(stderr.starts_with("error: "), "{ctx}");
            assert!(stderr.contains(row.key), "'{}' not named: {ctx}", row.key);
        }
        Kind::Batch => {
            assert!(out.success(), "{ctx}");
            assert!(stderr.is_empty(), "{ctx}");
            let lines: Vec<Value> = stdout
                .lines()
                .map(|l| serde_json::from_str(l).unwrap())
                .collect();
            assert_eq!(lines.len(), 2, "{ctx}");
            let obj = lines[0].as_object().unwrap();
            assert!(obj.contains_key("id"), "{ctx}");
            let err = obj["error"].as_str().unwrap();
            assert!(err.contains(row.key), "'{}' not named: {ctx}", row.key);
            assert!(!err.contains('\n'), "{ctx}");
            // The batch goes on: the next line is solved.
            assert_eq!(lines[1]["id"], "next", "{ctx}");
            assert_eq!(lines[1]["n_real"], 2, "{ctx}");
        }
        Kind::Report => {
            assert!(out.success(), "{ctx}");
            assert!(stdout.contains(row.key), "{ctx}");
        }
    }
}

macro_rules! rows {
    ($($name:ident: $kind:ident, $flag:expr, $bad:expr, [$($arg:expr),*],
       [$(($fname:expr, $fc:expr)),*], $key:expr;)*) => {
        const ROWS: &[Row] = &[$(Row {
            name: stringify!($name),
            kind: Kind::$kind,
            flag: $flag,
            bad: $bad,
            args: &[$($arg),*],
            files: &[$(($fname, $fc as &[u8])),*],
            key: $key,
        }),*];
        $(
            #[test]
            fn $name() {
                check(ROWS.iter().find(|r| r.name == stringify!($name)).unwrap());
            }
        )*
    };
}

#[rustfmt::skip]
rows! {
    fk_unknown_leg: Fail, "--legs", "unknown leg (7)", ["fk", "--legs", "1,2,7", "--pose=0,0,0.3"], [], "unknown leg 7";
    fk_leg_zero: Fail, "--legs", "leg 0 (legs are 1-based)", ["fk", "--legs", "0,1,2", "--pose=0,0,0.3"], [], "unknown leg 0";
    fk_repeated_leg: Fail, "--legs", "repeated leg", ["fk", "--legs", "1,1,2", "--pose=0,0,0.3"], [], "repeated";
    fk_leg_not_a_number: Fail, "--legs", "not a number", ["fk", "--legs", "1,x,3", "--pose=0,0,0.3"], [], "not a leg number";
    fk_legs_empty: Fail, "--legs", "empty", ["fk", "--legs", "", "--pose=0,0,0.3"], [], "not a leg number";
    fk_four_legs: Fail, "fk --legs", "4 legs (fk needs 3)", ["fk", "--legs", "1,2,4,5", "--pose=0,0,0.3"], [], "exactly 3 legs";
    fk_two_legs: Fail, "fk --legs", "2 legs", ["fk", "--legs", "1,2", "--pose=0,0,0.3"], [], "got 2";
    track_four_legs: Fail, "track --legs", "4 legs (track needs 3)", ["track", "--legs", "1,2,4,5", "--from=0,0,0.3", "--to=-0.1,0.1,0.3"], [], "exactly 3 legs";
    accuracy_seven_legs: Fail, "accuracy --legs", "7 legs (3 to 6)", ["accuracy", "--legs", "1,2,3,4,5,6,1", "--pose=0,0,0.3"], [], "3 to 6 legs";
    map_two_legs: Fail, "map --legs", "2 legs (3 to 6)", ["map", "--legs", "1,2", "--z", "0.4"], [], "3 to 6 legs";
    simulate_two_legs: Fail, "simulate --legs", "2 legs (3 to 6)", ["simulate", "--legs", "1,2", "--from=0,0,0.3", "--to=-0.1,0.1,0.3"], [], "3 to 6 legs";
    simulate_repeated_leg: Fail, "simulate --legs", "repeated leg", ["simulate", "--legs", "1,1,2", "--from=0,0,0.3", "--to=-0.1,0.1,0.3"], [], "repeated";
    fk_pose_not_a_number: Fail, "--pose", "not a number", ["fk", "--legs", "1,2,4", "--pose=0,0,abc"], [], "not a number";
    fk_pose_nan: Fail, "--pose", "NaN", ["fk", "--legs", "1,2,4", "--pose=0,0,nan"], [], "not finite";
    fk_pose_inf: Fail, "--pose", "inf", ["fk", "--legs", "1,2,4", "--pose=0,0,inf"], [], "not finite";
    fk_pose_overflow: Fail, "--pose", "1e400 (overflows to inf)", ["fk", "--legs", "1,2,4", "--pose=0,0,1e400"], [], "not finite";
    fk_pose_too_far: Fail, "--pose", "coordinate beyond 1e6 m", ["fk", "--legs", "1,2,4", "--pose=0,0,1e300"], [], "out of range";
    fk_pose_wrong_count: Fail, "--pose", "2 numbers", ["fk", "--legs", "1,2,4", "--pose=1,2"], [], "got 2";
    fk_pose_six_numbers: Fail, "--pose", "6 numbers", ["fk", "--legs", "1,2,4", "--pose=0,0,0.3,1,0,0"], [], "got 6";
    fk_pose_empty_field: Fail, "--pose", "empty field", ["fk", "--legs", "1,2,4", "--pose=0,,0.3"], [], "not a number";
    fk_quaternion_not_unit: Fail, "--pose", "quaternion of norm 1.41", ["fk", "--legs", "1,2,4", "--pose=0,0,0.3,1,1,0,0"], [], "not unit";
    fk_quaternion_zero: Fail, "--pose", "zero quaternion", ["fk", "--legs", "1,2,4", "--pose=0,0,0.3,0,0,0,0"], [], "not unit";
    fk_quaternion_nan: Fail, "--pose", "NaN in the quaternion", ["fk", "--legs", "1,2,4", "--pose=0,0,0.3,nan,0,0,0"], [], "not finite";
    track_from_malformed: Fail, "track --from", "malformed pose", ["track", "--legs", "1,2,4", "--from=0,0", "--to=-0.1,0.1,0.3"], [], "--from";
    simulate_to_nan: Fail, "simulate --to", "NaN", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=0,0,nan"], [], "--to";
    select_from_not_unit: Fail, "select --from", "non-unit quaternion", ["select", "--from=0,0,0.3,2,0,0,0", "--to=-0.1,0.1,0.3"], [], "not unit";
    accuracy_pose_inf: Fail, "accuracy --pose", "inf", ["accuracy", "--legs", "1,2,5", "--pose=0,0,inf"], [], "not finite";
    map_orientation_not_unit: Fail, "map --orientation", "quaternion of norm 2", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:0.1:3", "--y", "0:0.1:3", "--orientation", "2,0,0,0"], [], "not unit";
    map_orientation_wrong_count: Fail, "map --orientation", "3 numbers", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:0.1:3", "--y", "0:0.1:3", "--orientation", "1,0,0"], [], "qw,qx,qy,qz";
    map_orientation_nan: Fail, "map --orientation", "NaN", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:0.1:3", "--y", "0:0.1:3", "--orientation", "1,0,0,nan"], [], "not finite";
    fk_direction_zero: Fail, "--directions", "zero vector", ["fk", "--legs", "1,2,4", "--directions=0,0,0;0,0,1;0,0,1"], [], "zero";
    fk_direction_tiny: Fail, "--directions", "vector of norm 1e-200", ["fk", "--legs", "1,2,4", "--directions=1e-200,0,0;0,0,1;0,0,1"], [], "zero";
    fk_direction_not_unit: Fail, "--directions", "vector of norm 2", ["fk", "--legs", "1,2,4", "--directions=0,0,2;0,0,1;0,0,1"], [], "not a unit vector";
    fk_direction_nan: Fail, "--directions", "NaN", ["fk", "--legs", "1,2,4", "--directions=nan,0,1;0,0,1;0,0,1"], [], "not finite";
    fk_direction_inf: Fail, "--directions", "inf", ["fk", "--legs", "1,2,4", "--directions=inf,0,0;0,0,1;0,0,1"], [], "not finite";
    fk_direction_not_a_number: Fail, "--directions", "not a number", ["fk", "--legs", "1,2,4", "--directions=a,0,1;0,0,1;0,0,1"], [], "not a number";
    fk_two_directions: Fail, "--directions", "2 directions for 3 legs", ["fk", "--legs", "1,2,4", "--directions=0,0,1;0,0,1"], [], "3 directions";
    fk_direction_two_components: Fail, "--directions", "2 components", ["fk", "--legs", "1,2,4", "--directions=0,0;0,0,1;0,0,1"], [], "3 components";
    fk_no_observation: Fail, "fk", "neither --pose nor --directions", ["fk", "--legs", "1,2,4"], [], "--pose, --directions and --limbs";
    fk_no_legs: Fail, "fk", "no --legs", ["fk", "--pose=0,0,0.3"], [], "--legs";
    fk_pose_and_directions: Fail, "fk", "--pose and --directions", ["fk", "--legs", "1,2,4", "--pose=0,0,0.3", "--directions=0,0,1;0,0,1;0,0,1"], [], "cannot be used with";
    fk_batch_and_legs: Fail, "fk", "--batch with --legs", ["fk", "--batch", "x.jsonl", "--legs", "1,2,4"], [], "cannot be used with";
    accuracy_missing_pose: Fail, "accuracy", "required flag missing", ["accuracy", "--legs", "1,2,5"], [], "--pose";
    no_command: Fail, "(none)", "no command", [], [], "no command";
    unknown_command: Fail, "(command)", "unknown command", ["fly"], [], "unrecognized subcommand";
    unknown_flag: Fail, "select", "unknown flag (--legs)", ["select", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--legs", "1,2,3"], [], "unexpected argument";
    demo_like_typo: Fail, "(command)", "misspelt command", ["trak"], [], "unrecognized subcommand";
    accuracy_phi_not_a_number: Fail, "--phi-deg", "not a number", ["accuracy", "--legs", "1,2,5", "--pose=0,0,0.3", "--phi-deg", "abc"], [], "invalid value";
    map_z_not_a_number: Fail, "map --z", "not a number", ["map", "--legs", "1,2,5", "--z", "abc"], [], "invalid value";
    simulate_seed_negative: Fail, "simulate --seed", "negative", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--seed", "-1"], [], "invalid value";
    accuracy_sigma_px_without_camera: Fail, "accuracy --sigma-px", "without --camera", ["accuracy", "--legs", "1,2,5", "--pose=0,0,0.4", "--sigma-px", "0.2"], [], "--sigma-px needs --camera";
    accuracy_k_sigma_without_camera: Fail, "accuracy --k-sigma", "without --camera", ["accuracy", "--legs", "1,2,5", "--pose=0,0,0.4", "--k-sigma", "2"], [], "--k-sigma needs --camera";
    accuracy_camera_missing_file: Fail, "accuracy --camera", "no such file", ["accuracy", "--legs", "1,2,5", "--pose=0,0,0.4", "--camera", "{dir}/none.toml"], [], "cannot read camera file";
    accuracy_sigma_px_negative: Fail, "accuracy --sigma-px", "negative", ["accuracy", "--legs", "1,2,5", "--pose=0,0,0.4", "--camera", "deltalab", "--sigma-px=-0.1"], [], "--sigma-px";
    accuracy_sigma_px_nan: Fail, "accuracy --sigma-px", "NaN", ["accuracy", "--legs", "1,2,5", "--pose=0,0,0.4", "--camera", "deltalab", "--sigma-px", "nan"], [], "--sigma-px";
    accuracy_points_one: Fail, "accuracy --points", "1 (a line needs 2)", ["accuracy", "--legs", "1,2,5", "--pose=0,0,0.4", "--camera", "deltalab", "--points", "1"], [], "--points";
    accuracy_k_sigma_zero: Fail, "accuracy --k-sigma", "0", ["accuracy", "--legs", "1,2,5", "--pose=0,0,0.4", "--camera", "deltalab", "--k-sigma", "0"], [], "--k-sigma";
    accuracy_k_sigma_huge: Fail, "accuracy --k-sigma", "above 1000", ["accuracy", "--legs", "1,2,5", "--pose=0,0,0.4", "--camera", "deltalab", "--k-sigma", "1e9"], [], "k-sigma";
    map_camera_missing_z: Fail, "map --camera", "no --z", ["map", "--legs", "1,2,5", "--camera", "deltalab"], [], "--z is required";
    map_over_unknown: Fail, "map --over", "unknown kind", ["map", "--legs", "1,2,5", "--camera", "deltalab", "--over", "sky"], [], "--over";
    map_over_camera_without_camera: Fail, "map --over camera", "without --camera", ["map", "--legs", "1,2,5", "--z", "0.4", "--over", "camera"], [], "needs --camera";
    map_over_camera_without_pose: Fail, "map --over camera", "no --pose", ["map", "--legs", "1,2,5", "--camera", "deltalab", "--over", "camera"], [], "--pose";
    map_pose_on_platform_map: Fail, "map --pose", "with --over platform", ["map", "--legs", "1,2,5", "--z", "0.4", "--camera", "deltalab", "--pose", "0,0,0.4"], [], "--over camera";
    map_target_two_numbers: Fail, "map --target", "2 numbers", ["map", "--legs", "1,2,5", "--camera", "deltalab", "--over", "camera", "--pose", "0,0,0.4", "--target", "1,2"], [], "--target";
    map_eye_z_inf: Fail, "map --eye-z", "inf", ["map", "--legs", "1,2,5", "--camera", "deltalab", "--over", "camera", "--pose", "0,0,0.4", "--eye-z", "inf"], [], "--eye-z";
    simulate_weighted_without_camera: Fail, "simulate --weighted", "without --camera", ["simulate", "--legs", "1,2,3,4", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--weighted"], [], "--weighted needs --camera";
    select_k_sigma_without_camera: Fail, "select --k-sigma", "without --camera", ["select", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--k-sigma", "2"], [], "--k-sigma needs --camera";
    accuracy_phi_zero: Fail, "--phi-deg", "0", ["accuracy", "--legs", "1,2,5", "--pose=0,0,0.3", "--phi-deg", "0"], [], "--phi-deg";
    accuracy_phi_nan: Fail, "--phi-deg", "NaN", ["accuracy", "--legs", "1,2,5", "--pose=0,0,0.3", "--phi-deg", "nan"], [], "--phi-deg";
    accuracy_phi_90: Fail, "--phi-deg", "90 or more", ["accuracy", "--legs", "1,2,5", "--pose=0,0,0.3", "--phi-deg", "90"], [], "(0, 90)";
    map_phi_negative: Fail, "map --phi-deg", "negative", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:0.1:3", "--y", "0:0.1:3", "--phi-deg", "-1"], [], "--phi-deg";
    select_phi_inf: Fail, "select --phi-deg", "inf", ["select", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--phi-deg", "inf"], [], "--phi-deg";
    track_lambda_zero: Fail, "track --lambda", "0", ["track", "--legs", "1,2,4", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--lambda", "0"], [], "--lambda";
    track_lambda_nan: Fail, "track --lambda", "NaN", ["track", "--legs", "1,2,4", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--lambda", "nan"], [], "--lambda";
    select_lambda_negative: Fail, "select --lambda", "negative", ["select", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--lambda", "-5"], [], "--lambda";
    simulate_lambda_negative: Fail, "simulate --lambda", "negative", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--lambda", "-1"], [], "lambda";
    simulate_dt_zero: Fail, "simulate --dt", "0", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--dt", "0"], [], "dt";
    simulate_dt_nan: Fail, "simulate --dt", "NaN", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--dt", "nan"], [], "dt";
    simulate_too_many_steps: Fail, "simulate --dt", "1e-9 (1e10 steps)", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--dt", "1e-9"], [], "too many";
    simulate_t_end_negative: Fail, "simulate --t-end", "negative", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--t-end", "-1"], [], "t_end";
    simulate_t_end_below_dt: Fail, "simulate --t-end", "shorter than one step", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--t-end", "0.0001"], [], "t_end";
    simulate_t_end_inf: Fail, "simulate --t-end", "inf", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--t-end", "inf"], [], "t_end";
    simulate_noise_negative: Fail, "simulate --noise-deg", "negative", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--noise-deg", "-1"], [], "noise";
    simulate_noise_90: Fail, "simulate --noise-deg", "90 or more", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--noise-deg", "90"], [], "noise";
    simulate_noise_nan: Fail, "simulate --noise-deg", "NaN", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--noise-deg", "nan"], [], "--noise-deg";
    select_size_2: Fail, "select --sizes", "size 2", ["select", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--sizes", "2"], [], "3 to 6";
    select_size_7: Fail, "select --sizes", "size 7", ["select", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--sizes", "3,7"], [], "3 to 6";
    select_size_negative: Fail, "select --sizes", "negative", ["select", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--sizes", "-3"], [], "not a leg-set size";
    select_size_not_a_number: Fail, "select --sizes", "not a number", ["select", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--sizes", "3,x"], [], "not a leg-set size";
    select_sizes_empty: Fail, "select --sizes", "empty", ["select", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--sizes", ""], [], "not a leg-set size";
    map_range_missing_n: Fail, "map --x", "a:b (no n)", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:1"], [], "min:max:n";
    map_range_four_fields: Fail, "map --x", "a:b:n:m", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:1:3:4"], [], "min:max:n";
    map_range_not_a_number: Fail, "map --x", "not a number", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "a:1:3"], [], "not a number";
    map_range_empty: Fail, "map --x", "min = max", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0.1:0.1:5"], [], "empty";
    map_range_reversed: Fail, "map --y", "min > max", ["map", "--legs", "1,2,5", "--z", "0.4", "--y", "0.2:0.1:5"], [], "empty";
    map_range_zero_points: Fail, "map --x", "n = 0", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:1:0"], [], "at least one point";
    map_range_negative_points: Fail, "map --x", "n < 0", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:1:-3"], [], "point count";
    map_range_fractional_points: Fail, "map --x", "n not an integer", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:1:2.5"], [], "point count";
    map_range_nan: Fail, "map --x", "NaN end", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:nan:3"], [], "finite";
    map_range_too_many_points: Fail, "map --x", "n > 100000", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:1:100000000000"], [], "too large";
    map_grid_too_large: Fail, "map --x --y", "more than 1e7 points in all", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:1:100000", "--y", "0:1:100000"], [], "too large";
    map_z_nan: Fail, "map --z", "NaN", ["map", "--legs", "1,2,5", "--z", "nan"], [], "--z";
    map_z_inf: Fail, "map --z", "inf", ["map", "--legs", "1,2,5", "--z", "inf"], [], "--z";
    track_unknown_path: Fail, "track --path", "unknown value", ["track", "--legs", "1,2,4", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--path", "zigzag"], [], "unknown path";
    select_unknown_path: Fail, "select --path", "unknown value (case matters)", ["select", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--path", "Servo"], [], "unknown path";
    simulate_unknown_joint_map: Fail, "simulate --joint-map", "unknown value", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--joint-map", "tip"], [], "unknown joint map";
    robot_missing_file: Fail, "--robot FILE", "missing file", ["fk", "--robot", "{dir}/missing.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [], "cannot read robot file";
    robot_is_directory: Fail, "--robot FILE", "a directory", ["fk", "--robot", "{dir}", "--legs", "1,2,4", "--pose=0,0,0.3"], [], "cannot read robot file";
    robot_malformed_toml: Fail, "--robot FILE", "malformed TOML", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"legs = [ { base = [0, 0 }\n")], "malformed TOML";
    robot_malformed_json: Fail, "--robot FILE", "malformed JSON", ["fk", "--robot", "{dir}/robot.json", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.json", b"{\"legs\": [1, 2,")], "malformed JSON";
    robot_not_utf8: Fail, "--robot FILE", "not UTF-8", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"\xff\xfe")], "UTF-8";
    robot_empty_file: Fail, "--robot FILE", "empty file", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"")], "needs";
    robot_unknown_field: Fail, "--robot FILE", "unknown key", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"foo = 1\n[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n")], "unknown field";
    robot_two_forms: Fail, "--robot FILE", "legs and [symmetric]", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"legs = []\n[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n")], "only one of";
    robot_five_legs: Fail, "--robot FILE", "5 legs", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"base = [[0.3,0,0],[0,0.3,0],[-0.3,0,0],[0,-0.3,0],[0.2,0.2,0]]\nplatform = [[0.2,0,0],[0,0.2,0],[-0.2,0,0],[0,-0.2,0],[0.1,0.1,0]]\n")], "6 legs";
    robot_point_four_numbers: Fail, "--robot FILE", "point of 4 numbers", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"legs = [{ base = [0.3, 0.0, 0.0, 9.0], platform = [0.1, 0.0, 0.0] }, { base = [0.15, 0.259808, 0.0], platform = [0.0866, 0.05, 0.0] }, { base = [-0.15, 0.259808, 0.0], platform = [0.0, 0.1, 0.0] }, { base = [-0.3, 0.0, 0.0], platform = [-0.0866, -0.05, 0.0] }, { base = [-0.15, -0.259808, 0.0], platform = [0.0, -0.1, 0.0] }, { base = [0.15, -0.259808, 0.0], platform = [0.05, -0.0866, 0.0] }]\n")], "invalid length 4";
    robot_nan_coordinate: Fail, "--robot FILE", "NaN coordinate", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"legs = [{ base = [nan, 0.0, 0.0], platform = [0.1, 0.0, 0.0] }, { base = [0.15, 0.259808, 0.0], platform = [0.0866, 0.05, 0.0] }, { base = [-0.15, 0.259808, 0.0], platform = [0.0, 0.1, 0.0] }, { base = [-0.3, 0.0, 0.0], platform = [-0.0866, -0.05, 0.0] }, { base = [-0.15, -0.259808, 0.0], platform = [0.0, -0.1, 0.0] }, { base = [0.15, -0.259808, 0.0], platform = [0.05, -0.0866, 0.0] }]\n")], "not finite";
    robot_coincident_points: Fail, "--robot FILE", "two base points equal", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"legs = [{ base = [0.3, 0.0, 0.0], platform = [0.1, 0.0, 0.0] }, { base = [0.15, 0.259808, 0.0], platform = [0.0866, 0.05, 0.0] }, { base = [-0.15, 0.259808, 0.0], platform = [0.0, 0.1, 0.0] }, { base = [0.3, 0.0, 0.0], platform = [-0.0866, -0.05, 0.0] }, { base = [-0.15, -0.259808, 0.0], platform = [0.0, -0.1, 0.0] }, { base = [0.15, -0.259808, 0.0], platform = [0.05, -0.0866, 0.0] }]\n")], "coincide";
    robot_collinear_platform: Fail, "--robot FILE", "collinear platform triangle", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"base = [[0.3,0,0],[0.15,0.26,0],[-0.15,0.26,0],[-0.3,0,0],[-0.15,-0.26,0],[0.15,-0.26,0]]\nplatform = [[0.1,0,0],[0,0,0],[-0.1,0,0],[0,0.1,0],[0,-0.1,0],[0.07,0.07,0]]\n")], "collinear";
    robot_all_at_origin: Fail, "--robot FILE", "all points at the origin", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"base = [[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0]]\nplatform = [[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0]]\n")], "origin";
    robot_too_large: Fail, "--robot FILE", "coordinates of 1e300 m", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"base = [[1e300,0,0],[0,1e300,0],[-1e300,0,0],[0,-1e300,0],[1e300,1e300,0],[-1e300,1e300,0]]\nplatform = [[0.1,0,0],[0,0.1,0],[-0.1,0,0],[0,-0.1,0],[0.05,0.05,0],[-0.05,0.05,0]]\n")], "out of range";
    robot_bad_leg_range: Fail, "--robot FILE", "leg range min > max", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"leg_range = [0.5, 0.3]\n[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n")], "leg range";
    robot_leg_range_three_numbers: Fail, "--robot FILE", "leg range of 3 numbers", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"leg_range = [0.1, 0.3, 0.5]\n[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n")], "invalid length 3";
    robot_symmetric_negative_radius: Fail, "--robot FILE", "[symmetric] negative radius", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"[symmetric]\nbase_radius = -0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n")], "radii must be positive";
    robot_symmetric_missing_field: Fail, "--robot FILE", "[symmetric] key missing", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"[symmetric]\nbase_radius = 0.27\n")], "missing field";
    robot_symmetric_overlap: Fail, "--robot FILE", "[symmetric] half angle of 60 deg", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--pose=0,0,0.3"], [("robot.toml", b"[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 60\nplatform_half_angle_deg = 5.885\n")], "coincide";
    map_csv_missing_dir: Fail, "map --csv", "directory does not exist", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:0.1:3", "--y", "0:0.1:3", "--csv", "{dir}/no/such/x.csv"], [], "does not exist";
    map_csv_is_directory: Fail, "map --csv", "a directory", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:0.1:3", "--y", "0:0.1:3", "--csv", "{dir}"], [], "is a directory";
    map_png_is_directory: Fail, "map --png", "a directory", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:0.1:3", "--y", "0:0.1:3", "--png", "{dir}"], [], "is a directory";
    map_png_missing_dir: Fail, "map --png", "directory does not exist", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:0.1:3", "--y", "0:0.1:3", "--png", "{dir}/no/such/x.png"], [], "does not exist";
    map_png_unsupported_type: Fail, "map --png", "not .png or .svg", ["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:0.1:3", "--y", "0:0.1:3", "--png", "{dir}/x.gif"], [], "unsupported file type";
    simulate_csv_missing_dir: Fail, "simulate --csv", "directory does not exist", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--csv", "{dir}/no/such/x.csv"], [], "does not exist";
    simulate_png_is_directory: Fail, "simulate --png", "a directory", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--png", "{dir}"], [], "is a directory";
    simulate_png_unsupported_type: Fail, "simulate --png", "not .png or .svg", ["simulate", "--legs", "2,3,6", "--from=0,0,0.3", "--to=-0.1,0.1,0.3", "--png", "{dir}/x.jpg"], [], "unsupported file type";
    track_goal_unreachable: Fail, "track --to", "a leg >= 90 deg from its goal direction (servo path)", ["track", "--legs", "1,2,4", "--from=0,0,0.3", "--to=0,0,-0.3"], [], "unreachable";
    track_start_singular: Fail, "track --from", "singular observation at the start (solutions at infinity)", ["track", "--legs", "1,2,4", "--from=0,0,0", "--to=-0.1,0.1,0.3"], [], "singular";
    track_start_type1: Fail, "track --from", "a leg of zero length at the start (Type 1)", ["track", "--robot", "{dir}/hex.toml", "--legs", "1,2,3", "--from=0.2,0,0", "--to=0,0,0.3"], [("hex.toml", b"legs = [{ base = [0.3, 0.0, 0.0], platform = [0.1, 0.0, 0.0] }, { base = [0.15, 0.259808, 0.0], platform = [0.0866, 0.05, 0.0] }, { base = [-0.15, 0.259808, 0.0], platform = [0.0, 0.1, 0.0] }, { base = [-0.3, 0.0, 0.0], platform = [-0.0866, -0.05, 0.0] }, { base = [-0.15, -0.259808, 0.0], platform = [0.0, -0.1, 0.0] }, { base = [0.15, -0.259808, 0.0], platform = [0.05, -0.0866, 0.0] }]\n")], "zero length";
    simulate_start_type1: Fail, "simulate --from", "a leg of zero length at the start (Type 1)", ["simulate", "--robot", "{dir}/hex.toml", "--legs", "1,2,3", "--from=0.2,0,0", "--to=0,0,0.3"], [("hex.toml", b"legs = [{ base = [0.3, 0.0, 0.0], platform = [0.1, 0.0, 0.0] }, { base = [0.15, 0.259808, 0.0], platform = [0.0866, 0.05, 0.0] }, { base = [-0.15, 0.259808, 0.0], platform = [0.0, 0.1, 0.0] }, { base = [-0.3, 0.0, 0.0], platform = [-0.0866, -0.05, 0.0] }, { base = [-0.15, -0.259808, 0.0], platform = [0.0, -0.1, 0.0] }, { base = [0.15, -0.259808, 0.0], platform = [0.05, -0.0866, 0.0] }]\n")], "zero length";
    simulate_sigma_negative: Fail, "simulate --sigma-px", "negative", ["simulate", "--legs", "1,3,5", "--from=0,0,0.3", "--to=0,-0.06,0.4", "--camera", "deltalab", "--sigma-px", "-0.1"], [], "--sigma-px must be finite and non-negative";
    simulate_sigma_nan: Fail, "simulate --sigma-px", "NaN", ["simulate", "--legs", "1,3,5", "--from=0,0,0.3", "--to=0,-0.06,0.4", "--camera", "deltalab", "--sigma-px", "nan"], [], "--sigma-px must be finite";
    simulate_sigma_inf: Fail, "simulate --sigma-px", "inf", ["simulate", "--legs", "1,3,5", "--from=0,0,0.3", "--to=0,-0.06,0.4", "--camera", "deltalab", "--sigma-px", "inf"], [], "--sigma-px must be finite";
    simulate_points_one: Fail, "simulate --points", "1", ["simulate", "--legs", "1,3,5", "--from=0,0,0.3", "--to=0,-0.06,0.4", "--camera", "deltalab", "--points", "1"], [], "--points must be at least 2";
    simulate_sigma_without_camera: Fail, "simulate --sigma-px", "without `--camera`", ["simulate", "--legs", "1,3,5", "--from=0,0,0.3", "--to=0,-0.06,0.4", "--sigma-px", "0.1"], [], "needs --camera";
    simulate_camera_and_noise_deg: Fail, "simulate --camera", "with `--noise-deg`", ["simulate", "--legs", "1,3,5", "--from=0,0,0.3", "--to=0,-0.06,0.4", "--camera", "deltalab", "--noise-deg", "0.01"], [], "two noise models";
    simulate_camera_missing_file: Fail, "simulate --camera", "missing file", ["simulate", "--legs", "1,3,5", "--from=0,0,0.3", "--to=0,-0.06,0.4", "--camera", "{dir}/none.toml"], [], "cannot read camera file";
    simulate_camera_leg_hidden_at_start: Fail, "simulate --camera", "an observed leg hidden at the start pose", ["simulate", "--legs", "1,2,4", "--from=-0.1,0.1,0.3", "--to=0,0,0.3", "--camera", "{dir}/side.toml"], [("side.toml", b"width = 1280\nheight = 1024\nfx = 1200.0\neye = [0.0, -1.4, 0.3]\ntarget = [0.0, 0.0, 0.2]\nleg_radius = 0.015\n")], "not observable: leg 2";
    accuracy_type1: Fail, "accuracy --pose", "a leg of zero length (Type 1)", ["accuracy", "--robot", "{dir}/hex.toml", "--legs", "1,2,3", "--pose=0.2,0,0"], [("hex.toml", b"legs = [{ base = [0.3, 0.0, 0.0], platform = [0.1, 0.0, 0.0] }, { base = [0.15, 0.259808, 0.0], platform = [0.0866, 0.05, 0.0] }, { base = [-0.15, 0.259808, 0.0], platform = [0.0, 0.1, 0.0] }, { base = [-0.3, 0.0, 0.0], platform = [-0.0866, -0.05, 0.0] }, { base = [-0.15, -0.259808, 0.0], platform = [0.0, -0.1, 0.0] }, { base = [0.15, -0.259808, 0.0], platform = [0.05, -0.0866, 0.0] }]\n")], "zero length";
    fk_pose_type1: Fail, "fk --pose", "a leg of zero length (Type 1)", ["fk", "--robot", "{dir}/hex.toml", "--legs", "1,2,3", "--pose=0.2,0,0"], [("hex.toml", b"legs = [{ base = [0.3, 0.0, 0.0], platform = [0.1, 0.0, 0.0] }, { base = [0.15, 0.259808, 0.0], platform = [0.0866, 0.05, 0.0] }, { base = [-0.15, 0.259808, 0.0], platform = [0.0, 0.1, 0.0] }, { base = [-0.3, 0.0, 0.0], platform = [-0.0866, -0.05, 0.0] }, { base = [-0.15, -0.259808, 0.0], platform = [0.0, -0.1, 0.0] }, { base = [0.15, -0.259808, 0.0], platform = [0.05, -0.0866, 0.0] }]\n")], "zero length";
    select_goal_unreachable: Report, "select --to", "goal unreachable for every set (legs >= 90 deg away)", ["select", "--from=0,0,0.3", "--to=0,0,-0.3"], [], "unreachable";
    batch_missing_file: Fail, "fk --batch", "missing file", ["fk", "--batch", "{dir}/none.jsonl"], [], "cannot open batch file";
    batch_is_directory: Fail, "fk --batch", "a directory", ["fk", "--batch", "{dir}"], [], "cannot read batch file";
    batch_malformed_json: Batch, "fk --batch (line)", "not JSON", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"not json\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "malformed JSON";
    batch_truncated_json: Batch, "fk --batch (line)", "truncated JSON", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4]\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "malformed JSON";
    batch_not_an_object: Batch, "fk --batch (line)", "JSON but not an object", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"[1, 2, 3]\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "JSON object";
    batch_not_utf8: Batch, "fk --batch (line)", "not UTF-8", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": \xff}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "UTF-8";
    batch_missing_legs: Batch, "fk --batch (line)", "no legs", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"pose\": {\"position\": [0,0,0.3]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "missing field `legs`";
    batch_unknown_field: Batch, "fk --batch (line)", "unknown key", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"pose\": {\"position\": [0,0,0.3]}, \"extra\": 1}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "unknown field";
    batch_unknown_leg: Batch, "fk --batch (line)", "unknown leg", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,7], \"pose\": {\"position\": [0,0,0.3]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "unknown leg 7";
    batch_repeated_leg: Batch, "fk --batch (line)", "repeated leg", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,1,2], \"pose\": {\"position\": [0,0,0.3]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "repeated";
    batch_two_legs: Batch, "fk --batch (line)", "2 legs", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2], \"pose\": {\"position\": [0,0,0.3]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "expected 3 legs";
    batch_negative_leg: Batch, "fk --batch (line)", "negative leg", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [-1,2,4], \"pose\": {\"position\": [0,0,0.3]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "unknown leg -1";
    batch_fractional_leg: Batch, "fk --batch (line)", "leg 1.5", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1.5,2,4], \"pose\": {\"position\": [0,0,0.3]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "invalid type";
    batch_no_observation: Batch, "fk --batch (line)", "neither directions nor pose", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4]}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "exactly one of";
    batch_both_observations: Batch, "fk --batch (line)", "both directions and pose", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"pose\": {\"position\": [0,0,0.3]}, \"directions\": [[0,0,1],[0,0,1],[0,0,1]]}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "exactly one of";
    batch_zero_direction: Batch, "fk --batch (line)", "zero direction", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"directions\": [[0,0,0],[0,0,1],[0,0,1]]}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "zero";
    batch_non_unit_direction: Batch, "fk --batch (line)", "direction of norm 2", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"directions\": [[0,0,2],[0,0,1],[0,0,1]]}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "not a unit vector";
    batch_two_directions: Batch, "fk --batch (line)", "2 directions", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"directions\": [[0,0,1],[0,0,1]]}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "3 directions";
    batch_direction_two_components: Batch, "fk --batch (line)", "direction of 2 numbers", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"directions\": [[0,0],[0,0,1],[0,0,1]]}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "invalid length 2";
    batch_position_two_numbers: Batch, "fk --batch (line)", "position of 2 numbers", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"pose\": {\"position\": [0,0]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "invalid length 2";
    batch_position_string: Batch, "fk --batch (line)", "string for a number", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"pose\": {\"position\": [0,0,\"a\"]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "invalid type";
    batch_number_out_of_range: Batch, "fk --batch (line)", "1e400", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"pose\": {\"position\": [0,0,1e400]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "out of range";
    batch_position_too_far: Batch, "fk --batch (line)", "coordinate beyond 1e6 m", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"pose\": {\"position\": [0,0,1e300]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "out of range";
    batch_quaternion_not_unit: Batch, "fk --batch (line)", "zero quaternion", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"pose\": {\"position\": [0,0,0.3], \"quaternion\": [0,0,0,0]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "not unit";
    batch_quaternion_three_numbers: Batch, "fk --batch (line)", "quaternion of 3 numbers", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"pose\": {\"position\": [0,0,0.3], \"quaternion\": [1,0,0]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "invalid length 3";
    batch_robot_one_leg: Batch, "fk --batch (line)", "robot with 1 leg", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"pose\": {\"position\": [0,0,0.3]}, \"robot\": {\"base\": [[0,0,0]], \"platform\": [[0,0,0]]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "6 legs";
    batch_robot_collinear: Batch, "fk --batch (line)", "collinear platform", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"pose\": {\"position\": [0,0,0.3]}, \"robot\": {\"base\": [[0.3,0,0],[0.15,0.26,0],[-0.15,0.26,0],[-0.3,0,0],[-0.15,-0.26,0],[0.15,-0.26,0]], \"platform\": [[0.1,0,0],[0,0,0],[-0.1,0,0],[0,0.1,0],[0,-0.1,0],[0.07,0.07,0]]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "collinear";
    batch_robot_name: Batch, "fk --batch (line)", "robot given as a name", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"pose\": {\"position\": [0,0,0.3]}, \"robot\": \"deltalab\"}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "invalid type";
    batch_robot_origin: Batch, "fk --batch (line)", "robot at the origin", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"pose\": {\"position\": [0,0,0.3]}, \"robot\": {\"base\": [[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0]], \"platform\": [[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0]]}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "origin";
    observe_camera_missing_file: Fail, "--camera FILE", "missing file", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/none.toml"], [], "cannot read camera file";
    observe_camera_focal_zero: Fail, "--camera FILE", "focal length 0", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = 1024\nfx = 0.0\neye = [-0.95, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\nleg_radius = 0.015\n")], "focal length fx must be finite and positive";
    observe_camera_focal_negative: Fail, "--camera FILE", "negative fy", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = 1024\nfx = 1000.0\neye = [-0.95, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\nleg_radius = 0.015\nfy = -1000.0\n")], "focal length fy must be finite and positive";
    observe_camera_zero_size: Fail, "--camera FILE", "image width 0", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 0\nheight = 1024\nfx = 1000.0\neye = [-0.95, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\nleg_radius = 0.015\n")], "image size must be at least 1 x 1 px";
    observe_camera_negative_size: Fail, "--camera FILE", "negative image height", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = -1024\nfx = 1000.0\neye = [-0.95, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\nleg_radius = 0.015\n")], "malformed TOML camera file";
    observe_camera_eye_is_target: Fail, "--camera FILE", "eye = target", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = 1024\nfx = 1000.0\neye = [-0.95, 0.0, 0.5]\ntarget = [-0.95, 0.0, 0.5]\nleg_radius = 0.015\n")], "coincide";
    observe_camera_up_parallel: Fail, "--camera FILE", "up parallel to the optical axis", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = 1024\nfx = 1000.0\neye = [-0.95, 0.0, 0.5]\ntarget = [-0.95, 0.0, -0.5]\nleg_radius = 0.015\n")], "parallel to the optical axis";
    observe_camera_radius_negative: Fail, "--camera FILE", "negative leg radius", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = 1024\nfx = 1000.0\neye = [-0.95, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\nleg_radius = -0.015\n")], "radius of leg 1 must be finite and positive";
    observe_camera_radius_zero: Fail, "--camera FILE", "a zero leg radius in leg_radii", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = 1024\nfx = 1000.0\neye = [-0.95, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\nleg_radii = [0.015, 0.015, 0.015, 0.0, 0.015, 0.015]\n")], "radius of leg 4 must be finite and positive";
    observe_camera_radii_count: Fail, "--camera FILE", "leg_radii of 5 values", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = 1024\nfx = 1000.0\neye = [-0.95, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\nleg_radii = [0.015, 0.015, 0.015, 0.015, 0.015]\n")], "invalid length 5";
    observe_camera_no_radius: Fail, "--camera FILE", "no leg radius", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = 1024\nfx = 1000.0\neye = [-0.95, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\n")], "needs `leg_radius` or `leg_radii`";
    observe_camera_no_pose: Fail, "--camera FILE", "no pose", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = 1024\nfx = 1000.0\nleg_radius = 0.015\n")], "needs a pose";
    observe_camera_two_poses: Fail, "--camera FILE", "look-at and position + quaternion", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = 1024\nfx = 1000.0\neye = [-0.95, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\nleg_radius = 0.015\nposition = [1.0, 0.0, 0.0]\nquaternion = [1.0, 0.0, 0.0, 0.0]\n")], "not both";
    observe_camera_quaternion_not_unit: Fail, "--camera FILE", "quaternion of norm 2", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = 1024\nfx = 1000.0\nposition = [-1.0, 0.0, 0.3]\nquaternion = [2.0, 0.0, 0.0, 0.0]\nleg_radius = 0.015\n")], "is not unit";
    observe_camera_unknown_key: Fail, "--camera FILE", "unknown key", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = 1024\nfx = 1000.0\neye = [-0.95, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\nleg_radius = 0.015\nfocal = 3\n")], "unknown field";
    observe_camera_malformed: Fail, "--camera FILE", "malformed TOML", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = [1280\n")], "malformed TOML camera file";
    observe_camera_bad_extent: Fail, "--camera FILE", "visible_extent [0.8, 0.2]", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = 1024\nfx = 1000.0\neye = [-0.95, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\nleg_radius = 0.015\nvisible_extent = [0.8, 0.2]\n")], "visible_extent";
    observe_camera_inside_leg: Fail, "--camera FILE", "camera inside a leg cylinder", ["observe", "--pose=0,0,0.3", "--camera", "{dir}/cam.toml"], [("cam.toml", b"width = 1280\nheight = 1024\nfx = 1000.0\neye = [0.694075, 0.358264, -0.822459]\ntarget = [0.0, 0.0, 0.3]\nleg_radius = 0.015\n")], "inside the cylinder of leg 1";
    robot_camera_table_bad: Fail, "--robot FILE", "a [camera] table with fx = -1", ["observe", "--pose=0,0,0.3", "--robot", "{dir}/robot.toml"], [("robot.toml", b"[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n[camera]\nwidth = 1280\nheight = 1024\nfx = -1.0\neye = [-0.95, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\nleg_radius = 0.015\n")], "focal length fx";
    observe_no_camera: Fail, "observe", "robot file without a camera, no --camera", ["observe", "--pose=0,0,0.3", "--robot", "{dir}/robot.toml"], [("robot.toml", b"[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n")], "no camera";
    observe_sigma_negative: Fail, "observe --sigma-px", "negative", ["observe", "--pose=0,0,0.3", "--sigma-px", "-0.1"], [], "--sigma-px must be finite and non-negative";
    observe_sigma_nan: Fail, "observe --sigma-px", "NaN", ["observe", "--pose=0,0,0.3", "--sigma-px", "nan"], [], "--sigma-px must be finite";
    observe_points_one: Fail, "observe --points", "1", ["observe", "--pose=0,0,0.3", "--points", "1"], [], "edge points per limb must be 2";
    observe_png_unsupported: Fail, "observe --png", "not .png or .svg", ["observe", "--pose=0,0,0.3", "--png", "{dir}/x.jpg"], [], "unsupported file type";
    observe_pose_nan: Fail, "observe --pose", "NaN", ["observe", "--pose=0,0,nan"], [], "not finite";
    fk_limbs_not_a_line: Fail, "fk --limbs", "a = b = 0", ["fk", "--legs", "1,2,4", "--limbs=0,0,1;1,0,-700|0.6,0.8,-900;0.6,0.8,-950|-0.8,0.6,100;-0.8,0.6,130"], [], "is not a line (a = b = 0";
    fk_limbs_nan: Fail, "fk --limbs", "NaN", ["fk", "--legs", "1,2,4", "--limbs=nan,0,1;1,0,-700|0.6,0.8,-900;0.6,0.8,-950|-0.8,0.6,100;-0.8,0.6,130"], [], "not finite";
    fk_limbs_same_line: Fail, "fk --limbs", "the same line twice", ["fk", "--legs", "1,2,4", "--limbs=1,0,-700;2,0,-1400|0.6,0.8,-900;0.6,0.8,-950|-0.8,0.6,100;-0.8,0.6,130"], [], "same line";
    fk_limbs_two_legs: Fail, "fk --limbs", "limbs of 2 legs", ["fk", "--legs", "1,2,4", "--limbs=1,0,-600;1,0,-700|0.6,0.8,-900;0.6,0.8,-950"], [], "limbs of 3 legs";
    fk_limbs_one_line: Fail, "fk --limbs", "one line for a leg", ["fk", "--legs", "1,2,4", "--limbs=1,0,-600|0.6,0.8,-900;0.6,0.8,-950|-0.8,0.6,100;-0.8,0.6,130"], [], "needs 2 limb lines";
    fk_limbs_two_numbers: Fail, "fk --limbs", "a line of 2 numbers", ["fk", "--legs", "1,2,4", "--limbs=1,0;1,0,-600|0.6,0.8,-900;0.6,0.8,-950|-0.8,0.6,100;-0.8,0.6,130"], [], "needs 3 coefficients";
    fk_limbs_not_a_number: Fail, "fk --limbs", "not a number", ["fk", "--legs", "1,2,4", "--limbs=1,x,-600;1,0,-700|0.6,0.8,-900;0.6,0.8,-950|-0.8,0.6,100;-0.8,0.6,130"], [], "not a number";
    fk_limbs_and_directions: Fail, "fk", "--limbs and --directions", ["fk", "--legs", "1,2,4", "--directions=0,0,1;0,0,1;0,0,1", "--limbs=1,0,-600;1,0,-700|0.6,0.8,-900;0.6,0.8,-950|-0.8,0.6,100;-0.8,0.6,130"], [], "cannot be used with";
    fk_directions_with_camera: Fail, "fk --camera", "with --directions", ["fk", "--legs", "1,2,4", "--directions=0,0,1;0,0,1;0,0,1", "--camera", "deltalab"], [], "--camera rebuilds --limbs";
    fk_limbs_no_camera: Fail, "fk --limbs", "robot file without a camera, no --camera", ["fk", "--robot", "{dir}/robot.toml", "--legs", "1,2,4", "--limbs=1,0,-600;1,0,-700|0.6,0.8,-900;0.6,0.8,-950|-0.8,0.6,100;-0.8,0.6,130"], [("robot.toml", b"[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n")], "no camera";
    gsfk_five_lengths: Fail, "gsfk --lengths", "5 lengths", ["gsfk", "--lengths", "0.4,0.4,0.4,0.4,0.4"], [], "6 legs, got 5 lengths";
    gsfk_seven_lengths: Fail, "gsfk --lengths", "7 lengths", ["gsfk", "--lengths", "0.4,0.4,0.4,0.4,0.4,0.4,0.4"], [], "6 legs, got 7 lengths";
    gsfk_length_zero: Fail, "gsfk --lengths", "a zero length", ["gsfk", "--lengths", "0.4,0.4,0,0.4,0.4,0.4"], [], "leg 3 must be positive";
    gsfk_length_negative: Fail, "gsfk --lengths", "a negative length", ["gsfk", "--lengths", "0.4,0.4,-1,0.4,0.4,0.4"], [], "must be positive";
    gsfk_length_nan: Fail, "gsfk --lengths", "NaN", ["gsfk", "--lengths", "0.4,0.4,nan,0.4,0.4,0.4"], [], "not finite";
    gsfk_length_inf: Fail, "gsfk --lengths", "inf", ["gsfk", "--lengths", "0.4,0.4,inf,0.4,0.4,0.4"], [], "not finite";
    gsfk_length_not_a_number: Fail, "gsfk --lengths", "not a number", ["gsfk", "--lengths", "0.4,a,0.4,0.4,0.4,0.4"], [], "not a number";
    gsfk_pose_nan: Fail, "gsfk --pose", "NaN", ["gsfk", "--pose=0,0,nan"], [], "not finite";
    gsfk_no_input: Fail, "gsfk", "neither --lengths, --pose nor --batch", ["gsfk"], [], "--lengths";
    gsfk_lengths_and_pose: Fail, "gsfk", "--lengths and --pose", ["gsfk", "--lengths", "1,1,1,1,1,1", "--pose=0,0,0.3"], [], "cannot be used with";
    gsfk_compare_without_pose: Fail, "gsfk --compare", "without --pose", ["gsfk", "--compare", "--lengths", "1,1,1,1,1,1"], [], "--pose";
    gsfk_robot_missing: Fail, "gsfk --robot", "missing file", ["gsfk", "--robot", "{dir}/missing.toml", "--lengths", "1,1,1,1,1,1"], [], "cannot read robot file";
    gsfk_batch_missing: Fail, "gsfk --batch", "missing file", ["gsfk", "--batch", "{dir}/missing.jsonl"], [], "cannot open batch file";
    gsfk_robot_coincident_legs: Fail, "gsfk --robot", "two legs with the same joints", ["gsfk", "--robot", "{dir}/dup.json", "--lengths", "1,1,1,1,1,1"], [("dup.json", b"{\"base\": [[0,0,0],[1,0,0],[0,1,0],[1,1,0],[2,0,0],[0,0,0]], \"platform\": [[0,0,0],[1,0,0],[0,1,0],[1,1,0],[2,0,0],[0,0,0]]}")], "legs 1 and 6";
    gsfk_robot_one_leg: Fail, "gsfk --robot", "1 joint each", ["gsfk", "--robot", "{dir}/bad.toml", "--lengths", "1,1,1,1,1,1"], [("bad.toml", b"base = [[0,0,0]]\nplatform = [[0,0,0]]\n")], "6 legs";
    batch_limbs_not_a_line: Batch, "fk --batch (line)", "limbs: a = b = 0", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"limbs\": [[[0,0,1],[1,0,-700]],[[0.6,0.8,-900],[0.6,0.8,-950]],[[-0.8,0.6,100],[-0.8,0.6,130]]]}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "not a line";
    batch_limbs_two_legs: Batch, "fk --batch (line)", "limbs of 2 legs", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"limbs\": [[[1,0,-600],[1,0,-700]],[[0.6,0.8,-900],[0.6,0.8,-950]]]}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "limbs of 3 legs";
    batch_limbs_and_pose: Batch, "fk --batch (line)", "limbs and pose", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"pose\": {\"position\": [0,0,0.3]}, \"limbs\": [[[1,0,-600],[1,0,-700]],[[0.6,0.8,-900],[0.6,0.8,-950]],[[-0.8,0.6,100],[-0.8,0.6,130]]]}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "exactly one of";
    batch_limbs_two_numbers: Batch, "fk --batch (line)", "a limb line of 2 numbers", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"limbs\": [[[1,0],[1,0,-700]],[[0.6,0.8,-900],[0.6,0.8,-950]],[[-0.8,0.6,100],[-0.8,0.6,130]]]}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "invalid length 2";
    batch_robot_camera_bad: Batch, "fk --batch (line)", "robot with a camera of width 0", ["fk", "--batch", "{dir}/batch.jsonl"], [("batch.jsonl", b"{\"id\": 1, \"legs\": [1,2,4], \"pose\": {\"position\": [0,0,0.3]}, \"robot\": {\"symmetric\": {\"base_radius\": 0.27, \"platform_radius\": 0.195, \"base_half_angle_deg\": 4.25, \"platform_half_angle_deg\": 5.885}, \"camera\": {\"width\": 0, \"height\": 10, \"fx\": 10.0, \"eye\": [1,0,0], \"target\": [0,0,0], \"leg_radius\": 0.01}}}\n{\"id\": \"next\", \"legs\": [1,2,4], \"pose\": {\"position\": [-0.1, 0.1, 0.3]}}\n")], "image size";
}

#[test]
fn row_names_are_unique() {
    let mut names: Vec<&str> = ROWS.iter().map(|r| r.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), ROWS.len());
}

/// Prints the table of `docs/bad-input.md` (run with `--ignored --nocapture`).
#[test]
#[ignore]
fn print_table() {
    println!("| command / flag | bad input | what the user gets | exit | test |");
    println!("|---|---|---|---|---|");
    for row in ROWS {
        let out = run(row);
        let msg = message(row, &out).replace('|', "\\|");
        let code = |m: &str| {
            if m.contains('`') {
                format!("`` {m} ``")
            } else {
                format!("`{m}`")
            }
        };
        let msg = match row.kind {
            Kind::Fail => format!("stderr {}", code(&msg)),
            Kind::Batch => format!("output line {}, batch goes on", code(&msg)),
            Kind::Report => format!("exit 0, report line {}", code(msg.trim())),
        };
        println!(
            "| `{}` | {} | {} | {} | `{}` |",
            row.flag,
            row.bad,
            msg,
            out.code.unwrap_or(-1),
            row.name
        );
    }
}

/// Spawns the command with stdout piped, closes the reading end at once and waits: the command
/// must end quietly (exit 0, nothing on stderr), not panic on the closed pipe.
fn closed_pipe(args: &[&str], dir: &Path) {
    let out = legsight_closed_stdout(dir, args);
    let stderr = &out.stderr;
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    assert!(stderr.is_empty(), "{args:?}: {stderr}");
    assert!(out.success(), "{args:?}: {:?}", out.code);
}

#[test]
fn closed_pipe_is_quiet_for_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let line = r#"{"id": 1, "legs": [1,2,4], "pose": {"position": [-0.1, 0.1, 0.3]}}"#;
    let batch = dir.path().join("batch.jsonl");
    std::fs::write(&batch, format!("{line}\n").repeat(200)).unwrap();
    let (f, t) = ("--from=0,0,0.3", "--to=-0.1,0.1,0.3");
    let runs: &[&[&str]] = &[
        &["fk", "--legs", "1,2,4", "--pose=-0.1,0.1,0.3"],
        &["fk", "--legs", "1,2,4", "--pose=-0.1,0.1,0.3", "--json"],
        &["fk", "--batch", batch.to_str().unwrap()],
        &["accuracy", "--legs", "1,2,5", "--pose=0,0,0.4"],
        &["accuracy", "--legs", "1,2,5", "--pose=0,0,0.4", "--json"],
        &[
            "map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:0.1:3", "--y", "0:0.1:3",
        ],
        &[
            "map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:0.1:3", "--y", "0:0.1:3", "--json",
        ],
        &["track", "--legs", "1,2,4", f, t],
        &["track", "--legs", "1,2,4", f, t, "--json"],
        &["simulate", "--legs", "2,3,6", f, t, "--t-end", "0.1"],
        &[
            "simulate", "--legs", "2,3,6", f, t, "--t-end", "0.1", "--json",
        ],
        &["select", f, t],
        &["select", f, t, "--json"],
        &["observe", "--pose=0,0,0.3"],
        &["observe", "--pose=0,0,0.3", "--json"],
        &["gsfk", "--pose=-0.1,0.1,0.3"],
        &["gsfk", "--pose=-0.1,0.1,0.3", "--json"],
    ];
    for args in runs {
        closed_pipe(args, dir.path());
    }
}

#[test]
fn help_and_version_still_exit_zero() {
    for args in [&["--help"][..], &["--version"], &["fk", "--help"]] {
        let out = legsight(args);
        assert!(out.success(), "{args:?}");
        assert!(!out.stdout.is_empty(), "{args:?}");
    }
}
