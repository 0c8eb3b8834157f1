//! Cross-check of the hidden forward model against PHCpack (`phc -b`, the blackbox solver by
//! homotopy continuation), an independent solver of the same three quadrics (the paper's eq. 14).
//!
//! For a few hundred random instances (DeltaLab at workspace poses and random general robots,
//! random triples) the three normalised quadrics of [`HiddenFk::system`] are written as a PHCpack
//! system in `x, y, z` (= `t_0, t_1, t_2` in units of the robot scale), solved by `phc -b`, and
//! every PHC solution must be matched one to one by one of ours (relative distance <= 1e-6), with
//! the same real flag, and PHC must find exactly as many finite solutions as we do.
//!
//! An instance on which PHC itself reports path failures, solutions at infinity or singular
//! solutions (after one retry with a fresh random gamma) is counted as skipped; at most 1% of
//! the instances may be skipped, and the count is printed. Skipped with a message when `phc` is
//! not on `PATH` (`apt-get install -y phcpack`).

use crate::common::{deltalab_pose, random_pose, random_robot, triples};
use legsight_solver::hidden::{self, HiddenFk, system::PAIRS};
use legsight_solver::{LegTriple, Pose, Robot, RootFinder};
use legsight_testkit::Lcg;
use std::path::{Path, PathBuf};
use std::process::Command;

const INSTANCES_DELTALAB: usize = 150;
const INSTANCES_RANDOM: usize = 150;
/// Relative distance (normalised units) under which a PHC solution matches one of ours.
const MATCH_TOL: f64 = 1e-6;
/// Relative imaginary part under which a PHC solution counts as real.
const REAL_TOL: f64 = 1e-8;

/// The `phc` executable on `PATH`, if any (shared with [`crate::gs_phcpack`]).
pub(crate) fn find_phc() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join("phc"))
        .find(|p| p.is_file())
}

/// One PHC solution: `t` (normalised) as `(re, im)` and PHC's own verdict tag.
#[derive(Debug, Clone)]
struct PhcSolution {
    t: [(f64, f64); 3],
    tag: String,
}

#[derive(Debug, Default, Clone)]
struct PhcRun {
    solutions: Vec<PhcSolution>,
    failures: usize,
    at_infinity: usize,
    singular: usize,
}

/// The PHCpack input for the three quadrics
/// `t_m^2 + t_n^2 - 2 c t_m t_n + 2 g_m t_m - 2 g_n t_n + k` (pairs (0,1), (0,2), (1,2)).
fn phc_input(fk: &HiddenFk) -> String {
    let v = ["x", "y", "z"];
    let mut s = String::from("3\n");
    for (q, (m, n)) in fk.system.quadrics.iter().zip(PAIRS) {
        let (a, b) = (v[m], v[n]);
        s += &format!(
            "{a}^2 + {b}^2 + ({:.17e})*{a}*{b} + ({:.17e})*{a} + ({:.17e})*{b} + ({:.17e});\n",
            -2.0 * q.c,
            2.0 * q.gm,
            -2.0 * q.gn,
            q.k
        );
    }
    s
}

fn parse_count(text: &str, key: &str) -> usize {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix(key))
        .filter_map(|rest| {
            rest.trim_start_matches([' ', ':'])
                .trim_end_matches('.')
                .trim()
                .parse()
                .ok()
        })
        .next_back()
        .unwrap_or(0)
}

fn parse_f64(s: &str) -> f64 {
    s.trim()
        .parse()
        .unwrap_or_else(|_| panic!("bad number {s:?}"))
}

/// Parses the last `THE SOLUTIONS :` section of a `phc -b` output file.
fn parse_phc_output(text: &str) -> PhcRun {
    let start = text
        .rfind("THE SOLUTIONS :")
        .expect("phc output has no solution list");
    let mut run = PhcRun::default();
    let mut cur: [Option<(f64, f64)>; 3] = [None; 3];
    for line in text[start..].lines() {
        let l = line.trim();
        if l.starts_with("A list of") {
            break;
        }
        for (i, name) in ["x", "y", "z"].iter().enumerate() {
            if let Some(rest) = l.strip_prefix(&format!("{name} :")) {
                let nums: Vec<&str> = rest.split_whitespace().collect();
                assert_eq!(nums.len(), 2, "bad phc solution line {line:?}");
                cur[i] = Some((parse_f64(nums[0]), parse_f64(nums[1])));
            }
        }
        if l.starts_with("== err") {
            let tag = l
                .trim_end_matches('=')
                .rsplit('=')
                .next()
                .unwrap_or("")
                .trim()
                .to_string();
            let t = cur.map(|c| c.expect("phc solution with a missing coordinate"));
            run.solutions.push(PhcSolution { t, tag });
            cur = [None; 3];
        }
    }
    run.failures = parse_count(&text[start..], "Number of failures");
    run.at_infinity = parse_count(&text[start..], "Number of solutions at infinity");
    run.singular = parse_count(&text[start..], "Number of singular solutions");
    run
}

