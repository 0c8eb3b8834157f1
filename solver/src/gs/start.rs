//! The stored start problem of the parameter homotopy: a generic complex GS forward problem and
//! all 40 of its solutions, generated once by [`super::monodromy`] (data in `start_data.rs`).
//!
//! The tests prove the data: each stored solution is certified by a Krawczyk test on the start
//! system and the 40 boxes are pairwise disjoint, so the start problem has 40 distinct
//! nonsingular solutions, the generic number: it is a generic member of the family.

use super::homotopy::{LegParams, Params};
use super::monodromy::{ROOT_COUNT, StartData};
use super::start_data::{CHART, PARAMS, SEED, SOLUTIONS};
use super::study::{C, Vec8};

fn c(v: &[f64; 2]) -> C {
    C::new(v[0], v[1])
}

/// The seed the stored data was generated from.
pub fn seed() -> u64 {
    SEED
}

/// The stored start problem's leg parameters.
pub fn params() -> Params {
    core::array::from_fn(|n| {
        let p = &PARAMS[n];
        LegParams {
            a: [c(&p[0]), c(&p[1]), c(&p[2])],
            b: [c(&p[3]), c(&p[4]), c(&p[5])],
            c: c(&p[6]),
        }
    })
}

/// The stored start problem with its solutions.
pub fn data() -> StartData {
    StartData {
        params: params(),
        chart: CHART.map(|v| c(&v)),
        solutions: SOLUTIONS
            .iter()
            .map(|x| -> Vec8 { core::array::from_fn(|k| c(&x[k])) })
            .collect(),
    }
}

/// Whether the stored table holds all [`ROOT_COUNT`] solutions.
pub fn is_complete() -> bool {
    SOLUTIONS.len() == ROOT_COUNT
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gs::certified::dense_quadrics;
    use crate::gs::homotopy::system_of;
    use crate::gs::monodromy;
    use crate::gs::study::ZERO;
    use legsight_certify::{
        CertifyOptions, ComplexQuadraticSystem, certify_complex, check_solution_set,
    };

    /// The stored solutions are 40 certified, pairwise disjoint solutions of the start system
    /// (as evaluated in floating point): the start problem is generic.
    #[test]
    fn stored_start_solutions_are_proved() {
        assert!(is_complete());
        let d = data();
        let sys = system_of(&d.params, &d.chart);
        let dense = dense_quadrics(&sys.legs, &sys.chart, ZERO, C::new(1.0, 0.0));
        let q = ComplexQuadraticSystem::new(dense.quad, dense.lin, dense.cst);
        let o = CertifyOptions::default();
        let certs: Vec<_> = d
            .solutions
            .iter()
            .map(|x| certify_complex(&q, x, &o))
            .collect();
        for (i, c) in certs.iter().enumerate() {
            assert!(
                c.status.is_unique(),
                "start solution {i} not certified: {:?}",
                c.status
            );
        }
        let report = check_solution_set(&certs, ROOT_COUNT);
        assert!(report.complete, "{report:?}");
        for x in &d.solutions {
            assert!(sys.relative_residual(x) < 1e-13);
        }
        assert_eq!(seed(), crate::gs::start_data::SEED);
    }

    /// Regenerates `start_data.rs` (run with `--ignored`; writes the source file, or the file
    /// named by `GS_START_OUT`; the seed is `GS_START_SEED`, default the stored one).
    #[test]
    #[ignore]
    fn regenerate_start_data() {
        let seed = std::env::var("GS_START_SEED")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(SEED);
        let data = monodromy::generate(seed, 1.0, 60, 3).expect("monodromy");
        let path = std::env::var("GS_START_OUT").unwrap_or_else(|_| {
            concat!(env!("CARGO_MANIFEST_DIR"), "/src/gs/start_data.rs").to_string()
        });
        std::fs::write(&path, monodromy::render(&data, seed)).expect("write start_data.rs");
    }
}
