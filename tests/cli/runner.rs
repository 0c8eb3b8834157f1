//! The one process runner of the CLI tests: every module runs the built `legsight` binary through
//! these functions, so that "succeeds", "prints one JSON document" and "fails with a one-line
//! error" mean the same thing in every test.
//!
//! Runs get a null stdin unless one is given ([`legsight_with_stdin`]), inherit the test's working
//! directory unless one is given ([`legsight_in`]), and capture stdout and stderr, which must be
//! UTF-8.

use serde_json::Value;
use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

/// The binary under test, built by cargo for the integration tests.
pub const BIN: &str = env!("CARGO_BIN_EXE_legsight");

/// What one run of the binary gave.
#[derive(Debug)]
pub struct Run {
    /// The exit code (`None` when the process was ended by a signal).
    pub code: Option<i32>,
    /// Everything printed on stdout.
    pub stdout: String,
    /// Everything printed on stderr.
    pub stderr: String,
}

impl Run {
    fn from_output(args: &[&str], o: Output) -> Run {
        let text = |bytes: Vec<u8>, stream: &str| {
            String::from_utf8(bytes).unwrap_or_else(|e| panic!("{args:?}: {stream} not UTF-8: {e}"))
        };
        Run {
            code: o.status.code(),
            stdout: text(o.stdout, "stdout"),
            stderr: text(o.stderr, "stderr"),
        }
    }

    /// Did the command exit with code 0?
    pub fn success(&self) -> bool {
        self.code == Some(0)
    }
}

fn command(args: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.args(args).stdin(Stdio::null());
    c
}

fn output(args: &[&str], c: &mut Command) -> Run {
    let o = c
        .output()
        .unwrap_or_else(|e| panic!("cannot run {BIN}: {e}"));
    Run::from_output(args, o)
}

/// Runs `legsight args` with a null stdin.
pub fn legsight(args: &[&str]) -> Run {
    output(args, &mut command(args))
}

/// Runs `legsight args` in the working directory `dir`, with a null stdin.
pub fn legsight_in(dir: &Path, args: &[&str]) -> Run {
    output(args, command(args).current_dir(dir))
}

/// Runs `legsight args` with `input` on its stdin (written from a thread, so that a command that
/// answers while it reads cannot deadlock on a full pipe).
pub fn legsight_with_stdin(args: &[&str], input: &[u8]) -> Run {
    let mut child = command(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run {BIN}: {e}"));
    let mut stdin = child.stdin.take().expect("piped stdin");
    let input = input.to_vec();
    let writer = std::thread::spawn(move || stdin.write_all(&input));
    let o = child.wait_with_output().expect("wait for legsight");
    writer
        .join()
        .expect("stdin writer")
        .expect("write to legsight's stdin");
    Run::from_output(args, o)
}

/// Runs `legsight args` in `dir` with stdout piped and the reading end closed at once (as
/// `legsight ... | head -0` would); stdout of the result is empty.
pub fn legsight_closed_stdout(dir: &Path, args: &[&str]) -> Run {
    let mut child = command(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run {BIN}: {e}"));
    drop(child.stdout.take());
    let o = child.wait_with_output().expect("wait for legsight");
    Run::from_output(args, o)
}

/// Runs a command that must succeed (exit 0) and returns its stdout.
pub fn ok(args: &[&str]) -> String {
    let r = legsight(args);
    assert!(r.success(), "{args:?} failed ({:?}): {}", r.code, r.stderr);
    r.stdout
}

/// Runs a command that must succeed and print one JSON document; returns the document.
pub fn json(args: &[&str]) -> Value {
    let out = ok(args);
    serde_json::from_str(&out)
        .unwrap_or_else(|e| panic!("{args:?}: not one JSON document ({e}): {out}"))
}

/// Parses every stdout line as a JSON document (the `fk --batch` output).
pub fn json_lines(r: &Run) -> Vec<Value> {
    r.stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON ({e}): {l}")))
        .collect()
}

/// Asserts what bad input must give (docs/bad-input.md): exit code 2 (not 0, not a panic),
/// exactly one stderr line `error: ...` that names `needle` (case-insensitive), nothing on
/// stdout.
pub fn assert_one_line_error(args: &[&str], r: &Run, needle: &str) {
    let err = &r.stderr;
    assert!(!r.success(), "{args:?} succeeded: {}", r.stdout);
    assert_ne!(r.code, Some(101), "{args:?} panicked: {err}");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    assert_eq!(r.code, Some(2), "{args:?}: exit code of bad input: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: error is not one line: {err:?}"
    );
    assert!(err.starts_with("error: "), "{args:?}: {err:?}");
    assert!(
        err.to_lowercase().contains(&needle.to_lowercase()),
        "{args:?}: error {err:?} does not name {needle:?}"
    );
    assert!(
        r.stdout.is_empty(),
        "{args:?} printed to stdout: {}",
        r.stdout
    );
}

/// Runs a command that must fail with a one-line error naming `needle`
/// ([`assert_one_line_error`]).
pub fn fails(args: &[&str], needle: &str) {
    assert_one_line_error(args, &legsight(args), needle);
}
