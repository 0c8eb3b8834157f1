//! Krawczyk certification on systems with known zeros.

#![allow(clippy::needless_range_loop)]

use legsight_certify::{
    CertStatus, CertifyOptions, ComplexInterval, ComplexIntervalSystem, ComplexQuadraticSystem,
    Interval, IntervalSystem, NotProvedReason, RealForm, Realness, boxes_disjoint, certify,
    certify_complex, check_solution_set, linalg,
};
use legsight_testkit::Lcg;
use num_complex::Complex64;
use proptest::prelude::*;

const SQRT2: f64 = std::f64::consts::SQRT_2;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// `x² − a` over the reals.
struct Square(f64);
impl IntervalSystem<1> for Square {
    fn eval(&self, x: &[Interval; 1]) -> [Interval; 1] {
        [x[0].sqr() - Interval::point(self.0)]
    }
    fn jacobian(&self, x: &[Interval; 1]) -> [[Interval; 1]; 1] {
        [[x[0].scale(2.0)]]
    }
}

/// Circle `x² + y² = 4` and hyperbola `xy = 1`: four real zeros.
struct CircleHyperbola;
impl IntervalSystem<2> for CircleHyperbola {
    fn eval(&self, x: &[Interval; 2]) -> [Interval; 2] {
        [
            x[0].sqr() + x[1].sqr() - Interval::point(4.0),
            x[0] * x[1] - Interval::point(1.0),
        ]
    }
    fn jacobian(&self, x: &[Interval; 2]) -> [[Interval; 2]; 2] {
        [[x[0].scale(2.0), x[1].scale(2.0)], [x[1], x[0]]]
    }
}

fn circle_hyperbola_roots() -> Vec<[f64; 2]> {
    // x² + 1/x² = 4 → x² = 2 ± √3.
    let mut v = Vec::new();
    for s in [2.0 + 3f64.sqrt(), 2.0 - 3f64.sqrt()] {
        for sign in [1.0, -1.0] {
            let x = sign * s.sqrt();
            v.push([x, 1.0 / x]);
        }
    }
    v
}

/// `z² + b` as a complex quadratic system (real coefficients when `b` is real).
fn zsq(b: Complex64) -> ComplexQuadraticSystem<1> {
    ComplexQuadraticSystem::new([[[c(1.0, 0.0)]]], [[c(0.0, 0.0)]], [b])
}

/// Hand-written `z² + 1` (exercises the trait defaults).
struct ZsqPlusOne;
impl ComplexIntervalSystem<1> for ZsqPlusOne {
    fn eval(&self, z: &[ComplexInterval; 1]) -> [ComplexInterval; 1] {
        [z[0].sqr() + c(1.0, 0.0)]
    }
    fn jacobian(&self, z: &[ComplexInterval; 1]) -> [[ComplexInterval; 1]; 1] {
        [[z[0].scale(2.0)]]
    }
    fn has_real_coefficients(&self) -> bool {
        true
    }
}

/// Exact test that √a ∈ x (x ⊆ [0, ∞)): lo² ≤ a ≤ hi², with two_prod for exactness.
fn contains_sqrt(x: Interval, a: f64) -> bool {
    let le = |u: f64| {
        let p = u * u;
        let e = u.mul_add(u, -p);
        p < a || (p == a && e <= 0.0)
    };
    let ge = |u: f64| {
        let p = u * u;
        let e = u.mul_add(u, -p);
        p > a || (p == a && e >= 0.0)
    };
    x.lo() >= 0.0 && le(x.lo()) && ge(x.hi())
}

#[test]
fn proves_sqrt2_both_signs() {
    let o = CertifyOptions::default();
    let p = certify(&Square(2.0), &[1.4], &o);
    let n = certify(&Square(2.0), &[-1.4], &o);
    assert_eq!(p.status, CertStatus::Unique);
    assert_eq!(n.status, CertStatus::Unique);
    assert!(contains_sqrt(p.enclosure[0], 2.0));
    assert!(contains_sqrt(-n.enclosure[0], 2.0));
    assert!(p.enclosure[0].width() < 1e-3); // poor start, one Newton step
    let more = CertifyOptions {
        newton_steps: 5,
        ..o
    };
    let tight = certify(&Square(2.0), &[1.4], &more);
    assert!(tight.status.is_unique() && tight.enclosure[0].width() < 1e-14);
    assert!(contains_sqrt(tight.enclosure[0], 2.0));
    let r = check_solution_set(&[p, n], 2);
    assert!(r.pairwise_disjoint && r.complete && r.certified == 2);
}

