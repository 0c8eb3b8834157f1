//! Certification of solutions of 3-variable complex quadratic systems (6 real unknowns).

#![allow(clippy::needless_range_loop)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use legsight_certify::{
    CertifyOptions, ComplexQuadraticSystem, certify_complex, check_solution_set,
};
use num_complex::Complex64;

/// Small deterministic generator (splitmix64), uniform in [-1, 1].
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    fn c(&mut self) -> Complex64 {
        Complex64::new(self.next(), self.next())
    }
}

/// Three random complex quadrics with the known root `root` (constant terms chosen to vanish
/// there), returned with `root` perturbed by 1e-12 as the approximate zero.
fn random_system(seed: u64) -> (ComplexQuadraticSystem<3>, [Complex64; 3]) {
    let mut r = Rng(seed);
    let zero = Complex64::new(0.0, 0.0);
    let mut q = [[[zero; 3]; 3]; 3];
    let mut lin = [[zero; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            for k in j..3 {
                q[i][j][k] = r.c();
            }
            lin[i][j] = r.c();
        }
    }
    let root = [r.c(), r.c(), r.c()];
    let tmp = ComplexQuadraticSystem::new(q, lin, [zero; 3]);
    let v = legsight_certify::ComplexIntervalSystem::eval_point(&tmp, &root);
    let sys = ComplexQuadraticSystem::new(q, lin, [-v[0], -v[1], -v[2]]);
    let approx = root.map(|z| z + Complex64::new(1e-12, -1e-12));
    (sys, approx)
}

/// A product system fᵢ = (aᵢ·z + bᵢ)(cᵢ·z + dᵢ): all 2³ = 8 roots come from 3×3 linear solves.
fn product_system(seed: u64) -> (ComplexQuadraticSystem<3>, Vec<[Complex64; 3]>) {
    let mut r = Rng(seed);
    let zero = Complex64::new(0.0, 0.0);
    let forms: Vec<[([Complex64; 3], Complex64); 2]> = (0..3)
        .map(|_| {
            [
                ([r.c(), r.c(), r.c()], r.c()),
                ([r.c(), r.c(), r.c()], r.c()),
            ]
        })
        .collect();
    let mut q = [[[zero; 3]; 3]; 3];
    let mut lin = [[zero; 3]; 3];
    let mut cst = [zero; 3];
    for i in 0..3 {
        let [(a, b), (c, d)] = forms[i];
        for j in 0..3 {
            for k in j..3 {
                q[i][j][k] = if j == k {
                    a[j] * c[j]
                } else {
                    a[j] * c[k] + a[k] * c[j]
                };
            }
            lin[i][j] = a[j] * d + c[j] * b;
        }
        cst[i] = b * d;
    }
    let mut roots = Vec::new();
    for choice in 0..8 {
        let mut m = [[zero; 3]; 3];
        let mut rhs = [zero; 3];
        for i in 0..3 {
            let (a, b) = forms[i][(choice >> i) & 1];
            m[i] = a;
            rhs[i] = -b;
        }
        let inv = legsight_certify::linalg::inverse_complex(&m).unwrap();
        roots.push(legsight_certify::linalg::cmat_vec(&inv, &rhs));
    }
    (ComplexQuadraticSystem::new(q, lin, cst), roots)
}

fn bench(c: &mut Criterion) {
    let opts = CertifyOptions::default();
    let (sys, approx) = random_system(7);
    let cert = certify_complex(&sys, &approx, &opts);
    assert!(cert.status.is_unique(), "{cert:?}");
    eprintln!(
        "iterations: {}, width {:e}",
        cert.iterations,
        cert.enclosure[0].width()
    );
    c.bench_function("certify one root, 3 complex quadrics", |b| {
        b.iter(|| certify_complex(black_box(&sys), black_box(&approx), &opts))
    });
    let opts0 = CertifyOptions {
        newton_steps: 0,
        ..opts
    };
    c.bench_function("certify one root, no Newton step", |b| {
        b.iter(|| certify_complex(black_box(&sys), black_box(&approx), &opts0))
    });
    let (psys, roots) = product_system(11);
    let certs: Vec<_> = roots
        .iter()
        .map(|z| certify_complex(&psys, z, &opts))
        .collect();
    assert!(check_solution_set(&certs, 8).complete);
    c.bench_function("certify 8 roots + completeness check", |b| {
        b.iter(|| {
            let certs: Vec<_> = roots
                .iter()
                .map(|z| certify_complex(black_box(&psys), z, &opts))
                .collect();
            check_solution_set(&certs, 8)
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
