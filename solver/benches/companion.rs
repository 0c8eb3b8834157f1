//! Criterion bench: degree-8 polynomial roots by the companion eigensolver and by Laguerre's
//! method with deflation (the hidden FK's fast path).
use criterion::{Criterion, criterion_group, criterion_main};
use legsight_solver::roots::companion::{MAX_DEGREE, roots_into};
use legsight_solver::roots::laguerre;
use num_complex::Complex64;
use std::hint::black_box;

/// Ascending coefficients of prod (x - r) for a conjugation-closed root set.
fn poly_from_roots(rs: &[Complex64]) -> Vec<f64> {
    let mut p = vec![Complex64::new(1.0, 0.0)];
    for &r in rs {
        let mut q = vec![Complex64::new(0.0, 0.0); p.len() + 1];
        for (k, &a) in p.iter().enumerate() {
            q[k + 1] += a;
            q[k] -= a * r;
        }
        p = q;
    }
    p.iter().map(|z| z.re).collect()
}

fn bench(c: &mut Criterion) {
    let c64 = Complex64::new;
    // A typical octic of the hidden-robot model: 4 real roots and 2 complex pairs.
    let typical = poly_from_roots(&[
        c64(0.42, 0.0),
        c64(0.77, 0.0),
        c64(1.31, 0.0),
        c64(-0.58, 0.0),
        c64(0.9, 0.35),
        c64(0.9, -0.35),
        c64(-0.2, 1.1),
        c64(-0.2, -1.1),
    ]);
    let mut out = [Complex64::new(0.0, 0.0); MAX_DEGREE];
    c.bench_function("roots_into degree 8 (typical)", |b| {
        b.iter(|| roots_into(black_box(&typical), black_box(&mut out)).unwrap())
    });
    // Reference under the same machine load: nalgebra's general eigensolver on the same
    // (unbalanced) companion matrix (it returns on this input; it hangs on x^8-1 and others).
    let mut m = nalgebra::DMatrix::<f64>::zeros(8, 8);
    for j in 0..8 {
        m[(0, j)] = -typical[7 - j] / typical[8];
    }
    for i in 1..8 {
        m[(i, i - 1)] = 1.0;
    }
    c.bench_function(
        "nalgebra complex_eigenvalues degree 8 (typical, reference)",
        |b| b.iter(|| black_box(&m).clone().complex_eigenvalues()),
    );
    let mut x8m1 = [0.0; 9];
    x8m1[0] = -1.0;
    x8m1[8] = 1.0;
    c.bench_function("roots_into x^8-1", |b| {
        b.iter(|| roots_into(black_box(&x8m1), black_box(&mut out)).unwrap())
    });
    let random = [0.31, -1.2, 0.75, 1.9, -0.44, 0.08, -1.63, 0.52, 1.0];
    c.bench_function("roots_into degree 8 (random coefficients)", |b| {
        b.iter(|| roots_into(black_box(&random), black_box(&mut out)).unwrap())
    });
    for (name, coeffs) in [
        ("typical", &typical[..]),
        ("random coefficients", &random[..]),
    ] {
        for polish in [false, true] {
            let label = if polish { ", polished" } else { "" };
            c.bench_function(&format!("laguerre degree 8 ({name}{label})"), |b| {
                b.iter(|| {
                    laguerre::roots_into(black_box(coeffs), black_box(&mut out), polish).unwrap()
                })
            });
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