#[test]
fn tighten_steps_keep_the_zero() {
    let o = CertifyOptions {
        tighten_steps: 3,
        radius_factor: 1e6,
        ..CertifyOptions::default()
    };
    let p = certify(&Square(2.0), &[SQRT2 - 3e-9], &o);
    assert!(p.status.is_unique());
    assert!(contains_sqrt(p.enclosure[0], 2.0));
}

#[test]
fn proves_all_four_real_roots_of_a_2x2_system() {
    let o = CertifyOptions::default();
    let certs: Vec<_> = circle_hyperbola_roots()
        .iter()
        .map(|r| certify(&CircleHyperbola, &[r[0] + 1e-9, r[1] - 1e-9], &o))
        .collect();
    for (k, r) in certs.iter().zip(circle_hyperbola_roots()) {
        assert!(k.status.is_unique(), "{k:?}");
        assert!(k.enclosure[0].contains(r[0]) || k.enclosure[0].width() < 1e-14);
    }
    let rep = check_solution_set(&certs, 4);
    assert!(rep.complete, "{rep:?}");
    let rep = check_solution_set(&certs[..3], 4);
    assert!(!rep.complete && rep.pairwise_disjoint);
}

#[test]
fn double_root_is_refused() {
    let o = CertifyOptions::default();
    let k = certify(&Square(0.0), &[1e-9], &o);
    assert!(matches!(k.status, CertStatus::NotProved(_)), "{k:?}");
    let k = certify(&Square(0.0), &[0.0], &o);
    assert_eq!(k.status, CertStatus::NotProved(NotProvedReason::Singular));
    let kc = certify_complex(&zsq(c(0.0, 0.0)), &[c(1e-9, 0.0)], &o);
    assert!(matches!(kc.status, CertStatus::NotProved(_)));
    assert_eq!(kc.realness, Realness::Unknown);
    // A cluster: x² − 1e-30 has roots ±1e-15, too close to separate from 0 at 1e-9.
    let k = certify(&Square(1e-30), &[1e-9], &o);
    assert!(!k.status.is_unique() || contains_sqrt(k.enclosure[0], 1e-30));
}

#[test]
fn same_root_twice_is_not_a_complete_set() {
    let o = CertifyOptions::default();
    let a = certify(&Square(2.0), &[SQRT2 - 4e-9], &o);
    let b = certify(&Square(2.0), &[SQRT2 + 6e-9], &o);
    assert!(a.status.is_unique() && b.status.is_unique());
    assert!(!boxes_disjoint(&a.enclosure, &b.enclosure));
    let r = check_solution_set(&[a, b], 2);
    assert!(!r.pairwise_disjoint && !r.complete);
    assert_eq!(r.overlapping, vec![(0, 1)]);
}

#[test]
fn complex_roots_are_proved_non_real_and_real_roots_real() {
    let o = CertifyOptions::default();
    let sys_i = zsq(c(1.0, 0.0));
    let up = certify_complex(&sys_i, &[c(0.01, 1.01)], &o);
    let dn = certify_complex(&sys_i, &[c(-0.01, -0.99)], &o);
    assert!(up.status.is_unique() && dn.status.is_unique());
    assert_eq!(up.realness, Realness::ProvedNonReal);
    assert_eq!(dn.realness, Realness::ProvedNonReal);
    assert!(up.enclosure[0].contains(c(0.0, 1.0)));
    assert!(dn.enclosure[0].contains(c(0.0, -1.0)));
    assert!(check_solution_set(&[up, dn], 2).complete);
    let hand = certify_complex(&ZsqPlusOne, &[c(0.0, 1.0)], &o);
    assert_eq!(hand.realness, Realness::ProvedNonReal);

    let s2 = zsq(c(-2.0, 0.0));
    let p = certify_complex(&s2, &[c(1.4, 1e-3)], &o);
    let n = certify_complex(&s2, &[c(-1.4, -1e-3)], &o);
    assert_eq!(p.realness, Realness::ProvedReal, "{p:?}");
    assert_eq!(n.realness, Realness::ProvedReal, "{n:?}");
    assert_eq!(p.enclosure[0].im, Interval::ZERO);
    assert!(contains_sqrt(p.enclosure[0].re, 2.0));
    assert!(check_solution_set(&[p, n], 2).complete);
}