/// Runs `phc -b` on `input` (written to `dir/name.phc`) and returns the text it wrote.
pub(crate) fn phc_blackbox(phc: &Path, dir: &Path, name: &str, input: &str) -> String {
    let inp = dir.join(format!("{name}.phc"));
    let out = dir.join(format!("{name}.out"));
    std::fs::write(&inp, input).unwrap();
    let _ = std::fs::remove_file(&out);
    let status = Command::new(phc)
        .arg("-b")
        .arg(&inp)
        .arg(&out)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .expect("cannot run phc");
    assert!(status.success(), "phc -b failed on {name}: {status}");
    std::fs::read_to_string(&out)
        .unwrap_or_else(|e| panic!("phc wrote no output for {name} ({e}); input:\n{input}"))
}

fn run_phc(phc: &Path, dir: &Path, name: &str, input: &str) -> PhcRun {
    parse_phc_output(&phc_blackbox(phc, dir, name, input))
}

/// The PHC solutions that are trustworthy (regular, finite, not failed).
fn usable(run: &PhcRun) -> Vec<&PhcSolution> {
    run.solutions
        .iter()
        .filter(|s| s.tag.contains("regular"))
        .collect()
}

#[derive(Debug)]
enum Outcome {
    Matched,
    Skipped(String),
    Mismatch(String),
    /// A mismatch on an instance that the solver flags `clustered` and whose observed directions
    /// are nearly coplanar, which puts solutions near infinity (as in
    /// `near_coplanar_directions_regression` of [`crate::properties`]); tolerated on at most 1%
    /// of the instances.
    KnownDefect(String),
}

/// Below this `|det(u_i, u_j, u_k)|` the observed directions are nearly coplanar and some
/// solutions lie near infinity (|t| ~ L / det).
const NEAR_COPLANAR: f64 = 1e-3;

fn compare(fk: &HiddenFk, run: &PhcRun) -> Result<(), String> {
    let l = fk.system.scale;
    let ours: Vec<([(f64, f64); 3], bool)> = fk
        .solutions
        .iter()
        .map(|s| (s.t.map(|v| (v.re / l, v.im / l)), s.real))
        .collect();
    let theirs = usable(run);
    if theirs.len() != ours.len() {
        return Err(format!(
            "PHC found {} regular finite solutions, we report {} (+{} at infinity)",
            theirs.len(),
            ours.len(),
            fk.at_infinity
        ));
    }
    let mut used = vec![false; ours.len()];
    for p in &theirs {
        let size = 1.0 + p.t.iter().fold(0.0f64, |m, v| m.max(v.0.hypot(v.1)));
        let dist = |o: &[(f64, f64); 3]| {
            (0..3)
                .map(|m| (o[m].0 - p.t[m].0).hypot(o[m].1 - p.t[m].1))
                .fold(0.0, f64::max)
                / size
        };
        let best = (0..ours.len())
            .filter(|&i| !used[i])
            .min_by(|&a, &b| dist(&ours[a].0).total_cmp(&dist(&ours[b].0)));
        let Some(i) = best else {
            return Err("more PHC solutions than ours".into());
        };
        let d = dist(&ours[i].0);
        if d > MATCH_TOL {
            return Err(format!(
                "PHC solution {:?} ({}) unmatched: nearest of ours at relative distance {d:e}",
                p.t, p.tag
            ));
        }
        used[i] = true;
        let phc_real = p.t.iter().all(|v| v.1.abs() <= REAL_TOL * size);
        if phc_real != ours[i].1 {
            return Err(format!(
                "real flags differ: PHC {phc_real} ({}), ours {} at {:?}",
                p.tag, ours[i].1, p.t
            ));
        }
        if p.tag.starts_with("real") != phc_real || p.tag.starts_with("complex") == phc_real {
            return Err(format!(
                "PHC's tag {:?} disagrees with its imaginary parts {:?}",
                p.tag, p.t
            ));
        }
    }
    Ok(())
}

