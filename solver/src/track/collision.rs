//! Collisions of branches: folds located from the squared separation of a pair, transversal
//! crossings of two real branches, and the continuation of a pair past its meeting point
//! (module docs of [`crate::track`]).

use super::{Collision, CollisionKind};
use crate::error::{Result, SolverError};
use crate::hidden::HiddenSystem;
use crate::hidden::projective::{C3, C4, chart, lift, newton, norm4, pdist, real4, zero};
use num_complex::Complex64;

/// `sum |a_m - b_m|^2`, square root.
pub(super) fn dist(a: &C3, b: &C3) -> f64 {
    (0..3).map(|m| (a[m] - b[m]).norm_sqr()).sum::<f64>().sqrt()
}

pub(super) fn is_real(t: &C3) -> bool {
    t.iter().all(|v| v.im == 0.0)
}

pub(super) fn size(t: &C3) -> f64 {
    1.0 + t.iter().fold(0.0f64, |m, v| m.max(v.norm_sqr().sqrt()))
}

/// For each point, the index of an earlier point that is its exact complex conjugate
/// (`x_c = conj(x_l)`, not real), if any; each earlier point serves at most one later one.
///
/// The quadrics have real coefficients and every operation of the predictor and the corrector
/// (complex products and sums, divisions by real norms, pivoting on `|a|^2`) commutes exactly
/// with conjugation in IEEE arithmetic, so the tangent and the corrected point of `x_c` are
/// the conjugates of those of `x_l`, to the bit: they are computed once.
pub(super) fn conjugate_leaders(x: &[C4]) -> Vec<Option<usize>> {
    let mut leaders = vec![None; x.len()];
    let mut taken = vec![false; x.len()];
    for c in 0..x.len() {
        if real4(&x[c]) {
            continue;
        }
        let mate = (0..c).find(|&l| {
            !taken[l] && leaders[l].is_none() && (0..4).all(|m| x[l][m] == x[c][m].conj())
        });
        if let Some(l) = mate {
            leaders[c] = Some(l);
            taken[l] = true;
        }
    }
    leaders
}

/// Holomorphic squared separation `sum (a - b)^2`, and its `s`-derivative.
pub(super) fn separation(a: &C3, b: &C3, ta: &C3, tb: &C3) -> (Complex64, Complex64) {
    let mut d = zero();
    let mut dd = zero();
    for m in 0..3 {
        let x = a[m] - b[m];
        d += x * x;
        dd += x * (ta[m] - tb[m]) * 2.0;
    }
    (d, dd)
}

/// Whether two branches form a pair that can fold on a real path: both real, or complex
/// conjugates of each other.
pub(super) fn foldable(a: &C3, b: &C3) -> bool {
    match (is_real(a), is_real(b)) {
        (true, true) => true,
        (false, false) => {
            let gap = dist(a, b);
            let conj: C3 = b.map(|v| v.conj());
            dist(a, &conj) <= 1e-3 * gap + 1e-12 * size(a)
        }
        _ => false,
    }
}

/// Affine views `(t, dt/ds)` of the finite branches.
pub(super) type Views = Vec<Option<(C3, C3)>>;

/// The nearest fold ahead: `(delta = s* - s, a, b)` with `0 < delta <= horizon`.
#[allow(clippy::needless_range_loop)]
pub(super) fn fold_ahead(v: &Views, horizon: f64) -> Option<(f64, usize, usize)> {
    let mut best: Option<(f64, usize, usize)> = None;
    for a in 0..v.len() {
        let Some((ta, pa)) = &v[a] else { continue };
        for b in a + 1..v.len() {
            let Some((tb, pb)) = &v[b] else { continue };
            if !foldable(ta, tb) {
                continue;
            }
            let (d, dd) = separation(ta, tb, pa, pb);
            if dd.re == 0.0 {
                continue;
            }
            let delta = -d.re / dd.re;
            if delta > 0.0 && delta <= horizon && best.is_none_or(|(x, _, _)| delta < x) {
                best = Some((delta, a, b));
            }
        }
    }
    best
}