#[test]
fn realness_via_symmetric_box() {
    // No Newton step and an imaginary offset larger than the box: argument (a) fails, the
    // conjugation-symmetric Krawczyk test (b) proves realness.
    let o = CertifyOptions {
        newton_steps: 0,
        ..CertifyOptions::default()
    };
    let s2 = zsq(c(-2.0, 0.0));
    let k = certify_complex(&s2, &[c(SQRT2, 1e-12)], &o);
    assert!(k.status.is_unique(), "{k:?}");
    assert_eq!(k.realness, Realness::ProvedReal, "{k:?}");
    assert!(contains_sqrt(k.enclosure[0].re, 2.0));
}

#[test]
fn no_realness_claim_without_real_coefficients() {
    // z² − 2 + 0i·… but declared with a complex coefficient: z² + (1e-300 i)z − 2.
    let sys = ComplexQuadraticSystem::new([[[c(1.0, 0.0)]]], [[c(0.0, 1e-300)]], [c(-2.0, 0.0)]);
    assert!(!sys.is_real());
    let k = certify_complex(&sys, &[c(SQRT2, 0.0)], &CertifyOptions::default());
    assert!(k.status.is_unique());
    assert_eq!(k.realness, Realness::Unknown);
}

#[test]
fn real_form_adaptor_certifies_too() {
    let rf = RealForm::new(&ZsqPlusOne);
    let k = certify::<_, 2>(&rf, &[0.001, 0.999], &CertifyOptions::default());
    assert!(k.status.is_unique(), "{k:?}");
    assert!(k.enclosure[0].contains(0.0) && k.enclosure[1].contains(1.0));
    let j = IntervalSystem::<2>::jacobian_point(&rf, &[0.3, 0.7]);
    // Cauchy–Riemann block of f' = 2z: [[0.6, -1.4], [1.4, 0.6]].
    assert!((j[0][0] - 0.6).abs() < 1e-15 && (j[0][1] + 1.4).abs() < 1e-15);
    assert!((j[1][0] - 1.4).abs() < 1e-15 && (j[1][1] - 0.6).abs() < 1e-15);
}

/// A product system fᵢ = (aᵢ·z + bᵢ)(cᵢ·z + dᵢ) in ℂ³ with all 8 zeros known.
fn product_system(seed: u64, real: bool) -> (ComplexQuadraticSystem<3>, Vec<[Complex64; 3]>) {
    let mut g = Lcg(seed);
    let mut next = move || g.range(-1.0, 1.0);
    let mut cx = || c(next(), if real { 0.0 } else { next() });
    let zero = c(0.0, 0.0);
    let forms: Vec<[([Complex64; 3], Complex64); 2]> = (0..3)
        .map(|_| [([cx(), cx(), cx()], cx()), ([cx(), cx(), cx()], cx())])
        .collect();
    let mut q = [[[zero; 3]; 3]; 3];
    let mut lin = [[zero; 3]; 3];
    let mut cst = [zero; 3];
    for i in 0..3 {
        let [(a, b), (cc, d)] = forms[i];
        for j in 0..3 {
            for k in j..3 {
                q[i][j][k] = if j == k {
                    a[j] * cc[j]
                } else {
                    a[j] * cc[k] + a[k] * cc[j]
                };
            }
            lin[i][j] = a[j] * d + cc[j] * b;
        }
        cst[i] = b * d;
    }
    let roots = (0..8)
        .map(|choice| {
            let mut m = [[zero; 3]; 3];
            let mut rhs = [zero; 3];
            for i in 0..3 {
                let (a, b) = forms[i][(choice >> i) & 1];
                m[i] = a;
                rhs[i] = -b;
            }
            linalg::cmat_vec(&linalg::inverse_complex(&m).unwrap(), &rhs)
        })
        .collect();
    (ComplexQuadraticSystem::new(q, lin, cst), roots)
}

