//! The start problem and its 40 solutions, found once by monodromy and stored as data
//! ([`super::start`]); this module regenerates them.
//!
//! 1. A random complex problem with one known solution: draw a random Study point `x0` (random
//!    complex `e`, random `g` projected onto the Study quadric `e.g = 0`) and random complex leg
//!    points `a_n`, `b_n`; the leg quadrics are linear in `c_n`, so
//!    `c_n = -(4 g.g + g^T K_n e + e^T S_n e) / (e.e)` makes `x0` a solution.
//! 2. Monodromy loops: for two fresh random complex problems `q_A`, `q_B`, every known solution
//!    is tracked around the triangle `q0 -> q_A -> q_B -> q0` (straight segments). The loop
//!    permutes the solutions of `q0`, so end points not yet known are new solutions.
//! 3. Stop at 40 solutions, the generic number of the GS forward geometry (Raghavan 1993,
//!    Ronga and Vust 1995, Lazard 1993, Wampler 1996), then run further loops that must find no
//!    41st (the tests also prove the 40 with Krawczyk certificates).

use super::homotopy::{Homotopy, LegParams, Params, system_of};
use super::quat::dot4;
use super::rng::SplitMix;
use super::study::{C, LegQuadric, Vec8, ZERO, split, to_chart};
use super::track::{TrackOptions, distance, polish, track};
use thiserror::Error;

/// Why the monodromy did not give the start data.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum MonodromyError {
    /// The given start solution lies on the hyperplane at infinity of the drawn chart.
    #[error("start solution at infinity of the chart")]
    StartAtInfinity,
    /// More distinct solutions than the generic number: the start problem is not generic
    /// (or two end points of one solution were not recognised as one).
    #[error("monodromy found {found} solutions, more than the generic {ROOT_COUNT}")]
    TooMany {
        /// Distinct solutions found.
        found: usize,
    },
    /// The loops ran out before all solutions were found.
    #[error("monodromy found {found} of {ROOT_COUNT} solutions in {loops} loops")]
    Incomplete {
        /// Distinct solutions found.
        found: usize,
        /// Loops run.
        loops: usize,
    },
}

/// The generic number of solutions (assembly modes over the complex numbers).
pub const ROOT_COUNT: usize = 40;

/// A start problem with all its solutions in a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct StartData {
    /// The complex leg parameters of the start problem.
    pub params: Params,
    /// The chart `h` the solutions are scaled to (`h.e = 1`).
    pub chart: [C; 4],
    /// The solutions.
    pub solutions: Vec<Vec8>,
}

/// A random complex problem (leg points complex Gaussian of modulus about 0.7, constants about 1)
/// with one known solution in the chart.
pub fn random_problem_with_solution(
    rng: &mut SplitMix,
    chart: &[C; 4],
    imag: f64,
) -> (Params, Vec8) {
    let mut z = |s: f64| {
        let v = rng.complex_gaussian();
        C::new(v.re, imag * v.im) * s
    };
    let e: [C; 4] = core::array::from_fn(|_| z(1.0));
    let g0: [C; 4] = core::array::from_fn(|_| z(0.3));
    let t = dot4(&e, &g0) / dot4(&e, &e);
    let g: [C; 4] = core::array::from_fn(|k| g0[k] - e[k] * t);
    let mut x: Vec8 = core::array::from_fn(|k| if k < 4 { e[k] } else { g[k - 4] });
    x = to_chart(&x, chart).unwrap_or(x);
    let (e, g) = split(&x);
    let params = core::array::from_fn(|_| {
        let a: [C; 3] = core::array::from_fn(|_| z(0.5));
        let b: [C; 3] = core::array::from_fn(|_| z(0.5));
        let q = LegQuadric::new(&a, &b, ZERO, ZERO);
        let c = -q.value(&e, &g) / dot4(&e, &e);
        LegParams { a, b, c }
    });
    (params, x)
}

/// Random complex leg parameters (no solution known).
pub fn random_params(rng: &mut SplitMix) -> Params {
    core::array::from_fn(|_| LegParams {
        a: core::array::from_fn(|_| rng.complex_gaussian() * 0.5),
        b: core::array::from_fn(|_| rng.complex_gaussian() * 0.5),
        c: rng.complex_gaussian(),
    })
}

/// Tracks `x` around the loop `q0 -> qa -> qb -> q0`; `None` if a segment fails.
fn around(q0: &Params, qa: &Params, qb: &Params, chart: [C; 4], x: &Vec8) -> Option<Vec8> {
    let opts = TrackOptions {
        max_step: 0.1,
        corrector_iterations: 3,
        ..TrackOptions::default()
    };
    let one = C::new(1.0, 0.0);
    let mut y = *x;
    for (from, to) in [(q0, qa), (qa, qb), (qb, q0)] {
        let end = track(&Homotopy::new(from, to, one), &y, &opts);
        if end.failure.is_some() {
            return None;
        }
        y = to_chart(&end.x, &chart)?;
    }
    let p = polish(&system_of(q0, &chart), &y, 10);
    p.converged.then_some(p.x)
}

/// Monodromy from a given start problem with one known solution (see [`generate`]).
pub fn generate_from(
    seed: u64,
    q0: Params,
    x0: Vec8,
    max_loops: usize,
    extra_loops: usize,
) -> Result<StartData, MonodromyError> {
    // The same head as `generate`: the two differ only in the start problem they hand to
    // `seeded_loops`, which holds the rest.
    seeded_loops(seed, max_loops, extra_loops, |_, chart| {
        let x0 = to_chart(&x0, chart).ok_or(MonodromyError::StartAtInfinity)?;
        Ok((q0, x0))
    })
}

