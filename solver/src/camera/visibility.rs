//! Visibility (docs/camera.md): limb segments clipped to the half-space in front of the camera and to
//! the image, occlusion of a limb by a nearer leg cylinder, and observability.
//!
//! A limb is parameterised by the axis coordinate `s` (m from the base joint) of the leg:
//! its point is `P(s) = A + s u + r n_j` for `s` in the visible extent `[a q, b q]`.
//!
//! - **Front and image.** Every bound is linear in `s`: `Z(s) >= NEAR_PLANE_M`, and for the
//!   pixel column `f_x X(s) + (c_x + 1/2) Z(s) >= 0` and `(width - 1/2 - c_x) Z(s) - f_x X(s) >= 0`
//!   (likewise for the row). Their intersection is one interval of `s`, found exactly.
//! - **Occlusion.** `P(s)` is hidden by leg `k` when the segment from the optical centre to
//!   `P(s)` meets the solid finite cylinder of leg `k` (radius `r_k` around `A_k B_k`, the whole
//!   leg between its joints): a quadratic in the ray parameter for the radial bound and a linear
//!   one for the axial bound. The points hidden by one convex body form a convex set (the union
//!   of its copies scaled by `lambda >= 1` about the optical centre), so along a limb they form
//!   one interval of `s`. Legs whose axis stays farther than `r_k` from the limb plane on one
//!   side cannot hide it and are skipped, and so are legs that two conservative pre-tests
//!   rule out (wholly farther from the optical centre than the limb's far end, or wholly
//!   outside one of the two planes through the optical centre that bound the rays through the
//!   limb; margins far above the rounding of the ray test, so they skip only work whose answer
//!   is "hides nothing"). For the others the range of `s` whose rays meet the
//!   occluder at all is computed exactly (seen from the optical centre a finite cylinder is the
//!   union of its two end discs and the rectangle between its contour generators: linear
//!   bounds and two quadratics). When the limb's piece in that shadow range keeps clear of the
//!   occluder's solid cylinder (and the occluder is in front of the camera), the piece is
//!   hidden wholly or not at all, decided by one ray test: the hidden piece is the shadow range,
//!   exact. Otherwise the limb is sampled inside it (at least 12 samples, at most half the
//!   occluder's apparent width apart) and each change between seen and hidden is located by
//!   bisection to 0.01 px.
//! - **Observability.** A leg is observable when both limbs keep a visible piece of at least
//!   `min_segment_px`. `visible_fraction` is the visible share of the two limbs' extents
//!   (in `s`).
//!
//! Not modelled: occlusion by the base and platform plates, and by the joints.

use super::model::{Camera, Intrinsics, NEAR_PLANE_M};
use super::projection::LegProjection;
use crate::legs::LEG_COUNT;
use nalgebra::{Vector2, Vector3};

/// Most visible pieces kept per limb (more would need more than 7 occluders).
pub const MAX_PIECES: usize = 8;

/// Sorted disjoint intervals of the axis coordinate `s` (m), at most [`MAX_PIECES`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pieces {
    len: usize,
    items: [(f64, f64); MAX_PIECES],
}

impl Default for Pieces {
    fn default() -> Self {
        Self {
            len: 0,
            items: [(0.0, 0.0); MAX_PIECES],
        }
    }
}

impl Pieces {
    /// The intervals.
    pub fn as_slice(&self) -> &[(f64, f64)] {
        &self.items[..self.len]
    }

    /// Number of intervals.
    pub fn len(&self) -> usize {
        self.len
    }

    /// No interval.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Appends an interval (ignored when full: the caller keeps them sorted and disjoint).
    fn push(&mut self, a: f64, b: f64) {
        if self.len < MAX_PIECES {
            self.items[self.len] = (a, b);
            self.len += 1;
        }
    }

    /// Total length (m).
    pub fn total(&self) -> f64 {
        self.as_slice().iter().map(|(a, b)| b - a).sum()
    }
}

/// What the camera sees of one limb.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimbVisibility {
    /// The `s` interval of the limb (within the visible extent) in front of the camera and on
    /// the image; `None` when there is none.
    pub in_image: Option<(f64, f64)>,
    /// Its pieces that no other leg hides.
    pub visible: Pieces,
    /// Bit `k` set: leg `k` (0-based) hides part of the limb.
    pub occluded_by: u8,
    /// Pixel length of the longest visible piece.
    pub longest_px: f64,
    /// Total pixel length of the visible pieces.
    pub visible_px: f64,
    /// Pixel length of the `in_image` segment.
    pub in_image_px: f64,
}

/// What the camera sees of one leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegVisibility {
    /// Both limbs.
    pub limbs: [LimbVisibility; 2],
    /// Both limbs keep a visible piece of at least `min_segment_px`.
    pub observable: bool,
    /// Visible share of the two limbs' extents, in `[0, 1]`.
    pub visible_fraction: f64,
}

impl LegVisibility {
    /// Why the leg is not observable (`None` when it is): for each limb whose longest visible
    /// piece is shorter than `min_segment_px`, whether it is off the image (or behind the
    /// camera), hidden by other legs (named, 1-based), or too short in the image.
    pub fn why_unobservable(&self, min_segment_px: f64) -> Option<String> {
        if self.observable {
            return None;
        }
        let why: Vec<String> = self
            .limbs
            .iter()
            .enumerate()
            .filter(|(_, l)| l.visible.is_empty() || l.longest_px < min_segment_px)
            .map(|(j, l)| {
                let limb = j + 1;
                if l.in_image.is_none() {
                    return format!("limb {limb} is outside the image or behind the camera");
                }
                let shown = format!(
                    "its longest visible piece {:.1} px < {min_segment_px} px",
                    l.longest_px
                );
                if l.occluded_by != 0 && l.in_image_px >= min_segment_px {
                    let by: Vec<String> = (0..LEG_COUNT)
                        .filter(|k| l.occluded_by & (1 << k) != 0)
                        .map(|k| (k + 1).to_string())
                        .collect();
                    format!("limb {limb} is hidden by leg {}, {shown}", by.join(","))
                } else {
                    format!("limb {limb} is too short in the image, {shown}")
                }
            })
            .collect();
        Some(why.join(" and "))
    }
}

/// The pixels of the ends of a piece `(s0, s1)` of limb `j`.
pub fn piece_pixels(
    k: &Intrinsics,
    p: &LegProjection,
    j: usize,
    piece: (f64, f64),
) -> [Vector2<f64>; 2] {
    [
        k.pixel(&p.limb_point(j, piece.0)),
        k.pixel(&p.limb_point(j, piece.1)),
    ]
}