/// Snaps a nearly real point onto the reals (after a complex-to-real collision).
pub(super) fn snap(sys: &HiddenSystem, x: C4, max_iter: usize) -> Option<C4> {
    let im = x.iter().fold(0.0f64, |m, v| m.max(v.im.abs()));
    if im <= 1e-8 * norm4(&x) {
        // Rotate the common phase away first.
        let p = x.iter().fold(zero(), |acc, v| {
            if v.norm_sqr().sqrt() > acc.norm_sqr().sqrt() {
                *v
            } else {
                acc
            }
        });
        let ph = p.conj() / p.norm_sqr().sqrt();
        let r = x.map(|v| Complex64::new((v * ph).re, 0.0));
        newton(sys, r, &chart(&r), max_iter).map(|(x, _)| x)
    } else {
        None
    }
}

/// The state after continuing a pair past a collision.
pub(super) struct Jump {
    pub(super) x: Vec<C4>,
    pub(super) s_star: f64,
    pub(super) s_after: f64,
    pub(super) sys: HiddenSystem,
    pub(super) kind: CollisionKind,
}

/// Continues all branches from `s` past the collision of `a` and `b` predicted at
/// `s + delta` (fold estimate): first as a transversal crossing of two real branches (each
/// goes on along its tangent, real Newton must find both, distinct), else as a fold (the
/// upper-half-plane detour of the module docs).
#[allow(clippy::too_many_arguments)]
pub(super) fn cross(
    x: &[C4],
    xp: &[C4],
    views: &Views,
    (a, b): (usize, usize),
    s: f64,
    delta: f64,
    system_at: &dyn Fn(f64) -> Result<HiddenSystem>,
    iters: usize,
    fold_window: f64,
) -> Result<Option<Jump>> {
    let (Some(va), Some(vb)) = (views[a], views[b]) else {
        return Err(SolverError::NoConvergence(
            "tracking: collision at infinity".into(),
        ));
    };
    let pair = Pair {
        x,
        xp,
        a,
        b,
        va,
        vb,
        s,
        iters,
    };
    if is_real(&va.0)
        && is_real(&vb.0)
        && let Some(jump) = pair.transversal(delta, system_at)?
    {
        return Ok(Some(jump));
    }
    // Fold: the pair turns through the complex plane (only close to it: the square-root
    // model of the detour is first order).
    if delta > fold_window {
        return Ok(None);
    }
    pair.fold(delta, system_at).map(Some)
}

/// A pair `(a, b)` about to meet, with the state of all branches.
struct Pair<'a> {
    x: &'a [C4],
    xp: &'a [C4],
    a: usize,
    b: usize,
    /// `(t, dt/ds)` of `a` and of `b`.
    va: (C3, C3),
    vb: (C3, C3),
    s: f64,
    iters: usize,
}

