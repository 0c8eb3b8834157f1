//! Cross-check of the GS forward geometry (`legsight_solver::gs`, issue 18) against PHCpack
//! (`phc -b`, an independent blackbox homotopy solver): for Dietmaier's platform and two
//! seeded random platforms, the normalised Study system in the chart `e0 = 1` (seven quadrics
//! in `e1, e2, e3, g0, g1, g2, g3`, named `x1, x2, x3, y0, y1, y2, y3` for PHCpack) is solved
//! by `phc -b`, and its regular finite solutions must be exactly our certified ones: the same
//! number (40), matched one to one (relative distance <= 1e-6), with the same real flags.
//! Skipped with a message when `phc` is not on `PATH`.

use crate::common::{random_pose, random_robot};
use crate::phcpack::{find_phc, phc_blackbox};
use legsight_solver::gs::certified::dense_quadrics;
use legsight_solver::gs::problem::Problem;
use legsight_solver::gs::study::ZERO;
use legsight_solver::gs::{self, GsOptions, GsPlatform};
use legsight_testkit::Lcg;
use num_complex::Complex64;
use std::path::Path;

/// `e1, e2, e3, g0, g1, g2, g3` (PHCpack reads `e` as an exponent: renamed).
const NAMES: [&str; 7] = ["x1", "x2", "x3", "y0", "y1", "y2", "y3"];
const MATCH_TOL: f64 = 1e-6;
const REAL_TOL: f64 = 1e-8;

/// The system in PHCpack's input format: the Study quadric and the six legs with `e0 = 1`.
fn phc_input(problem: &Problem) -> String {
    let legs = problem.params.map(|p| p.quadric());
    let one = Complex64::new(1.0, 0.0);
    let d = dense_quadrics(&legs, &[one, ZERO, ZERO, ZERO], ZERO, one);
    let name = |k: usize| if k == 0 { None } else { Some(NAMES[k - 1]) };
    let mut s = String::from("7\n");
    for i in 1..8 {
        let mut terms = Vec::new();
        let mut constant = d.cst[i].re;
        for j in 0..8 {
            let lin = d.lin[i][j].re;
            match name(j) {
                None => constant += lin,
                Some(v) if lin != 0.0 => terms.push(format!("({lin:.17e})*{v}")),
                Some(_) => {}
            }
            for k in j..8 {
                let q = d.quad[i][j][k].re;
                if q == 0.0 {
                    continue;
                }
                match (name(j), name(k)) {
                    (None, None) => constant += q,
                    (None, Some(v)) | (Some(v), None) => terms.push(format!("({q:.17e})*{v}")),
                    (Some(a), Some(b)) => terms.push(format!("({q:.17e})*{a}*{b}")),
                }
            }
        }
        terms.push(format!("({constant:.17e})"));
        s += &terms.join(" + ");
        s += ";\n";
    }
    s
}

/// The last solution list of a `phc -b` output: `(values, tag)` per solution.
fn parse_phc(text: &str) -> Vec<([(f64, f64); 7], String)> {
    let start = text.rfind("THE SOLUTIONS :").unwrap_or_else(|| {
        panic!(
            "phc output has no solution list:\n{}",
            &text[..text.len().min(3000)]
        )
    });
    let mut out = Vec::new();
    let mut cur: [Option<(f64, f64)>; 7] = [None; 7];
    for line in text[start..].lines() {
        let l = line.trim();
        for (i, name) in NAMES.iter().enumerate() {
            if let Some(rest) = l.strip_prefix(&format!("{name} :")) {
                let nums: Vec<f64> = rest
                    .split_whitespace()
                    .map(|v| v.parse().expect("number"))
                    .collect();
                cur[i] = Some((nums[0], nums[1]));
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
            out.push((cur.map(|c| c.expect("a coordinate")), tag));
            cur = [None; 7];
        }
    }
    out
}

fn check(phc: &Path, dir: &Path, name: &str, platform: &GsPlatform, lengths: &[f64; 6]) {
    let fk = gs::solve(platform, lengths, &GsOptions::certified()).unwrap();
    assert_eq!(
        fk.complete,
        Some(true),
        "{name}: our set is not proved complete"
    );
    let problem = Problem::new(platform, lengths);
    // Ours, in the chart e0 = 1.
    let ours: Vec<([Complex64; 7], bool)> = fk
        .solutions
        .iter()
        .map(|s| {
            let x = s.study;
            (core::array::from_fn(|k| x[k + 1] / x[0]), s.real)
        })
        .collect();
    let phc_sols = parse_phc(&phc_blackbox(phc, dir, name, &phc_input(&problem)));
    let regular: Vec<_> = phc_sols
        .iter()
        .filter(|(_, tag)| tag.contains("regular"))
        .collect();
    assert_eq!(
        regular.len(),
        ours.len(),
        "{name}: PHC found {} regular solutions, we {}",
        regular.len(),
        ours.len()
    );
    let mut used = vec![false; ours.len()];
    for (v, tag) in regular {
        let size = 1.0 + v.iter().fold(0.0f64, |m, z| m.max(z.0.hypot(z.1)));
        let dist = |o: &[Complex64; 7]| {
            (0..7)
                .map(|k| (o[k].re - v[k].0).hypot(o[k].im - v[k].1))
                .fold(0.0, f64::max)
                / size
        };
        let (i, d) = (0..ours.len())
            .filter(|&i| !used[i])
            .map(|i| (i, dist(&ours[i].0)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("an unmatched solution of ours");
        assert!(
            d <= MATCH_TOL,
            "{name}: PHC solution ({tag}) unmatched, nearest at {d:e}"
        );
        used[i] = true;
        let phc_real = v.iter().all(|z| z.1.abs() <= REAL_TOL * size);
        assert_eq!(phc_real, ours[i].1, "{name}: real flags differ ({tag})");
    }
}

#[test]
fn phcpack_agrees_on_the_40_solutions() {
    let Some(phc) = find_phc() else {
        eprintln!("skipped: phc (PHCpack) is not on PATH (apt-get install phcpack)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let dietmaier = GsPlatform::dietmaier();
    let lengths = legsight_solver::gs::DIETMAIER_LENGTHS;
    check(&phc, dir.path(), "dietmaier", &dietmaier, &lengths);
    let mut rng = Lcg(0x05ee_d001_80bc);
    let mut done = 0;
    while done < 2 {
        let Some(robot) = random_robot(&rng.array::<36>(), 1.0) else {
            continue;
        };
        let pose = random_pose(&rng.array::<6>(), 1.0, 0.8);
        let p = GsPlatform::from_robot(&robot);
        check(
            &phc,
            dir.path(),
            &format!("random-{done}"),
            &p,
            &p.lengths(&pose),
        );
        done += 1;
    }
}