/// Pixel length of a piece of limb `j`.
pub fn piece_length_px(k: &Intrinsics, p: &LegProjection, j: usize, piece: (f64, f64)) -> f64 {
    let [a, b] = piece_pixels(k, p, j, piece);
    (b - a).norm()
}

/// The sub-interval of `[s0, s1]` where limb `j` is in front of the camera and inside the
/// image enlarged by `margin_px` on every side (`margin_px = 0`: the image itself).
pub fn clip_to_image(
    k: &Intrinsics,
    p: &LegProjection,
    j: usize,
    (s0, s1): (f64, f64),
    margin_px: f64,
) -> Option<(f64, f64)> {
    let p0 = p.limb_point(j, 0.0);
    let du = p.direction;
    let (mut lo, mut hi) = (s0, s1);
    // alpha + beta s >= 0.
    let mut bound = |alpha: f64, beta: f64| {
        if beta > 0.0 {
            lo = lo.max(-alpha / beta);
        } else if beta < 0.0 {
            hi = hi.min(-alpha / beta);
        } else if alpha < 0.0 {
            hi = f64::NEG_INFINITY;
        }
    };
    let (w, h) = (f64::from(k.width), f64::from(k.height));
    let m = margin_px;
    bound(p0.z - NEAR_PLANE_M, du.z);
    // The four borders (left, right in x; top, bottom in y) are the same half-plane with the
    // other axis's focal length, centre and size: four plain calls, kept on this hot path.
    bound(
        k.fx * p0.x + (k.cx + 0.5 + m) * p0.z,
        k.fx * du.x + (k.cx + 0.5 + m) * du.z,
    );
    bound(
        (w - 0.5 + m - k.cx) * p0.z - k.fx * p0.x,
        (w - 0.5 + m - k.cx) * du.z - k.fx * du.x,
    );
    bound(
        k.fy * p0.y + (k.cy + 0.5 + m) * p0.z,
        k.fy * du.y + (k.cy + 0.5 + m) * du.z,
    );
    bound(
        (h - 0.5 + m - k.cy) * p0.z - k.fy * p0.y,
        (h - 0.5 + m - k.cy) * du.z - k.fy * du.y,
    );
    (lo < hi).then_some((lo, hi))
}

/// Whether the segment from the optical centre to `x` (excluding `x` itself) meets the solid
/// finite cylinder of `occ` (radius `occ.radius` around the axis from its base joint over its
/// length): some `lambda` in `[0, 1)` puts `lambda x` within `r` of the axis and between the
/// two joints.
#[inline]
pub fn ray_hits_cylinder(x: &Vector3<f64>, occ: &LegProjection) -> bool {
    Cylinder::new(occ).hides(x)
}

/// A leg's solid finite cylinder (camera frame) with what the ray test needs of it alone:
/// axis direction `u`, base joint `A`, `A . u`, the axis foot `A_p = A - (A . u) u` and
/// `gamma = |A_p|^2 - r^2`.
#[derive(Debug, Clone, Copy)]
struct Cylinder {
    u: Vector3<f64>,
    au: f64,
    ap: Vector3<f64>,
    gamma: f64,
    length: f64,
}

impl Cylinder {
    /// The cylinder of leg `occ`.
    #[inline]
    fn new(occ: &LegProjection) -> Self {
        let u = occ.direction;
        let a = occ.base_joint;
        let au = a.dot(&u);
        let ap = a - u * au;
        Self {
            u,
            au,
            ap,
            gamma: ap.norm_squared() - occ.radius * occ.radius,
            length: occ.length,
        }
    }

    /// Whether the segment from the optical centre to `x` (excluding `x` itself) meets the
    /// cylinder: some `lambda` in `[0, 1)` with `|lambda x_p - A_p| <= r` (`x_p` the part of
    /// `x` orthogonal to `u`; a quadratic `alpha lambda^2 - 2 beta lambda + gamma <= 0`) and
    /// `0 <= lambda (x . u) - A . u <= length`.
    #[inline]
    fn hides(&self, x: &Vector3<f64>) -> bool {
        let u = self.u;
        let xu = x.dot(&u);
        let au = self.au;
        let xp = x - u * xu;
        let ap = self.ap;
        // Radial: |lambda xp - ap|^2 <= r^2, i.e. alpha l^2 - 2 beta l + gamma <= 0.
        let alpha = xp.norm_squared();
        let beta = xp.dot(&ap);
        let gamma = self.gamma;
        if beta <= 0.0 || alpha <= 0.0 {
            return false; // gamma > 0 (camera outside): both roots positive needs beta > 0
        }
        let disc = beta * beta - alpha * gamma;
        if disc < 0.0 {
            return false;
        }
        let sq = disc.sqrt();
        let mut l1 = gamma / (beta + sq);
        let mut l2 = (beta + sq) / alpha;
        // Axial: 0 <= lambda xu - au <= length.
        if xu > 0.0 {
            l1 = l1.max(au / xu);
            l2 = l2.min((au + self.length) / xu);
        } else if xu < 0.0 {
            l1 = l1.max((au + self.length) / xu);
            l2 = l2.min(au / xu);
        } else if !(-au >= 0.0 && -au <= self.length) {
            return false;
        }
        let l2 = l2.min(1.0 - 1e-9);
        l1.max(0.0) <= l2
    }
}

/// Whether the leg `occ` can hide anything of limb `j` of `p`: its axis does not stay farther
/// than its radius from the limb plane on one side, and it is not wholly behind the camera.
fn may_occlude(p: &LegProjection, j: usize, occ: &LegProjection) -> bool {
    let n = p.normals[j];
    let a = occ.base_joint;
    let b = occ.base_joint + occ.direction * occ.length;
    let (da, db) = (n.dot(&a), n.dot(&b));
    let r = occ.radius;
    if (da > r && db > r) || (da < -r && db < -r) {
        return false;
    }
    !(a.z < -r && b.z < -r)
}

/// Relative margin of the pre-tests ([`LimbWedge`]): far above the rounding of the ray test
/// (about `1e-8` relative where a ray grazes a cylinder, from the square root of its
/// discriminant), so a culled occluder is one the ray test would find hiding nothing.
const CULL_MARGIN: f64 = 1e-6;

/// How [`limb_visibility_with`] finds the hidden pieces (every combination gives the same
/// visibility up to the bisection precision [`BISECTION_PX`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Method {
    /// Skip occluders by the conservative pre-tests of [`LimbWedge`] (the same result, to the
    /// bit).
    cull: bool,
    /// Take the exact shadow range for the hidden piece when the limb keeps clear of the
    /// occluder ([`limb_clear_of`]); `false`: always sample and bisect.
    closed_form: bool,
}

impl Method {
    /// The method of [`limb_visibility`]: pre-tests and the closed form.
    const FAST: Method = Method {
        cull: true,
        closed_form: true,
    };
}

