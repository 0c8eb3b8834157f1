//! The real and complex certification code is written once over both fields. These properties
//! pin the real path, bit for bit, to a reference written directly in real arithmetic (the
//! hand-written real procedure of `certify` and the real Gauss–Jordan elimination, built from
//! the public real building blocks), on random quadratic systems and matrices.

#![allow(clippy::needless_range_loop)]

use legsight_certify::krawczyk::{contracts, krawczyk_with, newton_term};
use legsight_certify::linalg::{inverse, ivec_mid, mat_vec};
use legsight_certify::{
    CertStatus, Certificate, CertifyOptions, Interval, IntervalSystem, NotProvedReason, certify,
};
use proptest::prelude::*;

/// `fᵢ(x) = cᵢ + Σⱼ Lᵢⱼxⱼ + Σⱼₖ Qᵢⱼₖ xⱼxₖ` on ℝ³, evaluated interval by interval.
struct RealQuadrics {
    q: [[[f64; 3]; 3]; 3],
    l: [[f64; 3]; 3],
    c: [f64; 3],
}

impl IntervalSystem<3> for RealQuadrics {
    fn eval(&self, x: &[Interval; 3]) -> [Interval; 3] {
        core::array::from_fn(|i| {
            let mut s = Interval::point(self.c[i]);
            for j in 0..3 {
                s = s + x[j].scale(self.l[i][j]);
                for k in 0..3 {
                    s = s + (x[j] * x[k]).scale(self.q[i][j][k]);
                }
            }
            s
        })
    }
    fn jacobian(&self, x: &[Interval; 3]) -> [[Interval; 3]; 3] {
        core::array::from_fn(|i| {
            core::array::from_fn(|m| {
                let mut s = Interval::point(self.l[i][m]);
                for k in 0..3 {
                    s = s + x[k].scale(self.q[i][m][k] + self.q[i][k][m]);
                }
                s
            })
        })
    }
}

fn failed<const N: usize>(x: [Interval; N], r: NotProvedReason, it: u32) -> Certificate<N> {
    Certificate {
        enclosure: x,
        status: CertStatus::NotProved(r),
        iterations: it,
    }
}

/// `2·max |k − y| + floor`, +∞ for NaN.
fn inflated(k: Interval, y: f64, floor: f64) -> f64 {
    let d = (Interval::point(y) - k).mag();
    2.0 * if d.is_nan() { f64::INFINITY } else { d } + floor
}

/// The certification procedure of the module docs of `certificate`, in real arithmetic only.
fn reference_certify<S: IntervalSystem<N>, const N: usize>(
    sys: &S,
    approx: &[f64; N],
    o: &CertifyOptions,
) -> Certificate<N> {
    let empty = [Interval::EMPTY; N];
    if !approx.iter().all(|v| v.is_finite()) {
        return failed(empty, NotProvedReason::NonFinite, 0);
    }
    let (mut y, mut step) = (*approx, 0);
    let mut c;
    loop {
        let j = sys.jacobian_point(&y);
        if !j.iter().flatten().all(|v| v.is_finite()) {
            return failed(empty, NotProvedReason::NonFinite, 0);
        }
        let Some(ci) = inverse(&j) else {
            return failed(empty, NotProvedReason::Singular, 0);
        };
        c = ci;
        if step >= o.newton_steps {
            break;
        }
        step += 1;
        let d = mat_vec(&c, &sys.eval_point(&y));
        let ny: [f64; N] = core::array::from_fn(|i| y[i] - d[i]);
        if !ny.iter().all(|v| v.is_finite()) {
            break;
        }
        y = ny;
        if step >= o.newton_steps {
            break;
        }
    }
    let Ok(cf) = newton_term(sys, &y, &c) else {
        return failed(empty, NotProvedReason::NonFinite, 0);
    };
    let ynorm = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let floor = o.abs_floor.abs() + o.rel_floor.abs() * ynorm;
    let r0 = o.radius_factor.abs() * cf.iter().fold(0.0f64, |m, v| m.max(v.mag())) + floor;
    let mut x: [Interval; N] = core::array::from_fn(|i| Interval::mid_rad(y[i], r0));
    for it in 1..=o.max_iterations {
        let Ok(k) = krawczyk_with(sys, &x, &y, &c, &cf) else {
            return failed(x, NotProvedReason::NoContraction, it);
        };
        if contracts(&k, &x) {
            let (mut b, mut used) = (k, it);
            for _ in 0..o.tighten_steps {
                let ym = ivec_mid(&b);
                let Ok(cfm) = newton_term(sys, &ym, &c) else {
                    break;
                };
                let Ok(kb) = krawczyk_with(sys, &b, &ym, &c, &cfm) else {
                    break;
                };
                used += 1;
                let nb: [Interval; N] = core::array::from_fn(|i| kb[i].intersect(b[i]));
                if nb.iter().any(|v| v.is_empty()) {
                    break;
                }
                b = nb;
            }
            return Certificate {
                enclosure: b,
                status: CertStatus::Unique,
                iterations: used,
            };
        }
        let rad: [f64; N] = core::array::from_fn(|i| inflated(k[i], y[i], floor));
        if !rad.iter().all(|r| r.is_finite()) {
            return failed(x, NotProvedReason::NoContraction, it);
        }
        x = core::array::from_fn(|i| Interval::mid_rad(y[i], rad[i]));
    }
    failed(x, NotProvedReason::NoContraction, o.max_iterations)
}

