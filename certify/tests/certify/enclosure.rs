//! Interval enclosures checked against exact results from error-free transforms.
//!
//! For floats `a`, `b`: `a + b = s + e` exactly (two_sum), `a·b = p + e` exactly (two_prod via
//! `mul_add`), `a / b = q + r/b` with `r = a − q·b` exact (`mul_add`), and `√a = s + δ` with
//! `sign δ = sign(a − s²)`, `a − s²` exact (`mul_add`). An interval `[lo, hi]` contains the exact
//! value `s + e` iff `lo < s ∨ (lo = s ∧ e ≥ 0)` and `hi > s ∨ (hi = s ∧ e ≤ 0)` (since `s` is the
//! nearest float to `s + e`, `lo < s` implies `lo < s + e`).

#![allow(clippy::needless_range_loop)]

use legsight_certify::Interval;
use legsight_certify::linalg::dot;
use proptest::prelude::*;

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// Does `x` contain the exact value `s + e` (`e` only matters by its sign)?
fn contains_exact(x: Interval, s: f64, e: f64) -> bool {
    let lo_ok = x.lo() < s || (x.lo() == s && e >= 0.0);
    let hi_ok = x.hi() > s || (x.hi() == s && e <= 0.0);
    lo_ok && hi_ok
}

/// Finite floats of moderate exponent (so the error-free transforms are exact: no overflow, no
/// underflow of the error terms), including exact small integers and signed zeros.
fn num() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-1e6f64..1e6),
        (-1.0f64..1.0),
        (-1e100f64..1e100),
        (-40i32..40).prop_map(|k| k as f64),
        (-30i32..30).prop_map(|k| 2f64.powi(k)),
        Just(0.0),
        Just(-0.0),
    ]
}