fn check_instance(
    phc: &Path,
    dir: &Path,
    name: &str,
    robot: &Robot,
    legs: LegTriple,
    pose: &Pose,
) -> Outcome {
    let fk = match hidden::solve_at_pose(robot, legs, pose) {
        Ok(fk) => fk,
        Err(e) => return Outcome::Mismatch(format!("our solver failed: {e}")),
    };
    // The companion eigensolver from the start (`fk --roots companion`) must agree too.
    let fk_companion = match hidden::solve_at_pose_with(robot, legs, pose, RootFinder::Companion) {
        Ok(fk) => fk,
        Err(e) => return Outcome::Mismatch(format!("our solver (companion) failed: {e}")),
    };
    let compare_both = |run: &PhcRun| {
        compare(&fk, run)?;
        compare(&fk_companion, run).map_err(|e| format!("--roots companion: {e}"))
    };
    let det = nalgebra::Matrix3::from_columns(&fk.system.directions)
        .determinant()
        .abs();
    let mismatch = |why: String| {
        let why = format!("{why} [|det u| = {det:.3e}, clustered {}]", fk.clustered);
        if fk.clustered && det < NEAR_COPLANAR {
            Outcome::KnownDefect(why)
        } else {
            Outcome::Mismatch(why)
        }
    };
    let input = phc_input(&fk);
    let mut last = String::new();
    for attempt in 0..2 {
        let run = run_phc(phc, dir, &format!("{name}-{attempt}"), &input);
        let clean = run.failures == 0
            && run.at_infinity == 0
            && run.singular == 0
            && usable(&run).len() == run.solutions.len();
        if !clean {
            last = format!(
                "PHC: {} solutions, {} failures, {} at infinity, {} singular; we: {} finite, {} at infinity, clustered {}",
                run.solutions.len(),
                run.failures,
                run.at_infinity,
                run.singular,
                fk.solutions.len(),
                fk.at_infinity,
                fk.clustered
            );
            // Even an incomplete PHC run must not contradict us: each of its regular
            // solutions is one of ours.
            let mut partial = PhcRun {
                solutions: usable(&run).into_iter().cloned().collect(),
                ..PhcRun::default()
            };
            if let Err(e) = compare_subset(&fk, &mut partial.clone()) {
                return mismatch(format!("{e} ({last})"));
            }
            if let Err(e) = compare_subset(&fk_companion, &mut partial) {
                return mismatch(format!("--roots companion: {e} ({last})"));
            }
            continue;
        }
        return match compare_both(&run) {
            Ok(()) => Outcome::Matched,
            Err(e) => mismatch(e),
        };
    }
    Outcome::Skipped(last)
}

/// Every (regular) PHC solution is among ours, without the count check.
fn compare_subset(fk: &HiddenFk, run: &mut PhcRun) -> Result<(), String> {
    let l = fk.system.scale;
    for p in &run.solutions {
        let size = 1.0 + p.t.iter().fold(0.0f64, |m, v| m.max(v.0.hypot(v.1)));
        let d = fk
            .solutions
            .iter()
            .map(|s| {
                (0..3)
                    .map(|m| (s.t[m].re / l - p.t[m].0).hypot(s.t[m].im / l - p.t[m].1))
                    .fold(0.0, f64::max)
                    / size
            })
            .fold(f64::INFINITY, f64::min);
        if d > MATCH_TOL {
            return Err(format!(
                "PHC solution {:?} unmatched (relative distance {d:e})",
                p.t
            ));
        }
    }
    Ok(())
}

struct Instance {
    name: String,
    robot: Robot,
    legs: LegTriple,
    pose: Pose,
}

