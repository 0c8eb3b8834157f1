//! Mid-rad dot products ([`mr_dot_pairs`]) checked against exact integer references, with data
//! whose products do *not* fit in a double (so the running error bound is exercised).
//!
//! Every factor is `k·2⁻²⁰` with `|k| < 2³⁰` (exact in f64); a mid-rad factor `<k·2⁻²⁰, w·2⁻²⁰>`
//! stands for an exact value `k'·2⁻²⁰` with `|k' − k| ≤ w`. Products are then exact integers at
//! scale `2⁻⁴⁰` (and `2⁻⁶⁰` one level deeper), computed in `i128`; an endpoint `F` at scale
//! `2⁻ˢ` satisfies `F ≤ E·2⁻ˢ` iff `floor(F·2ˢ) ≤ E` (`F·2ˢ` is exact).

use legsight_certify::Interval;
use legsight_certify::linalg::{MidRad, mr_dot_pairs};
use proptest::prelude::*;

const S: f64 = 1.0 / 1_048_576.0; // 2^-20

/// Does `x` contain `e·2^-scale` exactly?
fn contains_scaled(x: Interval, e: i128, scale: i32) -> bool {
    let f = 2f64.powi(scale);
    let lo = (x.lo() * f).floor();
    let hi = (x.hi() * f).ceil();
    lo.is_finite() && hi.is_finite() && (lo as i128) <= e && e <= (hi as i128)
}

/// A mid-rad factor and an exact value inside it, as integers at scale `2^-20`.
fn factor() -> impl Strategy<Value = (MidRad, i128)> {
    (
        -(1i64 << 30)..(1i64 << 30),
        prop_oneof![Just(0i64), 0i64..4, 0i64..(1 << 12)],
        -1.0f64..=1.0,
    )
        .prop_map(|(k, w, t)| {
            let kk = k + (t * w as f64).round() as i64;
            (
                MidRad {
                    m: k as f64 * S,
                    r: w as f64 * S,
                },
                kk as i128,
            )
        })
}

/// A point factor `k·2^-20` (radius 0) and its integer `k`.
fn point_factor() -> impl Strategy<Value = (MidRad, i128)> {
    (-(1i64 << 30)..(1i64 << 30)).prop_map(|k| (MidRad::point(k as f64 * S), k as i128))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn mid_rad_dot_of_points_encloses_exact(
        f in prop::array::uniform8((point_factor(), point_factor())),
    ) {
        // Radius 0 everywhere: only the running rounding-error bound keeps the exact value in.
        let terms = f.map(|((x, _), (y, _))| (x, y));
        let exact: i128 = f.iter().map(|((_, a), (_, b))| a * b).sum();
        let r = mr_dot_pairs(terms).unwrap();
        prop_assert!(contains_scaled(r.to_interval(), exact, 40), "{exact} not in {:?}", r);
    }

    #[test]
    fn mid_rad_dot_encloses_exact_inexact_products(
        f in prop::array::uniform8((factor(), factor())),
    ) {
        let terms = f.map(|((x, _), (y, _))| (x, y));
        let exact: i128 = f.iter().map(|((_, a), (_, b))| a * b).sum();
        let r = mr_dot_pairs(terms).unwrap();
        prop_assert!(contains_scaled(r.to_interval(), exact, 40), "{exact} not in {:?}", r);
    }

    #[test]
    fn chained_mid_rad_dots_enclose_exact(
        f in prop::array::uniform3((factor(), factor())),
        g in prop::array::uniform2(factor()),
        (h, hk) in factor(),
    ) {
        // Level 1: s = Σ xⱼyⱼ (exact value at scale 2^-40); level 2: g₀·s + g₁·(2^-20 h), whose
        // exact value is at scale 2^-60.
        let s = mr_dot_pairs(f.map(|((x, _), (y, _))| (x, y))).unwrap();
        let s_exact: i128 = f.iter().map(|((_, a), (_, b))| a * b).sum();
        let hs = MidRad { m: h.m * S, r: h.r * S }; // h·2^-20, exact scaling
        let t = mr_dot_pairs([(g[0].0, s), (g[1].0, hs)]).unwrap();
        let exact = g[0].1 * s_exact + g[1].1 * hk;
        prop_assert!(contains_scaled(t.to_interval(), exact, 60), "{exact} not in {:?}", t);
    }
}

#[test]
fn tight_for_point_data() {
    // 3·fl(0.1) − fl(0.3) = 2^-55 exactly; the radius stays at rounding level.
    let r = mr_dot_pairs([
        (MidRad::point(0.1), MidRad::point(3.0)),
        (MidRad::point(-0.3), MidRad::point(1.0)),
    ])
    .unwrap();
    assert!(r.to_interval().contains(2f64.powi(-55)) && r.r < 1e-15);
    assert!(mr_dot_pairs([(MidRad::point(f64::MAX), MidRad::point(4.0))]).is_none());
}