/// Runs the monodromy of the module docs from `seed`: `extra_loops` loops after the 40th
/// solution, at most `max_loops` in all. Fails ([`MonodromyError`]) when the loops do not
/// find exactly [`ROOT_COUNT`] solutions.
pub fn generate(
    seed: u64,
    imag: f64,
    max_loops: usize,
    extra_loops: usize,
) -> Result<StartData, MonodromyError> {
    // The same head as `generate_from`; the start problem is drawn here.
    seeded_loops(seed, max_loops, extra_loops, |rng, chart| {
        Ok(random_problem_with_solution(rng, chart, imag))
    })
}

/// [`loops`] in a random chart drawn from `seed`'s generator, from the start problem and
/// solution (in that chart) that `start` makes with the same generator.
fn seeded_loops(
    seed: u64,
    max_loops: usize,
    extra_loops: usize,
    start: impl FnOnce(&mut SplitMix, &[C; 4]) -> Result<(Params, Vec8), MonodromyError>,
) -> Result<StartData, MonodromyError> {
    let mut rng = SplitMix(seed);
    let chart: [C; 4] = core::array::from_fn(|_| rng.complex_gaussian());
    let (q0, x0) = start(&mut rng, &chart)?;
    loops(&mut rng, q0, chart, x0, max_loops, extra_loops)
}

/// The monodromy loops from the start problem `q0` with the known solution `x0` (in `chart`):
/// each loop `q0 -> qa -> qb -> q0` through two random problems carries every known solution
/// around and keeps the end points not yet known; stops `extra_loops` loops after the
/// [`ROOT_COUNT`]-th solution.
fn loops(
    rng: &mut SplitMix,
    q0: Params,
    chart: [C; 4],
    x0: Vec8,
    max_loops: usize,
    extra_loops: usize,
) -> Result<StartData, MonodromyError> {
    let mut known = vec![x0];
    let mut after = 0;
    for _ in 0..max_loops {
        let qa = random_params(rng);
        let qb = random_params(rng);
        let mut fresh = Vec::new();
        for x in &known {
            if let Some(y) = around(&q0, &qa, &qb, chart, x)
                && !known
                    .iter()
                    .chain(fresh.iter())
                    .any(|k| distance(k, &y) < 1e-8)
            {
                fresh.push(y);
            }
        }
        known.extend(fresh);
        if known.len() > ROOT_COUNT {
            return Err(MonodromyError::TooMany { found: known.len() });
        }
        if known.len() == ROOT_COUNT {
            after += 1;
            if after > extra_loops {
                return Ok(StartData {
                    params: q0,
                    chart,
                    solutions: known,
                });
            }
        }
    }
    Err(MonodromyError::Incomplete {
        found: known.len(),
        loops: max_loops,
    })
}

fn c_lit(z: &C) -> String {
    format!("[{:?}, {:?}]", z.re, z.im)
}

/// The Rust source of [`super::start`]'s data table for `data` (the file
/// `solver/src/gs/start_data.rs`).
pub fn render(data: &StartData, seed: u64) -> String {
    let mut s = String::new();
    s += "// The start problem of the GS parameter homotopy and its 40 solutions, generated by\n";
    s += &format!(
        "// `legsight_solver::gs::monodromy::generate({seed}, ..)` (run the ignored test\n\
         // `gs::start::tests::regenerate_start_data` to rewrite this file). Do not edit.\n\n"
    );
    s += &format!("/// Seed of the monodromy run.\npub const SEED: u64 = {seed};\n\n");
    s += "/// The chart `h` (`h.e = 1`) of the stored solutions, `[re, im]`.\n";
    s += "pub const CHART: [[f64; 2]; 4] = [";
    s += &data.chart.iter().map(c_lit).collect::<Vec<_>>().join(", ");
    s += "];\n\n";
    s += "/// Leg parameters `a` (3), `b` (3), `c` of the start problem, `[re, im]`.\n";
    s += "pub const PARAMS: [[[f64; 2]; 7]; 6] = [\n";
    for p in &data.params {
        let vals: Vec<String> =
            p.a.iter()
                .chain(p.b.iter())
                .chain(std::iter::once(&p.c))
                .map(c_lit)
                .collect();
        s += &format!("    [{}],\n", vals.join(", "));
    }
    s += "];\n\n";
    s += "/// The 40 solutions `(e0..e3, g0..g3)` in the chart, `[re, im]`.\n";
    s += &format!(
        "pub const SOLUTIONS: [[[f64; 2]; 8]; {}] = [\n",
        data.solutions.len()
    );
    for x in &data.solutions {
        let vals: Vec<String> = x.iter().map(c_lit).collect();
        s += &format!("    [{}],\n", vals.join(", "));
    }
    s += "];\n";
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refusals_are_typed() {
        assert_eq!(
            generate(3, 1.0, 0, 0).unwrap_err(),
            MonodromyError::Incomplete { found: 1, loops: 0 }
        );
        let mut rng = SplitMix(4);
        let q0 = random_params(&mut rng);
        // x = 0 has h.e = 0 in every chart.
        assert_eq!(
            generate_from(5, q0, [ZERO; 8], 1, 0).unwrap_err(),
            MonodromyError::StartAtInfinity
        );
        assert!(
            MonodromyError::TooMany { found: 41 }
                .to_string()
                .contains("more than the generic 40")
        );
    }
}
