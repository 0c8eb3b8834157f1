//! Architectural singularity: platforms whose six leg lines are linearly dependent at every
//! pose (the Griffis-Duffy platform; similar planar base and platform hexagons with
//! corresponding joints paired; collinear platform points ...).
//!
//! At a pose the legs' Plucker vectors `(B_n - A_n, A_n x B_n)` form the rows of the GS
//! platform's Jacobian (up to row scaling). Its determinant is a polynomial on the pose space,
//! so it either vanishes identically (the platform is architecturally singular: the forward
//! geometry has curves of solutions or none, never 40 isolated ones) or vanishes only on a
//! hypersurface, which random poses miss. The test evaluates the reciprocal condition number of
//! the row-normalised 6 x 6 matrix (normalised coordinates, so moments and directions are
//! comparable) at [`PROBE_POSES`] pseudo-random poses and reports the platform singular when
//! it stays below [`SINGULAR_RCOND`] at all of them.

use super::platform::GsPlatform;
use super::rng::SplitMix;
use nalgebra::{Matrix6, Quaternion, UnitQuaternion, Vector3};

/// Number of pseudo-random poses probed.
pub const PROBE_POSES: usize = 8;

/// Reciprocal condition number under which the leg lines count as dependent.
pub const SINGULAR_RCOND: f64 = 1e-9;

/// The reciprocal condition number `sigma_min / sigma_max` of the row-normalised Plucker
/// matrix of the legs at the normalised pose `(q, p)` (platform points `b_n`, base `a_n`).
fn plucker_rcond(
    a: &[Vector3<f64>; 6],
    b: &[Vector3<f64>; 6],
    q: &UnitQuaternion<f64>,
    p: &Vector3<f64>,
) -> f64 {
    let mut m = Matrix6::zeros();
    for n in 0..6 {
        let bb = q * b[n] + p;
        let d = bb - a[n];
        let mo = a[n].cross(&bb);
        let norm = (d.norm_squared() + mo.norm_squared()).sqrt();
        if norm == 0.0 {
            return 0.0;
        }
        for k in 0..3 {
            m[(n, k)] = d[k] / norm;
            m[(n, 3 + k)] = mo[k] / norm;
        }
    }
    let sv = m.singular_values();
    let hi = sv.max();
    if hi > 0.0 { sv.min() / hi } else { 0.0 }
}

/// The largest reciprocal condition number of the leg lines over the probe poses.
pub fn best_rcond(platform: &GsPlatform) -> f64 {
    let ca = (0..6).map(|n| platform.base_point(n)).sum::<Vector3<f64>>() / 6.0;
    let cb = (0..6)
        .map(|n| platform.platform_point(n))
        .sum::<Vector3<f64>>()
        / 6.0;
    let l = platform.scale().max(f64::MIN_POSITIVE);
    let a: [Vector3<f64>; 6] = core::array::from_fn(|n| (platform.base_point(n) - ca) / l);
    let b: [Vector3<f64>; 6] = core::array::from_fn(|n| (platform.platform_point(n) - cb) / l);
    let mut rng = SplitMix(0x5eed_6a11);
    let mut best = 0.0f64;
    for _ in 0..PROBE_POSES {
        let g: [f64; 4] = core::array::from_fn(|_| rng.complex_gaussian().re);
        let q = UnitQuaternion::from_quaternion(Quaternion::new(g[0], g[1], g[2], g[3] + 1e-3));
        let p = Vector3::new(
            rng.uniform() - 0.5,
            rng.uniform() - 0.5,
            0.5 + rng.uniform(),
        );
        best = best.max(plucker_rcond(&a, &b, &q, &p));
    }
    best
}

/// `Some(reason)` when the platform is architecturally singular (see the [module docs](self)).
pub fn architectural_singularity(platform: &GsPlatform) -> Option<String> {
    let r = best_rcond(platform);
    (r < SINGULAR_RCOND).then(|| {
        format!(
            "architecturally singular: the six leg lines are linearly dependent at every pose \
             (largest reciprocal condition number {r:.1e} over {PROBE_POSES} random poses); \
             its forward geometry has curves of solutions or none"
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Griffis-Duffy platform: base joints at the vertices and edge midpoints of a
    /// triangle, platform joints likewise, each vertex paired with a midpoint.
    pub(crate) fn griffis_duffy() -> GsPlatform {
        let tri = |r: f64, rot: f64| -> [Vector3<f64>; 3] {
            core::array::from_fn(|k| {
                let t = rot + k as f64 * std::f64::consts::TAU / 3.0;
                Vector3::new(r * t.cos(), r * t.sin(), 0.0)
            })
        };
        let v = tri(1.0, 0.0);
        let w = tri(0.5, 0.3);
        let mid = |p: &[Vector3<f64>; 3], i: usize| (p[i] + p[(i + 1) % 3]) / 2.0;
        // Base: vertex 0, mid 01, vertex 1, mid 12, vertex 2, mid 20.
        let base = [v[0], mid(&v, 0), v[1], mid(&v, 1), v[2], mid(&v, 2)];
        // Platform: mid 20, vertex 0, mid 01, vertex 1, mid 12, vertex 2 (vertex <-> midpoint).
        let platform = [mid(&w, 2), w[0], mid(&w, 0), w[1], mid(&w, 1), w[2]];
        GsPlatform::new(base, platform).unwrap()
    }

    #[test]
    fn detects_architectural_singularities() {
        assert!(architectural_singularity(&GsPlatform::deltalab()).is_none());
        assert!(best_rcond(&GsPlatform::deltalab()) > 1e-3);
        let gd = griffis_duffy();
        assert!(
            architectural_singularity(&gd)
                .unwrap()
                .contains("architecturally singular")
        );
        // Similar planar hexagons, joints paired: platform = base scaled and rotated.
        let d = GsPlatform::deltalab();
        let rot = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.4);
        let base: [Vector3<f64>; 6] = core::array::from_fn(|n| d.base_point(n));
        let plat = base.map(|a| rot * a * 0.6);
        let sim = GsPlatform::new(base, plat).unwrap();
        assert!(architectural_singularity(&sim).is_some());
        // Collinear platform points: rotation about that line is free.
        let line: [Vector3<f64>; 6] =
            core::array::from_fn(|n| Vector3::new(0.05 * n as f64 - 0.1, 0.0, 0.0));
        assert!(architectural_singularity(&GsPlatform::new(base, line).unwrap()).is_some());
    }
}