impl Pair<'_> {
    /// Whether no two branches of `y` coincide.
    fn distinct(&self, y: &[C4]) -> bool {
        let n = self.x.len();
        (0..n).all(|c| (c + 1..n).all(|e| pdist(&y[c], &y[e]) > 1e-12))
    }

    /// Every branch moved along its tangent by `dh`.
    fn advance(&self, dh: f64) -> Vec<C4> {
        (0..self.x.len())
            .map(|c| std::array::from_fn(|m| self.x[c][m] + self.xp[c][m] * dh))
            .collect()
    }

    /// Transversal crossing of two real branches: each goes on along its own tangent past the
    /// closest approach of their linear motions; kept when real Newton lands both next to
    /// their own predictions, real and distinct.
    fn transversal(
        &self,
        delta: f64,
        system_at: &dyn Fn(f64) -> Result<HiddenSystem>,
    ) -> Result<Option<Jump>> {
        let ((ta, pa), (tb, pb), s) = (self.va, self.vb, self.s);
        let (a, b) = (self.a, self.b);
        let d: C3 = std::array::from_fn(|m| ta[m] - tb[m]);
        let dp: C3 = std::array::from_fn(|m| pa[m] - pb[m]);
        let dp2: f64 = dp.iter().map(|v| v.norm_sqr()).sum();
        let dd: f64 = (0..3).map(|m| (d[m] * dp[m].conj()).re).sum();
        let delta_c = -dd / dp2;
        if !(delta_c > 0.0 && delta_c <= 4.0 * delta && s + delta_c < 1.0) {
            return Ok(None);
        }
        let s_star = s + delta_c;
        let s_after = (s_star + delta_c).min(1.0);
        let sys = system_at(s_after)?;
        let dh = s_after - s;
        let mut pred = self.advance(dh);
        let pa_t: C3 = std::array::from_fn(|m| ta[m] + pa[m] * dh);
        let pb_t: C3 = std::array::from_fn(|m| tb[m] + pb[m] * dh);
        pred[a] = lift(&pa_t);
        pred[b] = lift(&pb_t);
        let corrected: Option<Vec<C4>> = (0..self.x.len())
            .map(|c| newton(&sys, pred[c], &chart(&self.x[c]), self.iters).map(|(y, _)| y))
            .collect();
        let Some(next) = corrected else {
            return Ok(None);
        };
        let gap = pdist(&next[a], &next[b]);
        let on_own =
            pdist(&next[a], &pred[a]) < 0.25 * gap && pdist(&next[b], &pred[b]) < 0.25 * gap;
        let kept = on_own && real4(&next[a]) && real4(&next[b]) && self.distinct(&next);
        Ok(kept.then_some(Jump {
            x: next,
            s_star,
            s_after,
            sys,
            kind: CollisionKind::Crossing,
        }))
    }

    /// Fold at `s + delta`: the pair is predicted along the upper-half-plane detour (to first
    /// order the half separation `d` turns into `-i d`), all branches corrected, a pair that
    /// became real snapped onto the reals; it must come out as far apart as it went in.
    fn fold(&self, delta: f64, system_at: &dyn Fn(f64) -> Result<HiddenSystem>) -> Result<Jump> {
        let ((ta, pa), (tb, pb), s) = (self.va, self.vb, self.s);
        let (a, b, iters) = (self.a, self.b, self.iters);
        let s_star = s + delta;
        let s_after = (s_star + delta).min(1.0);
        let sys = system_at(s_after)?;
        let dh = s_after - s;
        let mut pred = self.advance(dh);
        let scale = ((s_after - s_star) / delta).max(0.0).sqrt();
        let minus_i = Complex64::new(0.0, -1.0);
        let mut qa = [zero(); 3];
        let mut qb = [zero(); 3];
        for m in 0..3 {
            let mid = (ta[m] + tb[m]) * 0.5 + (pa[m] + pb[m]) * (0.5 * dh);
            let half = (ta[m] - tb[m]) * 0.5 * minus_i * scale;
            qa[m] = mid + half;
            qb[m] = mid - half;
        }
        let was_real = is_real(&ta);
        pred[a] = lift(&qa);
        pred[b] = lift(&qb);
        let mut next: Option<Vec<C4>> = (0..self.x.len())
            .map(|c| {
                let ch = if c == a || c == b {
                    chart(&pred[c])
                } else {
                    chart(&self.x[c])
                };
                newton(&sys, pred[c], &ch, iters).map(|(y, _)| y)
            })
            .collect();
        if let Some(y) = next.as_mut()
            && !was_real
        {
            // A conjugate pair became real: put it exactly on the reals.
            for c in [a, b] {
                match snap(&sys, y[c], iters) {
                    Some(r) => y[c] = r,
                    None => {
                        next = None;
                        break;
                    }
                }
            }
        }
        let separated =
            |y: &[C4]| pdist(&y[a], &y[b]) > 0.5 * pdist(&lift(&ta), &lift(&tb)) * scale;
        match next {
            Some(y) if self.distinct(&y) && separated(&y) => Ok(Jump {
                x: y,
                s_star,
                s_after,
                sys,
                kind: if was_real {
                    CollisionKind::RealToComplex
                } else {
                    CollisionKind::ComplexToReal
                },
            }),
            _ => Err(SolverError::NoConvergence(format!(
                "tracking: could not continue branches {} and {} past their collision at \
                 s = {s_star:.9}",
                a + 1,
                b + 1
            ))),
        }
    }
}