/// Whether the limb segment from `X0 = P(s0)` to `X1 = P(s1)` stays farther than the radius
/// (with a margin of [`CULL_MARGIN`] of the scene's extent) from the axis segment `A B` of
/// `occ`: the distance `min |X0 + a (X1 - X0) - A - b (B - A)|` over `a, b` in `[0, 1]` (the
/// closest points of two segments) exceeds `r (1 + CULL_MARGIN) + CULL_MARGIN max(|X0|, |X1|,
/// |A|, |B|)`. Then no point of the piece lies in the solid cylinder.
fn limb_clear_of(p: &LegProjection, j: usize, occ: &LegProjection, (s0, s1): (f64, f64)) -> bool {
    let (x0, x1) = (p.limb_point(j, s0), p.limb_point(j, s1));
    let a = occ.base_joint;
    let b = a + occ.direction * occ.length;
    let dist = segment_distance(&x0, &x1, &a, &b);
    let scale = x0.norm().max(x1.norm()).max(a.norm()).max(b.norm());
    dist > occ.radius * (1.0 + CULL_MARGIN) + CULL_MARGIN * scale
}

/// The distance between the segments `P0 P1` and `Q0 Q1`: with `d1 = P1 - P0`,
/// `d2 = Q1 - Q0`, `w = P0 - Q0`, the minimum of `|w + a d1 - b d2|` over `a, b` in `[0, 1]`,
/// from the stationary point `a = (b_ f - c e) / (a_ e - b_^2)` (`a_ = d1.d1`, `b_ = d1.d2`,
/// `c = d1.w`, `e = d2.d2`, `f = d2.w`) clamped, then `b = (b_ a + f) / e` clamped and `a`
/// re-solved for the clamped `b` (parallel or degenerate segments included).
fn segment_distance(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    q0: &Vector3<f64>,
    q1: &Vector3<f64>,
) -> f64 {
    let (d1, d2, w) = (p1 - p0, q1 - q0, p0 - q0);
    let (aa, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&w));
    let (sa, sb) = if aa <= 0.0 && e <= 0.0 {
        (0.0, 0.0)
    } else if aa <= 0.0 {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&w);
        if e <= 0.0 {
            ((-c / aa).clamp(0.0, 1.0), 0.0)
        } else {
            let bb = d1.dot(&d2);
            let denom = aa * e - bb * bb;
            let sa = if denom > 0.0 {
                ((bb * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let sb = (bb * sa + f) / e;
            if sb < 0.0 {
                ((-c / aa).clamp(0.0, 1.0), 0.0)
            } else if sb > 1.0 {
                (((bb - c) / aa).clamp(0.0, 1.0), 1.0)
            } else {
                (sa, sb)
            }
        }
    };
    (w + d1 * sa - d2 * sb).norm()
}

/// A lower bound on the distance from the optical centre to the solid cylinder of `occ`: the
/// distance to its axis segment `A + t u`, `t` in `[0, length]`, less its radius.
fn nearest_distance(occ: &LegProjection) -> f64 {
    let t = (-occ.base_joint.dot(&occ.direction)).clamp(0.0, occ.length);
    (occ.base_joint + occ.direction * t).norm() - occ.radius
}

/// What the pre-tests need of a piece `[s0, s1]` of a limb, with ends `X0 = P(s0)`,
/// `X1 = P(s1)`: the farther end's distance `max(|X0|, |X1|)` (`|P(s)|` is convex in `s`) and
/// the two planes through the optical centre that bound the rays through the piece, with
/// inward normals `q0 = c x X0`, `q1 = X1 x c`, `c = X0 x X1` (`q0 . X1 = q1 . X0 = |c|^2`).
/// Every point of a segment from the optical centre to a point of the piece has
/// `q0 . X >= 0` and `q1 . X >= 0`.
struct LimbWedge {
    far: f64,
    q: [Vector3<f64>; 2],
}

impl LimbWedge {
    /// The wedge of limb `j` of `p` over `[s0, s1]`.
    fn new(p: &LegProjection, j: usize, (s0, s1): (f64, f64)) -> Self {
        let (x0, x1) = (p.limb_point(j, s0), p.limb_point(j, s1));
        let c = x0.cross(&x1);
        Self {
            far: x0.norm().max(x1.norm()),
            q: [c.cross(&x0), x1.cross(&c)],
        }
    }

    /// Whether the solid cylinder of `occ` (at least `near` from the optical centre) is
    /// farther than the piece's far end by more than [`CULL_MARGIN`]: then no segment from
    /// the optical centre to a point of the piece can meet it.
    fn behind(&self, near: f64) -> bool {
        near > self.far * (1.0 + CULL_MARGIN)
    }

    /// Whether `occ` may hide part of the piece: it is not [`LimbWedge::behind`] it, and its
    /// cylinder does not lie wholly outside one of the two bounding planes
    /// (`max(q . A, q . B) + r |q| < 0`, by more than [`CULL_MARGIN`] of `|q|` times the
    /// cylinder's extent from the optical centre).
    fn may_be_hidden_by(&self, occ: &LegProjection, near: f64) -> bool {
        if self.behind(near) {
            return false;
        }
        let a = occ.base_joint;
        let b = a + occ.direction * occ.length;
        let scale = a.norm().max(b.norm()) + occ.radius;
        self.q.iter().all(|q| {
            let qn = q.norm();
            q.dot(&a).max(q.dot(&b)) + occ.radius * qn >= -CULL_MARGIN * qn * scale
        })
    }
}

/// `alpha + beta s >= 0` on an interval `[lo, hi]`.
#[inline]
fn bound(lo: &mut f64, hi: &mut f64, alpha: f64, beta: f64) {
    if beta > 0.0 {
        *lo = lo.max(-alpha / beta);
    } else if beta < 0.0 {
        *hi = hi.min(-alpha / beta);
    } else if alpha < 0.0 {
        *hi = f64::NEG_INFINITY;
    }
}

/// The hull of the parts of `[lo, hi]` where `a s^2 + b s + c <= 0` (`None`: nowhere).
fn quadratic_le0(a: f64, b: f64, c: f64, lo: f64, hi: f64) -> Option<(f64, f64)> {
    let clip = |x: f64, y: f64| {
        let (x, y) = (x.max(lo), y.min(hi));
        (x <= y).then_some((x, y))
    };
    if a == 0.0 {
        let (mut l, mut h) = (lo, hi);
        bound(&mut l, &mut h, -c, -b);
        return (l <= h).then_some((l, h));
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return if a > 0.0 { None } else { clip(lo, hi) };
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let (mut r1, mut r2) = (q / a, if q != 0.0 { c / q } else { q / a });
    if r1 > r2 {
        std::mem::swap(&mut r1, &mut r2);
    }
    if a > 0.0 {
        clip(r1, r2)
    } else {
        // Outside the roots: the hull of the two half-lines within [lo, hi].
        let left = clip(f64::NEG_INFINITY, r1);
        let right = clip(r2, f64::INFINITY);
        match (left, right) {
            (Some(l), Some(r)) => Some((l.0, r.1)),
            (x, None) | (None, x) => x,
        }
    }
}

/// Whether the whole solid cylinder of `occ` lies beyond the near plane: both joints have
/// `z - r > NEAR_PLANE_M` (then [`shadow_range`] is exact).
fn in_front(occ: &LegProjection) -> bool {
    let b = occ.base_joint + occ.direction * occ.length;
    occ.base_joint.z - occ.radius > NEAR_PLANE_M && b.z - occ.radius > NEAR_PLANE_M
}

/// The range of `[s0, s1]` where the ray from the optical centre through `P(s)` (limb `j` of
/// `p`, beyond `P(s)` as well) meets the finite cylinder of `occ`: a convex set's cone cut by a
/// line, one interval. Seen from the optical centre the cylinder is the union of its two end
/// discs and the rectangle joining its two contour generators, so the range is the hull of
/// three exact parts: linear bounds for the rectangle, a quadratic for each disc. When part of
/// the occluder lies behind the camera the whole `[s0, s1]` is returned (to be sampled).
fn shadow_range(
    p: &LegProjection,
    j: usize,
    occ: &LegProjection,
    (s0, s1): (f64, f64),
) -> Option<(f64, f64)> {
    if !in_front(occ) {
        return Some((s0, s1));
    }
    let a = occ.base_joint;
    let b = a + occ.direction * occ.length;
    let r = occ.radius;
    let p0 = p.limb_point(j, 0.0);
    let d = p.direction;
    let mut hull: Option<(f64, f64)> = None;
    let mut add = |x: Option<(f64, f64)>| {
        if let Some((l, h)) = x {
            hull = Some(match hull {
                Some((hl, hh)) => (hl.min(l), hh.max(h)),
                None => (l, h),
            });
        }
    };
    // The rectangle C00 + alpha e1 + beta e2, alpha, beta in [0, 1].
    let [m1, m2] = occ.normals;
    let c00 = a + m1 * r;
    let e1 = occ.direction * occ.length;
    let e2 = (m2 - m1) * r;
    let m = e1.cross(&e2);
    let c = c00.dot(&m);
    if c != 0.0 {
        let sigma = c.signum();
        // D(s) = P(s).m, N(s) = c P(s) - D(s) C00.
        let (d0, d1) = (p0.dot(&m), d.dot(&m));
        let (n0, n1) = (p0 * c - c00 * d0, d * c - c00 * d1);
        let f1 = e2.cross(&m);
        let g1 = e1.dot(&f1);
        let f2 = m.cross(&e1);
        let g2 = e2.dot(&f2);
        let (mut lo, mut hi) = (s0, s1);
        bound(&mut lo, &mut hi, sigma * d0, sigma * d1);
        for (f, g) in [(f1, g1), (f2, g2)] {
            let (x0, x1) = (n0.dot(&f) / g, n1.dot(&f) / g);
            bound(&mut lo, &mut hi, sigma * x0, sigma * x1);
            bound(&mut lo, &mut hi, sigma * (d0 - x0), sigma * (d1 - x1));
        }
        add((lo <= hi).then_some((lo, hi)));
    }
    // The end discs (centre e, normal u, radius r): the ray meets the cap plane at
    // lambda = (e.u) / (P(s).u), inside the disc when |(e.u) P(s) - (P(s).u) e| <= r |P(s).u|.
    for e in [a, b] {
        let ce = e.dot(&occ.direction);
        if ce == 0.0 {
            continue;
        }
        let sigma = ce.signum();
        let (e0, e1s) = (p0.dot(&occ.direction), d.dot(&occ.direction));
        let (v0, v1) = (p0 * ce - e * e0, d * ce - e * e1s);
        let (mut lo, mut hi) = (s0, s1);
        bound(&mut lo, &mut hi, sigma * e0, sigma * e1s);
        if lo > hi {
            continue;
        }
        let qa = v1.norm_squared() - r * r * e1s * e1s;
        let qb = 2.0 * (v0.dot(&v1) - r * r * e0 * e1s);
        let qc = v0.norm_squared() - r * r * e0 * e0;
        add(quadratic_le0(qa, qb, qc, lo, hi));
    }
    hull
}

/// Precision (px) of the ends of hidden pieces.
pub const BISECTION_PX: f64 = 1e-2;

/// The `s` intervals of `[s0, s1]` where limb `j` of `p` is hidden by `occ` (one interval in
/// exact arithmetic), within the exact [`shadow_range`] `S` (the limb points whose rays meet
/// the occluder at all). With `near` (a lower bound on the occluder's distance,
/// [`nearest_distance`]) nothing is hidden when the occluder lies behind the part `S` of the
/// limb ([`LimbWedge::behind`]).
///
/// - **Clear of the occluder** (`closed_form`, the occluder in front of the camera and the
///   piece `S` of the limb outside its solid cylinder, [`limb_clear_of`]): along `S` the
///   nearest intersection `lambda_1(s)` of the ray with the occluder is continuous, and it
///   cannot reach `1` (that would put `P(s)` in the cylinder), so `S` is hidden wholly or not
///   at all: one ray test at its middle decides, and the hidden piece is `S` itself, exact.
/// - **Otherwise** the limb is sampled over `S` (at least 12 samples, at most half the
///   occluder's apparent width apart) and each change between seen and hidden is located by
///   bisection to [`BISECTION_PX`].
#[allow(clippy::too_many_arguments)]
fn hidden_by(
    k: &Intrinsics,
    p: &LegProjection,
    j: usize,
    occ: &LegProjection,
    range: (f64, f64),
    near: Option<f64>,
    closed_form: bool,
    out: &mut Vec16,
) {
    let Some((s0, s1)) = shadow_range(p, j, occ, range) else {
        return;
    };
    if near.is_some_and(|d| LimbWedge::new(p, j, (s0, s1)).behind(d)) {
        return;
    }
    let len_px = piece_length_px(k, p, j, (s0, s1));
    if !(len_px.is_finite() && len_px > 1e-6) {
        return;
    }
    if closed_form && in_front(occ) && limb_clear_of(p, j, occ, (s0, s1)) {
        if Cylinder::new(occ).hides(&p.limb_point(j, 0.5 * (s0 + s1))) {
            out.push(s0, s1);
        }
        return;
    }
    sample_hidden(k, p, j, occ, (s0, s1), len_px, out);
}

/// The sampled search of [`hidden_by`] over the shadow range `(s0, s1)` of pixel length
/// `len_px`: samples at most half the occluder's apparent width apart (at least 12), each
/// change between seen and hidden located by bisection to [`BISECTION_PX`].
fn sample_hidden(
    k: &Intrinsics,
    p: &LegProjection,
    j: usize,
    occ: &LegProjection,
    (s0, s1): (f64, f64),
    len_px: f64,
    out: &mut Vec16,
) {
    let za = occ.base_joint.z;
    let zb = (occ.base_joint + occ.direction * occ.length).z;
    let zmax = za.max(zb).max(NEAR_PLANE_M);
    let width_px = 2.0 * occ.radius * k.f_min() / zmax;
    // Uniform steps in s are not uniform in pixels: allow for the depth ratio along the piece.
    let z0 = p.limb_point(j, s0).z.max(NEAR_PLANE_M);
    let z1 = p.limb_point(j, s1).z.max(NEAR_PLANE_M);
    let ratio = (z0 / z1).max(z1 / z0).min(16.0);
    let spacing = (0.5 * width_px).clamp(0.5, 8.0).min(len_px / 12.0);
    let n = ((len_px * ratio / spacing).ceil() as usize).clamp(2, 4096) + 1;
    let ds = (s1 - s0) / (n - 1) as f64;
    let bisections = ((spacing * ratio / BISECTION_PX).log2().ceil() as usize).clamp(1, 40);
    let cylinder = Cylinder::new(occ);
    let hidden = |s: f64| cylinder.hides(&p.limb_point(j, s));
    // Boundary between a seen/hidden pair of samples.
    let edge = |mut a: f64, mut b: f64, a_hidden: bool| {
        for _ in 0..bisections {
            let m = 0.5 * (a + b);
            if hidden(m) == a_hidden {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    };
    let mut prev = hidden(s0);
    let mut start = if prev { Some(s0) } else { None };
    let mut sp = s0;
    for i in 1..n {
        let s = if i == n - 1 { s1 } else { s0 + ds * i as f64 };
        let h = hidden(s);
        if h != prev {
            let e = edge(sp, s, prev);
            if h {
                start = Some(e);
            } else if let Some(st) = start.take() {
                out.push(st, e);
            }
            prev = h;
        }
        sp = s;
    }
    if let Some(st) = start {
        out.push(st, s1);
    }
}

/// A small fixed-capacity list of intervals (no allocation).
struct Vec16 {
    len: usize,
    items: [(f64, f64); 16],
}

impl Vec16 {
    fn new() -> Self {
        Self {
            len: 0,
            items: [(0.0, 0.0); 16],
        }
    }
    fn push(&mut self, a: f64, b: f64) {
        if self.len < 16 {
            self.items[self.len] = (a, b);
            self.len += 1;
        } else {
            // Full (never on real scenes): merge into the last interval, hiding too much
            // rather than too little.
            let last = &mut self.items[15];
            *last = (last.0.min(a), last.1.max(b));
        }
    }
}

/// The pieces of `range` of limb `j` of leg `leg` hidden by the other legs (appended to
/// `hidden`), and the bit set of the legs hiding some. Each other leg goes through [`may_occlude`], then (with `method.cull`) the
/// conservative pre-tests of [`LimbWedge`], then [`hidden_by`]: `cull` changes the work done,
/// never the result.
fn hidden_pieces(
    k: &Intrinsics,
    legs: &[LegProjection; LEG_COUNT],
    leg: usize,
    j: usize,
    range: (f64, f64),
    method: Method,
    hidden: &mut Vec16,
) -> u8 {
    let p = &legs[leg];
    let wedge = method.cull.then(|| LimbWedge::new(p, j, range));
    let mut occluded_by = 0;
    for (o, occ) in legs.iter().enumerate() {
        if o == leg || !may_occlude(p, j, occ) {
            continue;
        }
        let near = wedge.as_ref().map(|_| nearest_distance(occ));
        if let (Some(w), Some(d)) = (&wedge, near)
            && !w.may_be_hidden_by(occ, d)
        {
            continue;
        }
        let before = hidden.len;
        hidden_by(k, p, j, occ, range, near, method.closed_form, hidden);
        if hidden.len > before {
            occluded_by |= 1 << o;
        }
    }
    occluded_by
}

/// The visibility of limb `j` of leg `leg` among the six projected legs.
pub fn limb_visibility(
    camera: &Camera,
    legs: &[LegProjection; LEG_COUNT],
    leg: usize,
    j: usize,
) -> LimbVisibility {
    limb_visibility_with(camera, legs, leg, j, Method::FAST)
}

/// [`limb_visibility`] by the given [`Method`].
fn limb_visibility_with(
    camera: &Camera,
    legs: &[LegProjection; LEG_COUNT],
    leg: usize,
    j: usize,
    method: Method,
) -> LimbVisibility {
    let k = &camera.intrinsics;
    let p = &legs[leg];
    let (a, b) = camera.visible_extent;
    let extent = (a * p.length, b * p.length);
    let mut vis = LimbVisibility {
        in_image: None,
        visible: Pieces::default(),
        occluded_by: 0,
        longest_px: 0.0,
        visible_px: 0.0,
        in_image_px: 0.0,
    };
    let Some(range) = clip_to_image(k, p, j, extent, 0.0) else {
        return vis;
    };
    vis.in_image = Some(range);
    vis.in_image_px = piece_length_px(k, p, j, range);
    let mut hidden = Vec16::new();
    vis.occluded_by = hidden_pieces(k, legs, leg, j, range, method, &mut hidden);
    let hs = &mut hidden.items[..hidden.len];
    hs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut cursor = range.0;
    let mut pieces: [(f64, f64); 17] = [(0.0, 0.0); 17];
    let mut np = 0;
    for &(h0, h1) in hs.iter() {
        if h0 > cursor {
            pieces[np] = (cursor, h0.min(range.1));
            np += 1;
        }
        cursor = cursor.max(h1);
        if cursor >= range.1 {
            break;
        }
    }
    if cursor < range.1 {
        pieces[np] = (cursor, range.1);
        np += 1;
    }
    // Keep the longest MAX_PIECES pieces (in their order along the limb).
    let mut lens: [f64; 17] = [0.0; 17];
    for i in 0..np {
        lens[i] = piece_length_px(k, p, j, pieces[i]);
    }
    let mut keep = [true; 17];
    let mut count = np;
    while count > MAX_PIECES {
        let (drop, _) = (0..np)
            .filter(|&i| keep[i])
            .map(|i| (i, lens[i]))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .expect("pieces left");
        keep[drop] = false;
        count -= 1;
    }
    for i in 0..np {
        if keep[i] && pieces[i].1 > pieces[i].0 {
            vis.visible.push(pieces[i].0, pieces[i].1);
            vis.visible_px += lens[i];
            vis.longest_px = vis.longest_px.max(lens[i]);
        }
    }
    vis
}

/// The visibility of leg `leg` among the six projected legs.
pub fn leg_visibility(
    camera: &Camera,
    legs: &[LegProjection; LEG_COUNT],
    leg: usize,
) -> LegVisibility {
    leg_visibility_with(camera, legs, leg, Method::FAST)
}

/// [`leg_visibility`] by the given [`Method`].
fn leg_visibility_with(
    camera: &Camera,
    legs: &[LegProjection; LEG_COUNT],
    leg: usize,
    method: Method,
) -> LegVisibility {
    let limbs = [
        limb_visibility_with(camera, legs, leg, 0, method),
        limb_visibility_with(camera, legs, leg, 1, method),
    ];
    let (a, b) = camera.visible_extent;
    let extent = (b - a) * legs[leg].length;
    let observable = limbs
        .iter()
        .all(|l| !l.visible.is_empty() && l.longest_px >= camera.min_segment_px);
    let visible_fraction =
        ((limbs[0].visible.total() + limbs[1].visible.total()) / (2.0 * extent)).clamp(0.0, 1.0);
    LegVisibility {
        limbs,
        observable,
        visible_fraction,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form without the pre-tests.
    const NO_CULL: Method = Method {
        cull: false,
        closed_form: true,
    };

    fn proj(a: [f64; 3], u: [f64; 3], q: f64, r: f64) -> LegProjection {
        LegProjection::new(0, Vector3::from(a), Vector3::from(u).normalize(), q, r).unwrap()
    }

    #[test]
    fn ray_cylinder() {
        // A vertical cylinder (along y) at z = 1, radius 0.1, from y = -0.5 to 0.5.
        let occ = proj([0.0, -0.5, 1.0], [0.0, 1.0, 0.0], 1.0, 0.1);
        assert!(ray_hits_cylinder(&Vector3::new(0.0, 0.0, 2.0), &occ));
        assert!(ray_hits_cylinder(&Vector3::new(0.09, 0.0, 2.0), &occ));
        // Beyond the radius (at depth 1 the ray is at x = 0.12).
        assert!(!ray_hits_cylinder(&Vector3::new(0.24, 0.0, 2.0), &occ));
        // In front of the cylinder: not hidden.
        assert!(!ray_hits_cylinder(&Vector3::new(0.0, 0.0, 0.85), &occ));
        // Beyond the axial extent (ray at y = 0.6 at depth 1).
        assert!(!ray_hits_cylinder(&Vector3::new(0.0, 1.2, 2.0), &occ));
        // Through the end cap region: y = 0.45 at depth 1.
        assert!(ray_hits_cylinder(&Vector3::new(0.0, 0.9, 2.0), &occ));
        // A ray parallel to the axis outside the cylinder.
        let along = proj([0.5, 0.0, 1.0], [0.0, 0.0, 1.0], 1.0, 0.1);
        assert!(!ray_hits_cylinder(&Vector3::new(0.0, 0.0, 5.0), &along));
    }

    /// Every limb point whose ray (beyond the point too) meets another leg lies in the
    /// computed shadow range.
    #[test]
    fn shadow_range_holds_every_shadowed_point() {
        use crate::camera::model::CameraPose;
        use crate::testutil::{Lcg, RandomPose};
        use crate::{Pose, Robot};
        let robot = Robot::deltalab();
        let mut rng = Lcg(8);
        let mut inside = 0;
        for _ in 0..100 {
            let az = rng.range(0.0, std::f64::consts::TAU);
            let eye = [1.2 * az.cos(), 1.2 * az.sin(), rng.range(0.0, 1.0)];
            let camera = Camera::new(
                Intrinsics::new(1280, 1024, 1000.0, 1000.0, 639.5, 511.5).unwrap(),
                CameraPose::look_at(eye, [0.0, 0.0, 0.2], [0.0, 0.0, 1.0]).unwrap(),
                [rng.range(0.005, 0.04); 6],
                (0.0, 1.0),
                20.0,
            )
            .unwrap();
            let pose: Pose = rng.pose_within(0.12, (0.27, 0.43), 0.2, 0.3);
            let scene = camera.scene(&robot, &pose).unwrap();
            for leg in 0..6 {
                let p = scene.projection(leg);
                for j in 0..2 {
                    for o in (0..6).filter(|&o| o != leg) {
                        let occ = scene.projection(o);
                        let range = (0.0, p.length);
                        let sr = shadow_range(p, j, occ, range);
                        for i in 0..400 {
                            let s = p.length * (i as f64 + 0.5) / 400.0;
                            let far = p.limb_point(j, s) * 1e4;
                            if ray_hits_cylinder(&far, occ) {
                                let (lo, hi) = sr.expect("shadowed point without a range");
                                assert!(s >= lo - 1e-9 && s <= hi + 1e-9, "{s} not in {lo} {hi}");
                                inside += 1;
                            }
                        }
                    }
                }
            }
        }
        assert!(inside > 1000, "{inside}");
    }

    /// A random camera around the DeltaLab robot (from far to a few centimetres from the legs,
    /// thin to thick legs, part of each leg observed) and a random pose of its workspace.
    fn random_scene_parts(rng: &mut crate::testutil::Lcg) -> (Camera, crate::Pose) {
        use crate::camera::model::CameraPose;
        use crate::testutil::RandomPose;
        let az = rng.range(0.0, std::f64::consts::TAU);
        let dist = rng.range(0.25, 2.5);
        let eye = [dist * az.cos(), dist * az.sin(), rng.range(-0.3, 1.2)];
        let target = [
            rng.range(-0.1, 0.1),
            rng.range(-0.1, 0.1),
            rng.range(0.0, 0.4),
        ];
        let f = rng.range(300.0, 2500.0);
        let radii = std::array::from_fn(|_| rng.range(0.003, 0.05));
        let extent = (rng.range(0.0, 0.3), rng.range(0.7, 1.0));
        let camera = Camera::new(
            Intrinsics::new(1280, 1024, f, f * rng.range(0.9, 1.1), 639.5, 511.5).unwrap(),
            CameraPose::look_at(eye, target, [0.0, 0.0, 1.0]).unwrap(),
            radii,
            extent,
            20.0,
        )
        .unwrap();
        (camera, rng.pose_within(0.12, (0.27, 0.43), 0.25, 0.4))
    }

    /// The visibility with the pre-tests is the visibility without them, to the bit, and the
    /// pre-tests do skip occluders (also ones that pass [`may_occlude`] and have a shadow
    /// range), while the scenes have plenty of occlusion.
    fn culls_agree(seed: u64, scenes: usize) -> (usize, usize, usize) {
        use crate::Robot;
        let robot = Robot::deltalab();
        let mut rng = crate::testutil::Lcg(seed);
        let (mut occluded, mut culled, mut culled_in_range) = (0, 0, 0);
        for _ in 0..scenes {
            let (camera, pose) = random_scene_parts(&mut rng);
            let Ok(scene) = camera.scene(&robot, &pose) else {
                continue;
            };
            let legs = scene.projections();
            for leg in 0..LEG_COUNT {
                let fast = leg_visibility_with(&camera, legs, leg, Method::FAST);
                let exact = leg_visibility_with(&camera, legs, leg, NO_CULL);
                assert_eq!(format!("{fast:?}"), format!("{exact:?}"), "leg {}", leg + 1);
                assert_eq!(fast, exact);
                let p = &legs[leg];
                for (j, l) in exact.limbs.iter().enumerate() {
                    occluded += usize::from(l.occluded_by != 0);
                    let Some(range) = l.in_image else { continue };
                    let w = LimbWedge::new(p, j, range);
                    for (o, occ) in legs.iter().enumerate() {
                        if o == leg || !may_occlude(p, j, occ) {
                            continue;
                        }
                        let near = nearest_distance(occ);
                        let sr = shadow_range(p, j, occ, range);
                        if !w.may_be_hidden_by(occ, near) {
                            culled += 1;
                            culled_in_range += usize::from(sr.is_some());
                        } else if sr.is_some_and(|r| LimbWedge::new(p, j, r).behind(near)) {
                            culled_in_range += 1;
                        }
                    }
                }
            }
        }
        (occluded, culled, culled_in_range)
    }

    #[test]
    fn pre_tests_change_no_visibility() {
        let (occluded, culled, culled_in_range) = culls_agree(31, 1500);
        assert!(occluded > 1000, "{occluded}");
        assert!(
            culled > 1000 && culled_in_range > 300,
            "{culled} {culled_in_range}"
        );
    }

    /// The servo benchmark's scene (DeltaLab camera, legs along the motion of
    /// `servo/simulate_10s_1khz_legs_236_camera`): the same visibility with and without the
    /// pre-tests, with legs partly hidden.
    #[test]
    fn pre_tests_change_no_visibility_along_the_servo_motion() {
        use crate::{Pose, Robot};
        let (robot, camera) = (Robot::deltalab(), Camera::deltalab());
        let mut hidden = 0;
        for i in 0..=200 {
            let t = i as f64 / 200.0;
            let pose = Pose::from_position(-0.1 * t, 0.1 * t, 0.3);
            let scene = camera.scene(&robot, &pose).unwrap();
            for leg in 0..LEG_COUNT {
                let fast = leg_visibility_with(&camera, scene.projections(), leg, Method::FAST);
                let exact = leg_visibility_with(&camera, scene.projections(), leg, NO_CULL);
                assert_eq!(format!("{fast:?}"), format!("{exact:?}"));
                hidden += usize::from(exact.limbs.iter().any(|l| l.occluded_by != 0));
            }
        }
        assert!(hidden > 300, "{hidden}");
    }

    /// Sampling and bisection everywhere (the pre-tests kept).
    const SAMPLED: Method = Method {
        cull: true,
        closed_form: false,
    };

    /// The closed form ([`Method::FAST`]) against sampling and bisection everywhere
    /// ([`SAMPLED`]) on `scenes` random scenes: the same legs hiding each limb, the same number
    /// of visible pieces, their ends within [`BISECTION_PX`] in the image, the same
    /// observability. Returns the limbs compared that some leg hides and the (limb, occluder)
    /// pairs taken in closed form and sampled.
    fn closed_form_agrees(seed: u64, scenes: usize) -> (usize, usize, usize) {
        use crate::Robot;
        let robot = Robot::deltalab();
        let mut rng = crate::testutil::Lcg(seed);
        let (mut occluded, mut closed, mut sampled) = (0, 0, 0);
        for _ in 0..scenes {
            let (camera, pose) = random_scene_parts(&mut rng);
            let Ok(scene) = camera.scene(&robot, &pose) else {
                continue;
            };
            let legs = scene.projections();
            let k = &camera.intrinsics;
            for leg in 0..LEG_COUNT {
                let fast = leg_visibility_with(&camera, legs, leg, Method::FAST);
                let slow = leg_visibility_with(&camera, legs, leg, SAMPLED);
                let p = &legs[leg];
                for (j, (f, s)) in fast.limbs.iter().zip(&slow.limbs).enumerate() {
                    let at = format!("leg {} limb {j}", leg + 1);
                    assert_eq!(f.in_image, s.in_image, "{at}");
                    assert_eq!(f.occluded_by, s.occluded_by, "{at}");
                    assert_eq!(f.visible.len(), s.visible.len(), "{at}: {f:?} {s:?}");
                    for (a, b) in f.visible.as_slice().iter().zip(s.visible.as_slice()) {
                        for (x, y) in [(a.0, b.0), (a.1, b.1)] {
                            let d = (k.pixel(&p.limb_point(j, x)) - k.pixel(&p.limb_point(j, y)))
                                .norm();
                            assert!(d <= BISECTION_PX, "{at}: ends {x} {y} {d} px apart");
                        }
                    }
                    assert!(
                        (f.longest_px - s.longest_px).abs() <= 2.0 * BISECTION_PX,
                        "{at}"
                    );
                    occluded += usize::from(f.occluded_by != 0);
                    let Some(range) = f.in_image else { continue };
                    for (o, occ) in legs.iter().enumerate() {
                        if o == leg || !may_occlude(p, j, occ) {
                            continue;
                        }
                        let Some(sr) = shadow_range(p, j, occ, range) else {
                            continue;
                        };
                        if in_front(occ) && limb_clear_of(p, j, occ, sr) {
                            closed += 1;
                        } else {
                            sampled += 1;
                        }
                    }
                }
                // Piece lengths agree to twice the end tolerance, so observability may differ
                // only for a limb within that of `min_segment_px`.
                let near_threshold = fast.limbs.iter().zip(&slow.limbs).any(|(f, s)| {
                    (f.longest_px - camera.min_segment_px).abs() <= 2.0 * BISECTION_PX
                        || (s.longest_px - camera.min_segment_px).abs() <= 2.0 * BISECTION_PX
                });
                assert!(
                    fast.observable == slow.observable || near_threshold,
                    "leg {}: {fast:?} {slow:?}",
                    leg + 1
                );
            }
        }
        (occluded, closed, sampled)
    }

    #[test]
    fn closed_form_agrees_with_sampling() {
        let (occluded, closed, sampled) = closed_form_agrees(41, 1500);
        eprintln!("{occluded} hidden limbs, {closed} pairs in closed form, {sampled} sampled");
        assert!(occluded > 1000, "{occluded}");
        assert!(closed > 3000 && sampled > 100, "{closed} {sampled}");
    }

    /// The servo benchmark's scene: the closed form is the sampled visibility to
    /// [`BISECTION_PX`], and most pairs take the closed form.
    #[test]
    fn closed_form_agrees_with_sampling_along_the_servo_motion() {
        use crate::{Pose, Robot};
        let (robot, camera) = (Robot::deltalab(), Camera::deltalab());
        let k = &camera.intrinsics;
        let (mut hidden, mut closed, mut sampled) = (0, 0, 0);
        for i in 0..=200 {
            let t = i as f64 / 200.0;
            let pose = Pose::from_position(-0.1 * t, 0.1 * t, 0.3);
            let scene = camera.scene(&robot, &pose).unwrap();
            let legs = scene.projections();
            for leg in 0..LEG_COUNT {
                let fast = leg_visibility_with(&camera, legs, leg, Method::FAST);
                let slow = leg_visibility_with(&camera, legs, leg, SAMPLED);
                let p = &legs[leg];
                for (j, (f, s)) in fast.limbs.iter().zip(&slow.limbs).enumerate() {
                    assert_eq!(f.occluded_by, s.occluded_by);
                    assert_eq!(f.visible.len(), s.visible.len());
                    for (a, b) in f.visible.as_slice().iter().zip(s.visible.as_slice()) {
                        for (x, y) in [(a.0, b.0), (a.1, b.1)] {
                            let d = (k.pixel(&p.limb_point(j, x)) - k.pixel(&p.limb_point(j, y)))
                                .norm();
                            assert!(d <= BISECTION_PX, "{d} px");
                        }
                    }
                    hidden += usize::from(f.occluded_by != 0);
                    let Some(range) = f.in_image else { continue };
                    for (o, occ) in legs.iter().enumerate() {
                        if o != leg
                            && may_occlude(p, j, occ)
                            && let Some(sr) = shadow_range(p, j, occ, range)
                        {
                            if in_front(occ) && limb_clear_of(p, j, occ, sr) {
                                closed += 1;
                            } else {
                                sampled += 1;
                            }
                        }
                    }
                }
            }
        }
        eprintln!("{hidden} hidden limbs, {closed} pairs in closed form, {sampled} sampled");
        assert!(hidden > 300, "{hidden}");
        assert!(closed > 10 * sampled, "{closed} {sampled}");
    }

    /// The closest distance of two segments: crossing, parallel, skew with clamped ends,
    /// degenerate.
    #[test]
    fn segment_distances() {
        let v = |x: f64, y: f64, z: f64| Vector3::new(x, y, z);
        let o = v(0.0, 0.0, 0.0);
        let d = segment_distance(
            &v(-1.0, 0.0, 0.0),
            &v(1.0, 0.0, 0.0),
            &v(0.0, -1.0, 2.0),
            &v(0.0, 1.0, 2.0),
        );
        assert!((d - 2.0).abs() < 1e-15, "{d}");
        let d = segment_distance(&o, &v(1.0, 0.0, 0.0), &v(0.5, 0.3, 0.0), &v(3.0, 0.3, 0.0));
        assert!((d - 0.3).abs() < 1e-15, "{d}");
        let d = segment_distance(&o, &v(1.0, 0.0, 0.0), &v(2.0, 1.0, 0.0), &v(2.0, 3.0, 0.0));
        assert!((d - 2f64.sqrt()).abs() < 1e-15, "{d}");
        let d = segment_distance(&o, &o, &v(1.0, 1.0, 0.0), &v(1.0, -1.0, 0.0));
        assert!((d - 1.0).abs() < 1e-15, "{d}");
        let d = segment_distance(&o, &o, &v(0.0, 3.0, 4.0), &v(0.0, 3.0, 4.0));
        assert!((d - 5.0).abs() < 1e-15, "{d}");
        // Against a brute-force minimum on random segments.
        let mut rng = crate::testutil::Lcg(5);
        for _ in 0..200 {
            let mut p = || Vector3::from(rng.array::<3>()) * 2.0 - Vector3::repeat(1.0);
            let (a, b, c, e) = (p(), p(), p(), p());
            let d = segment_distance(&a, &b, &c, &e);
            let mut best = f64::INFINITY;
            for i in 0..=200 {
                for l in 0..=200 {
                    let x = a + (b - a) * (i as f64 / 200.0);
                    let y = c + (e - c) * (l as f64 / 200.0);
                    best = best.min((x - y).norm());
                }
            }
            assert!(d <= best + 1e-12 && d >= best - 2e-2, "{d} {best}");
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

        /// [`pre_tests_change_no_visibility`] on further seeds.
        #[test]
        fn pre_tests_change_no_visibility_prop(seed in 0u64..u64::MAX) {
            culls_agree(seed, 20);
        }

        /// [`closed_form_agrees_with_sampling`] on further seeds.
        #[test]
        fn closed_form_agrees_with_sampling_prop(seed in 0u64..u64::MAX) {
            closed_form_agrees(seed, 20);
        }
    }

    #[test]
    fn pieces_and_clipping() {
        let k = Intrinsics::new(640, 480, 500.0, 500.0, 319.5, 239.5).unwrap();
        // A leg along +x at depth 2, crossing the whole image.
        let p = proj([-5.0, 0.0, 2.0], [1.0, 0.0, 0.0], 10.0, 0.01);
        let (lo, hi) = clip_to_image(&k, &p, 0, (0.0, 10.0), 0.0).unwrap();
        let [a, b] = piece_pixels(&k, &p, 0, (lo, hi));
        assert!(
            (a.x + 0.5).abs() < 1e-9 && (b.x - 639.5).abs() < 1e-9,
            "{a} {b}"
        );
        // A leg behind the camera.
        let back = proj([-5.0, 0.0, -2.0], [1.0, 0.0, 0.0], 10.0, 0.01);
        assert!(clip_to_image(&k, &back, 0, (0.0, 10.0), 0.0).is_none());
        // A leg going from behind to in front: clipped at the near plane, then by the image.
        let through = proj([0.0, 0.1, -1.0], [0.0, 0.0, 1.0], 3.0, 0.01);
        let (lo, _) = clip_to_image(&k, &through, 0, (0.0, 3.0), 0.0).unwrap();
        assert!(through.limb_point(0, lo).z > 0.0);
    }
}