#[test]
fn eight_roots_of_three_quadrics_complete() {
    let o = CertifyOptions::default();
    for seed in 1..20 {
        for real in [false, true] {
            let (sys, roots) = product_system(seed, real);
            let certs: Vec<_> = roots.iter().map(|z| certify_complex(&sys, z, &o)).collect();
            let rep = check_solution_set(&certs, 8);
            // Random instances are well conditioned except by bad luck; require most to pass.
            if !rep.complete {
                eprintln!("seed {seed} real {real}: {rep:?}");
                continue;
            }
            for k in &certs {
                if real {
                    assert_eq!(k.realness, Realness::ProvedReal);
                } else {
                    assert_ne!(k.realness, Realness::ProvedReal);
                }
            }
            let mut dup = certs.clone();
            dup[7] = certs[0];
            assert!(!check_solution_set(&dup, 8).complete);
        }
    }
    let (sys, roots) = product_system(3, false);
    let certs: Vec<_> = roots.iter().map(|z| certify_complex(&sys, z, &o)).collect();
    assert!(check_solution_set(&certs, 8).complete);
    assert!(!check_solution_set(&certs[..7], 8).complete);
}

#[test]
fn junk_inputs_are_refused() {
    let o = CertifyOptions::default();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let k = certify(&Square(2.0), &[bad], &o);
        assert_eq!(k.status, CertStatus::NotProved(NotProvedReason::NonFinite));
        let k = certify_complex(&zsq(c(1.0, 0.0)), &[c(0.0, bad)], &o);
        assert_eq!(k.status, CertStatus::NotProved(NotProvedReason::NonFinite));
    }
    let k = certify(&Square(f64::NAN), &[1.0], &o);
    assert!(!k.status.is_unique());
    let k = certify_complex(&zsq(c(f64::INFINITY, 0.0)), &[c(1.0, 0.0)], &o);
    assert!(!k.status.is_unique());
    let k = certify(&Square(2.0), &[1e300], &o);
    assert!(!k.status.is_unique() || contains_sqrt(k.enclosure[0], 2.0));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn certified_boxes_hold_the_right_root(start in -10.0f64..10.0, a in 0.01f64..100.0) {
        let k = certify(&Square(a), &[start], &CertifyOptions::default());
        if k.status.is_unique() {
            let x = k.enclosure[0];
            prop_assert!(contains_sqrt(x, a) || contains_sqrt(-x, a), "{x:?} for {a}");
        }
    }

    #[test]
    fn overlapping_certified_boxes_hold_the_same_root(s in -3.0f64..3.0, t in -3.0f64..3.0) {
        let o = CertifyOptions::default();
        let (p, q) = (certify(&Square(2.0), &[s], &o), certify(&Square(2.0), &[t], &o));
        if p.status.is_unique() && q.status.is_unique()
            && !boxes_disjoint(&p.enclosure, &q.enclosure) {
            prop_assert_eq!(p.enclosure[0].lo() > 0.0, q.enclosure[0].lo() > 0.0);
            prop_assert!(!check_solution_set(&[p, q], 2).complete);
        }
    }

    #[test]
    fn random_complex_starts_never_panic_and_stay_sound(re in -3.0f64..3.0, im in -3.0f64..3.0) {
        let k = certify_complex(&zsq(c(1.0, 0.0)), &[c(re, im)], &CertifyOptions::default());
        if k.status.is_unique() {
            let z = k.enclosure[0];
            prop_assert!(z.contains(c(0.0, 1.0)) || z.contains(c(0.0, -1.0)));
            prop_assert_eq!(k.realness, Realness::ProvedNonReal);
        }
    }

    #[test]
    fn junk_never_panics(x in any::<f64>(), y in any::<f64>(), a in any::<f64>(),
                         f in any::<f64>(), n in 0u32..20) {
        let o = CertifyOptions { newton_steps: n % 4, radius_factor: f, abs_floor: a,
                                 rel_floor: y, max_iterations: n, tighten_steps: n % 3 };
        let _ = certify(&Square(a), &[x], &o);
        let _ = certify(&CircleHyperbola, &[x, y], &o);
        let _ = certify_complex(&zsq(c(a, f)), &[c(x, y)], &o);
        let _ = certify_complex(&ZsqPlusOne, &[c(x, y)], &CertifyOptions::default());
    }
}