fn interval() -> impl Strategy<Value = (Interval, f64)> {
    // An interval and a point inside it.
    (num(), num(), 0.0f64..=1.0).prop_map(|(a, b, t)| {
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        let p = (lo + t * (hi - lo)).clamp(lo, hi);
        (
            Interval::new(lo, hi).unwrap(),
            if p.is_finite() { p } else { lo },
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn add_sub_enclose((x, a) in interval(), (y, b) in interval()) {
        let (s, e) = two_sum(a, b);
        prop_assert!(contains_exact(x + y, s, e), "{a} + {b} not in {:?}", x + y);
        let (s, e) = two_sum(a, -b);
        prop_assert!(contains_exact(x - y, s, e), "{a} - {b} not in {:?}", x - y);
        prop_assert!(contains_exact(x + b, two_sum(a, b).0, two_sum(a, b).1));
    }

    #[test]
    fn mul_sqr_enclose((x, a) in interval(), (y, b) in interval()) {
        let (p, e) = two_prod(a, b);
        prop_assert!(contains_exact(x * y, p, e), "{a} * {b} not in {:?}", x * y);
        prop_assert!(contains_exact(x.scale(b), p, e), "{a} * {b} not in scale");
        let (p, e) = two_prod(a, a);
        prop_assert!(contains_exact(x.sqr(), p, e), "{a}^2 not in {:?}", x.sqr());
        prop_assert!(contains_exact(x.powi(2), p, e));
        prop_assert!(x.sqr().lo() >= 0.0);
    }

    #[test]
    fn div_encloses((x, a) in interval(), (y, b) in interval()) {
        prop_assume!(b != 0.0);
        let q = a / b;
        let r = (-q).mul_add(b, a); // a − q·b, exact
        // a/b = q + r/b; the sign of the correction is sign(r)·sign(b).
        let e = if b > 0.0 { r } else { -r };
        let z = x / y;
        prop_assert!(contains_exact(z, q, e), "{a} / {b} not in {:?}", z);
    }

    #[test]
    fn sqrt_encloses((x, a) in interval()) {
        let (x, a) = (x.abs(), a.abs());
        let s = a.sqrt();
        let e = (-s).mul_add(s, a); // a − s², exact; √a − s has its sign
        prop_assert!(contains_exact(x.sqrt(), s, e), "sqrt {a} not in {:?}", x.sqrt());
    }

    #[test]
    fn cube_encloses_integers(k in -2000i64..2000, d in 0i64..50) {
        // Exact for small integers.
        let x = Interval::new(k as f64, (k + d) as f64).unwrap();
        for v in [k, k + d, k + d / 2] {
            prop_assert!(x.powi(3).contains((v * v * v) as f64));
        }
    }

    #[test]
    fn hull_intersect_laws((x, a) in interval(), (y, b) in interval()) {
        let h = x.hull(y);
        prop_assert!(h.contains(a) && h.contains(b));
        let i = x.intersect(y);
        prop_assert!(i.is_empty() || (i.is_subset(x) && i.is_subset(y)));
        prop_assert!(x.is_disjoint(y) == i.is_empty());
        prop_assert!(x.mig() <= a.abs() && a.abs() <= x.mag());
        prop_assert!(x.contains(x.mid()));
    }

    #[test]
    fn mid_rad_dot_encloses_exact_integer_dot(
        c in prop::array::uniform4(-1000i32..1000),
        lo in prop::array::uniform4(-1000i32..1000),
        w in prop::array::uniform4(0i32..100),
        t in prop::array::uniform4(0.0f64..=1.0),
        a in -1000i32..1000,
    ) {
        // Integer data: every exact dot product is an integer below 2^53, so f64 sums of the
        // chosen points are exact references.
        let x: [Interval; 4] = core::array::from_fn(|i| {
            Interval::new(lo[i] as f64, (lo[i] + w[i]) as f64).unwrap()
        });
        let cf = c.map(|v| v as f64 * 0.125); // binary fractions stay exact
        let d = dot(a as f64, &cf, &x);
        let pts: [f64; 4] = core::array::from_fn(|i| lo[i] as f64 + (t[i] * w[i] as f64).round());
        let exact: f64 = a as f64 + (0..4).map(|i| cf[i] * pts[i]).sum::<f64>();
        prop_assert!(d.contains(exact), "{exact} not in {:?}", d);
    }

    #[test]
    fn junk_never_panics(a in any::<f64>(), b in any::<f64>(), c in any::<f64>(), n in -5i32..6) {
        let x = Interval::new(a.min(b), a.max(b)).unwrap_or(Interval::EMPTY);
        let y = Interval::point(c);
        for z in [x + y, x - y, x * y, x / y, x.sqr(), x.sqrt(), x.powi(n), x.scale(c), -x,
                  x.hull(y), x.intersect(y), x.abs(), Interval::mid_rad(a, b)] {
            // No panic, and never a NaN member claimed.
            prop_assert!(!z.contains(f64::NAN));
            prop_assert!(z.is_empty() || z.lo() <= z.hi());
        }
        let _ = (x.mid(), x.rad(), x.width(), x.mag(), x.mig(), x.checked_div(y));
        let _ = dot(c, &[a, b], &[x, y]);
    }
}

#[test]
fn extreme_values() {
    let big = Interval::point(f64::MAX);
    let s = big + big;
    assert!(s.lo() <= f64::MAX && s.hi() == f64::INFINITY);
    let m = big * big;
    assert!(m.hi() == f64::INFINITY && m.lo() >= f64::MAX * 0.5);
    let neg = -big - big;
    assert!(neg.lo() == f64::NEG_INFINITY && neg.hi() <= -f64::MAX);
    let tiny = Interval::point(f64::MIN_POSITIVE / 3.0);
    let t = tiny * tiny;
    assert!(t.lo() <= 0.0 && t.hi() > 0.0);
    let d = dot(
        0.0,
        &[1e300, 1e300],
        &[Interval::point(1e300), Interval::point(-1e300)],
    );
    assert!(d.contains(0.0));
}