/// What the branches met on the way (indexed by branch, not by position in the state).
pub(super) struct Events {
    /// [`super::Branch::stayed_real`].
    pub(super) stayed_real: Vec<bool>,
    /// [`super::Branch::collision_s`].
    pub(super) collision_s: Vec<Option<f64>>,
    /// [`super::Track::collisions`].
    pub(super) collisions: Vec<Collision>,
}

impl Events {
    /// Continues past the collision of the branches `pair` that `jump` went through: records
    /// it (their first collision is `s*`; they stay real only through a crossing of two real
    /// branches) and returns the state after it, `(X, s_after, system, next step)` with the
    /// next step `growth (s_after - s*)`, at least `min_step`.
    pub(super) fn pass(
        &mut self,
        pair: [usize; 2],
        jump: Jump,
        growth: f64,
        min_step: f64,
    ) -> (Vec<C4>, f64, HiddenSystem, f64) {
        for c in pair {
            self.stayed_real[c] &= jump.kind == CollisionKind::Crossing;
            self.collision_s[c].get_or_insert(jump.s_star);
        }
        self.collisions.push(Collision {
            s: jump.s_star,
            branches: pair,
            kind: jump.kind,
        });
        let h = (growth * (jump.s_after - jump.s_star)).max(min_step);
        (jump.x, jump.s_after, jump.sys, h)
    }
}

pub(super) fn closest_pair(x: &[C4]) -> (usize, usize) {
    let (mut a, mut b, mut best) = (0, 1, f64::INFINITY);
    for c in 0..x.len() {
        for e in c + 1..x.len() {
            let d = pdist(&x[c], &x[e]);
            if d < best {
                (a, b, best) = (c, e, d);
            }
        }
    }
    (a, b)
}

/// Continues all branches past the meeting of the closest pair `(a, b)` (chordal distance)
/// when neither a fold nor the affine crossing test applies — typically two complex branches
/// passing each other at infinity: each goes on along its own tangent to `s* + jump`, and the
/// result is kept only if Newton lands every branch next to its own prediction.
#[allow(clippy::needless_range_loop)]
pub(super) fn cross_any(
    x: &[C4],
    xp: &[C4],
    s: f64,
    system_at: &dyn Fn(f64) -> Result<HiddenSystem>,
    iters: usize,
) -> Option<Jump> {
    let n = x.len();
    let (a, b) = closest_pair(x);
    let mut dot = zero();
    for m in 0..4 {
        dot += x[b][m].conj() * x[a][m];
    }
    let ph = if dot.norm_sqr().sqrt() > 0.0 {
        dot / dot.norm_sqr().sqrt()
    } else {
        Complex64::new(1.0, 0.0)
    };
    let d: C4 = std::array::from_fn(|m| x[a][m] - x[b][m] * ph);
    let dp: C4 = std::array::from_fn(|m| xp[a][m] - xp[b][m] * ph);
    let dp2: f64 = dp.iter().map(|v| v.norm_sqr()).sum();
    let dd: f64 = (0..4).map(|m| (d[m] * dp[m].conj()).re).sum();
    let s_star = s + (-dd / dp2).max(0.0);
    for jump in [1e-4, 1e-5, 1e-3, 1e-6] {
        let s_after = (s_star + jump).min(1.0);
        if s_after <= s {
            continue;
        }
        let Ok(sys) = system_at(s_after) else {
            continue;
        };
        let dh = s_after - s;
        let pred: Vec<C4> = (0..n)
            .map(|c| std::array::from_fn(|m| x[c][m] + xp[c][m] * dh))
            .collect();
        let Some(next): Option<Vec<C4>> = (0..n)
            .map(|c| newton(&sys, pred[c], &chart(&x[c]), iters).map(|(y, _)| y))
            .collect()
        else {
            continue;
        };
        let ok = (0..n).all(|c| {
            let gap = (0..n)
                .filter(|&e| e != c)
                .map(|e| pdist(&next[c], &next[e]))
                .fold(f64::INFINITY, f64::min);
            pdist(&next[c], &pred[c]) < 0.25 * gap && real4(&next[c]) == real4(&x[c])
        });
        if ok {
            return Some(Jump {
                x: next,
                s_star,
                s_after,
                sys,
                kind: CollisionKind::Crossing,
            });
        }
    }
    None
}