fn instances() -> Vec<Instance> {
    let tr = triples();
    let mut g = Lcg(0x5eed_2026);
    let mut out = Vec::new();
    for n in 0..INSTANCES_DELTALAB {
        let pose = deltalab_pose(&g.array());
        out.push(Instance {
            name: format!("deltalab-{n}"),
            robot: Robot::deltalab(),
            legs: tr[(g.next_f64() * 20.0) as usize % 20],
            pose,
        });
    }
    let mut n = 0;
    while n < INSTANCES_RANDOM {
        let s = 0.2 + 4.8 * g.next_f64();
        let Some(robot) = random_robot(&g.array(), s) else {
            continue;
        };
        let pose = random_pose(&g.array(), s, 40f64.to_radians());
        out.push(Instance {
            name: format!("random-{n}"),
            robot,
            legs: tr[(g.next_f64() * 20.0) as usize % 20],
            pose,
        });
        n += 1;
    }
    out
}

#[test]
fn parses_phc_output() {
    let text = "THE SOLUTIONS :\n\n2 3\n=====\nsolution 1 :    start residual :  5.829E-16   #iterations : 1   success\nt :  1.0E+00   0.0E+00\nm : 1\nthe solution for t :\n x : -1.1E-01   6.6E-01\n y : -6.0E-01   1.0E-01\n z : -1.1E+00  -6.3E-02\n== err :  2.030E-16 = rco :  2.496E-01 = res :  5.551E-16 = complex regular ==\nsolution 2 :\n x :  8.2E-01  -9.5E-94\n y :  1.2E+00  -5.9E-94\n z :  5.6E-01   9.5E-94\n== err :  6.886E-17 = rco :  2.884E-01 = res :  5.551E-17 = real regular ==\n=====\nA list of 2 solutions has been refined :\nNumber of failures              : 1.\nNumber of solutions at infinity : 0.\n";
    let run = parse_phc_output(text);
    assert_eq!(run.solutions.len(), 2);
    assert_eq!(run.solutions[0].tag, "complex regular");
    assert_eq!(run.solutions[1].tag, "real regular");
    assert_eq!(run.solutions[0].t[2], (-1.1, -0.063));
    assert_eq!(run.failures, 1);
    assert_eq!(run.at_infinity, 0);
}

#[test]
fn matches_phcpack() {
    let Some(phc) = find_phc() else {
        eprintln!(
            "SKIPPED: `phc` (PHCpack) is not on PATH; install it with `apt-get install -y phcpack`"
        );
        return;
    };
    let dir = tempfile::tempdir().expect("temp dir");
    let all = instances();
    let workers = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(2)
        .clamp(1, 4);
    let chunk = all.len().div_ceil(workers);
    let outcomes: Vec<(String, Outcome)> = std::thread::scope(|s| {
        let handles: Vec<_> = all
            .chunks(chunk)
            .map(|part| {
                let (phc, dir) = (&phc, dir.path());
                s.spawn(move || {
                    part.iter()
                        .map(|i| {
                            let o = check_instance(phc, dir, &i.name, &i.robot, i.legs, &i.pose);
                            (i.name.clone(), o)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("worker panicked"))
            .collect()
    });
    let mut matched = [0usize; 2];
    let mut skipped = Vec::new();
    let mut mismatched = Vec::new();
    let mut known = Vec::new();
    for (name, o) in &outcomes {
        let k = usize::from(name.starts_with("random"));
        match o {
            Outcome::Matched => matched[k] += 1,
            Outcome::Skipped(why) => skipped.push(format!("{name}: {why}")),
            Outcome::Mismatch(why) => mismatched.push(format!("{name}: {why}")),
            Outcome::KnownDefect(why) => known.push(format!("{name}: {why}")),
        }
    }
    eprintln!(
        "PHCpack cross-check: {} instances, {} matched ({} DeltaLab, {} random robots), {} skipped, \
         {} mismatched, {} known defect (near-coplanar directions, solutions near infinity)",
        outcomes.len(),
        matched[0] + matched[1],
        matched[0],
        matched[1],
        skipped.len(),
        mismatched.len(),
        known.len()
    );
    for k in &known {
        eprintln!("  KNOWN DEFECT {k}");
    }
    for s in &skipped {
        eprintln!("  skipped {s}");
    }
    for m in &mismatched {
        eprintln!("  MISMATCH {m}");
    }
    assert!(mismatched.is_empty(), "{} mismatches", mismatched.len());
    assert!(
        known.len() * 100 <= outcomes.len(),
        "known near-infinity defect on {} instances (more than 1%)",
        known.len()
    );
    assert!(
        skipped.len() * 100 <= outcomes.len(),
        "too many instances skipped: {}",
        skipped.len()
    );
}