/// Real Gauss–Jordan elimination with partial pivoting on `|aᵢⱼ|`, as documented for `inverse`.
fn reference_inverse<const N: usize>(a: &[[f64; N]; N]) -> Option<[[f64; N]; N]> {
    let (mut m, mut inv) = (*a, [[0.0; N]; N]);
    let mut scale = 0.0f64;
    for i in 0..N {
        inv[i][i] = 1.0;
        for j in 0..N {
            if !m[i][j].is_finite() {
                return None;
            }
            scale = scale.max(m[i][j].abs());
        }
    }
    if scale == 0.0 {
        return None;
    }
    let tol = scale * (N as f64) * f64::EPSILON;
    for col in 0..N {
        let piv = (col..N).fold(col, |p, r| {
            if m[r][col].abs() > m[p][col].abs() {
                r
            } else {
                p
            }
        });
        if m[piv][col].abs() <= tol {
            return None;
        }
        m.swap(col, piv);
        inv.swap(col, piv);
        let p = 1.0 / m[col][col];
        for j in 0..N {
            m[col][j] *= p;
            inv[col][j] *= p;
        }
        for r in (0..N).filter(|&r| r != col) {
            let f = m[r][col];
            if f != 0.0 {
                for j in 0..N {
                    m[r][j] -= f * m[col][j];
                    inv[r][j] -= f * inv[col][j];
                }
            }
        }
    }
    inv.iter().flatten().all(|v| v.is_finite()).then_some(inv)
}

/// Bit patterns of a box, so that equal means bit for bit equal (NaN included).
fn bits<const N: usize>(x: &[Interval; N]) -> Vec<(u64, u64)> {
    x.iter()
        .map(|v| (v.lo().to_bits(), v.hi().to_bits()))
        .collect()
}

fn coefficient() -> impl Strategy<Value = f64> {
    prop_oneof![-1.0f64..1.0, (-3i32..4).prop_map(f64::from), Just(0.0)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn real_certify_matches_the_real_reference(
        q in prop::array::uniform27(coefficient()),
        l in prop::array::uniform9(coefficient()),
        root in prop::array::uniform3(-2.0f64..2.0),
        offset in prop::array::uniform3(-1e-3f64..1e-3),
        newton_steps in 0u32..3,
        tighten_steps in 0u32..3,
        max_iterations in 1u32..9,
    ) {
        let q: [[[f64; 3]; 3]; 3] =
            core::array::from_fn(|i| core::array::from_fn(|j| core::array::from_fn(|k| q[9 * i + 3 * j + k])));
        let l: [[f64; 3]; 3] = core::array::from_fn(|i| core::array::from_fn(|j| l[3 * i + j]));
        let mut sys = RealQuadrics { q, l, c: [0.0; 3] };
        let v = sys.eval_point(&root);
        sys.c = [-v[0], -v[1], -v[2]];
        let approx: [f64; 3] = core::array::from_fn(|i| root[i] + offset[i]);
        let o = CertifyOptions { newton_steps, tighten_steps, max_iterations, ..Default::default() };
        let (got, want) = (certify(&sys, &approx, &o), reference_certify(&sys, &approx, &o));
        prop_assert_eq!(bits(&got.enclosure), bits(&want.enclosure));
        prop_assert_eq!((got.status, got.iterations), (want.status, want.iterations));
    }

    #[test]
    fn real_inverse_matches_the_real_reference(
        a in prop::array::uniform16(prop_oneof![coefficient(), -1e200f64..1e200, -1e-300f64..1e-300]),
    ) {
        let a: [[f64; 4]; 4] = core::array::from_fn(|i| core::array::from_fn(|j| a[4 * i + j]));
        let (got, want) = (inverse(&a), reference_inverse(&a));
        let b = |m: Option<[[f64; 4]; 4]>| m.map(|m| m.map(|r| r.map(f64::to_bits)));
        prop_assert_eq!(b(got), b(want));
    }
}
