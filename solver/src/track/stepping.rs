//! The stepping loop of the continuation: one [`Tracker::step`] predicts every branch along its
//! tangent, corrects it by Newton at the new `s`, and accepts the step only when no branch
//! jumped and no fold was crossed unnoticed; otherwise it shortens the step towards the fold
//! ahead, continues a pair past a collision, or stops following two complex branches that meet
//! near infinity (module docs of [`crate::track`]).

use super::collision::{
    Events, Views, closest_pair, conjugate_leaders, cross, cross_any, fold_ahead, foldable,
    separation,
};
use super::{CROSSING_WINDOW, DERIVATIVE_STEP, TrackOptions};
use crate::error::{Result, SolverError};
use crate::hidden::HiddenSystem;
use crate::hidden::projective::{
    C4, affine, affine_rate, chart, coefficient_rates, conj4, newton, norm4, pdist, pdist_scaled,
    ptangent, real4, zero,
};

/// The state of the continuation between steps.
pub(super) struct Tracker<'a, F: Fn(f64) -> Result<HiddenSystem>> {
    /// The system of the path at `s`.
    system_at: &'a F,
    options: &'a TrackOptions,
    /// The followed branches (projective points), in positions.
    pub(super) x: Vec<C4>,
    /// Positions -> branch indices (branches stopped near infinity are removed).
    pub(super) ids: Vec<usize>,
    /// Where each branch (by index) stopped being followed.
    pub(super) lost: Vec<Option<f64>>,
    /// Collisions and realness, by branch index.
    pub(super) events: Events,
    sys: HiddenSystem,
    s: f64,
    h: f64,
    /// Accepted steps.
    pub(super) steps: usize,
    /// Rejected (shortened) steps.
    pub(super) rejected: usize,
    /// Corrected points of the step being tried.
    next: Vec<C4>,
    /// Each branch's distance to its nearest other branch at the start of the step.
    gaps: Vec<f64>,
}

/// The tangents and affine views of all branches at the start of a step.
struct Frame {
    /// `dX/ds` per position.
    xp: Vec<C4>,
    /// The earlier branch whose exact conjugate a branch is ([`conjugate_leaders`]).
    leaders: Vec<Option<usize>>,
    /// `(t, dt/ds)` of the branches not too far out (collisions are located there).
    views: Views,
}

impl<'a, F: Fn(f64) -> Result<HiddenSystem>> Tracker<'a, F> {
    /// Starts from the projective points `x` of the solutions of `sys` at `s = 0`.
    pub(super) fn new(
        x: Vec<C4>,
        sys: HiddenSystem,
        system_at: &'a F,
        options: &'a TrackOptions,
    ) -> Self {
        let n = x.len();
        let real: Vec<bool> = x.iter().map(real4).collect();
        Self {
            system_at,
            options,
            ids: (0..n).collect(),
            lost: vec![None; n],
            events: Events {
                stayed_real: real,
                collision_s: vec![None; n],
                collisions: Vec::new(),
            },
            sys,
            s: 0.0,
            h: options.initial_step,
            steps: 0,
            rejected: 0,
            next: vec![[zero(); 4]; n],
            gaps: vec![0.0; n],
            x,
        }
    }

    /// Steps until `s = 1`.
    pub(super) fn run(&mut self) -> Result<()> {
        while self.s < 1.0 {
            if self.steps + self.rejected >= self.options.max_steps {
                return Err(SolverError::NoConvergence(format!(
                    "tracking: more than {} steps at s = {:.6}",
                    self.options.max_steps, self.s
                )));
            }
            self.step()?;
        }
        Ok(())
    }

    /// One step: a jump past a collision just ahead, or a predictor-corrector step that is
    /// accepted or rejected.
    fn step(&mut self) -> Result<()> {
        let frame = self.frame()?;
        self.update_gaps();
        let (s1, h_try) = self.target();
        if self.pass_collision_ahead(&frame, h_try)? {
            return Ok(());
        }
        let sys1 = (self.system_at)(s1)?;
        match self.correct(&frame, &sys1, h_try) {
            Some(worst) if !self.crosses_fold(&frame.views) => {
                self.accept(sys1, s1, h_try, worst);
                Ok(())
            }
            _ => self.reject(&frame, h_try),
        }
    }

    /// Tangents at `s` (by a forward difference of the coefficients, backward at the end) and
    /// the affine views.
    fn frame(&self) -> Result<Frame> {
        let s = self.s;
        let (se, sign) = if s + DERIVATIVE_STEP <= 1.0 {
            (s + DERIVATIVE_STEP, 1.0)
        } else {
            (s - DERIVATIVE_STEP, -1.0)
        };
        let dq = coefficient_rates(&self.sys, &(self.system_at)(se)?, sign * DERIVATIVE_STEP);
        let leaders = conjugate_leaders(&self.x);
        let mut xp: Vec<C4> = Vec::with_capacity(self.x.len());
        for (c, p) in self.x.iter().enumerate() {
            let t = match leaders[c] {
                Some(l) => conj4(&xp[l]),
                None => ptangent(&self.sys, &dq, p).ok_or_else(|| {
                    SolverError::NoConvergence(format!(
                        "tracking: singular Jacobian on a branch at s = {s:.9}"
                    ))
                })?,
            };
            xp.push(t);
        }
        let x = &self.x;
        let views: Views = (0..x.len())
            .map(|c| {
                (x[c][0].norm_sqr().sqrt() > 1e-4 * norm4(&x[c]))
                    .then(|| affine(&x[c]).zip(affine_rate(&x[c], &xp[c])))
                    .flatten()
            })
            .collect();
        Ok(Frame { xp, leaders, views })
    }

    /// Each branch's chordal distance to its nearest other branch.
    fn update_gaps(&mut self) {
        let x = &self.x;
        let n = x.len();
        self.gaps.iter_mut().for_each(|g| *g = f64::INFINITY);
        let inv: Vec<f64> = x.iter().map(|p| 1.0 / norm4(p)).collect();
        for a in 0..n {
            let xs = x[a].map(|v| v * inv[a]);
            for b in a + 1..n {
                let d = pdist_scaled(&x[a], &xs, &x[b], inv[b]);
                self.gaps[a] = self.gaps[a].min(d);
                self.gaps[b] = self.gaps[b].min(d);
            }
        }
    }

    /// The end `s1` of the step to try and its length (landing exactly on `s = 1`).
    fn target(&self) -> (f64, f64) {
        let s = self.s;
        let mut h_try = self.h.min(1.0 - s);
        let mut s1 = s + h_try;
        if 1.0 - s1 < 1e-15 {
            s1 = 1.0;
            h_try = 1.0 - s;
        }
        (s1, h_try)
    }

    /// A collision ahead within the step and close enough: continues the pair past it.
    fn pass_collision_ahead(&mut self, f: &Frame, h_try: f64) -> Result<bool> {
        let s = self.s;
        let Some((delta, a, b)) = fold_ahead(&f.views, h_try.max(CROSSING_WINDOW).min(1.0 - s))
        else {
            return Ok(false);
        };
        if delta > CROSSING_WINDOW {
            return Ok(false);
        }
        let o = self.options;
        let Some(jump) = cross(
            &self.x,
            &f.xp,
            &f.views,
            (a, b),
            s,
            delta,
            self.system_at,
            o.max_corrector_iterations,
            o.fold_window,
        )?
        else {
            return Ok(false);
        };
        let pair = [self.ids[a], self.ids[b]];
        (self.x, self.s, self.sys, self.h) = self.events.pass(pair, jump, 4.0, o.min_step);
        self.steps += 1;
        Ok(true)
    }

    /// Predicts and corrects every branch at `sys1`, into `next`: the largest number of
    /// Newton iterations used, or `None` when a corrector fails or a branch moved by 0.45 of
    /// its gap or more (it could have jumped to another branch).
    fn correct(&mut self, f: &Frame, sys1: &HiddenSystem, h_try: f64) -> Option<usize> {
        let iters = self.options.max_corrector_iterations;
        let mut worst = 0usize;
        for a in 0..self.x.len() {
            let x = &self.x[a];
            let corrected = match f.leaders[a] {
                Some(l) => Some((conj4(&self.next[l]), 0)),
                None => {
                    let pred: C4 = std::array::from_fn(|m| x[m] + f.xp[a][m] * h_try);
                    newton(sys1, pred, &chart(x), iters)
                }
            };
            match corrected {
                Some((y, k)) if pdist(&y, x) < 0.45 * self.gaps[a] => {
                    self.next[a] = y;
                    worst = worst.max(k);
                }
                _ => return None,
            }
        }
        Some(worst)
    }

    /// Whether a foldable pair's squared separation changed sign over the corrected step (a
    /// fold crossed: the step is refused).
    #[allow(clippy::needless_range_loop)]
    fn crosses_fold(&self, views: &Views) -> bool {
        for a in 0..views.len() {
            let Some((ta, pa)) = &views[a] else { continue };
            for b in a + 1..views.len() {
                let Some((tb, pb)) = &views[b] else { continue };
                if !foldable(ta, tb) {
                    continue;
                }
                let (Some(na), Some(nb)) = (affine(&self.next[a]), affine(&self.next[b])) else {
                    continue;
                };
                let d0 = separation(ta, tb, pa, pb).0.re;
                let d1 = separation(&na, &nb, pa, pb).0.re;
                if d0 * d1 <= 0.0 {
                    return true;
                }
            }
        }
        false
    }

    /// Takes the corrected step and adapts the next one (x2 after easy corrections).
    fn accept(&mut self, sys1: HiddenSystem, s1: f64, h_try: f64, worst: usize) {
        std::mem::swap(&mut self.x, &mut self.next);
        self.sys = sys1;
        self.s = s1;
        self.steps += 1;
        self.h = match worst {
            0..=3 => (h_try * 2.0).min(self.options.max_step),
            4 => h_try,
            _ => h_try * 0.7,
        }
        .max(self.options.min_step);
    }

    /// A refused step: shortens it (towards the fold ahead, geometrically), and when it
    /// underflows continues the closest pair past its meeting, stops following two complex
    /// branches meeting near infinity, or fails.
    fn reject(&mut self, f: &Frame, h_try: f64) -> Result<()> {
        self.rejected += 1;
        self.h = match fold_ahead(&f.views, h_try) {
            // Approach the fold geometrically: land at a tenth of the remaining distance.
            Some((delta, _, _)) => (0.9 * delta).min(0.5 * h_try),
            None => 0.5 * h_try,
        };
        let iters = self.options.max_corrector_iterations;
        if self.h < 1e-10
            && let Some(jump) = cross_any(&self.x, &f.xp, self.s, self.system_at, iters)
        {
            let (a, b) = closest_pair(&self.x);
            let pair = [self.ids[a], self.ids[b]];
            let min_step = self.options.min_step;
            (self.x, self.s, self.sys, self.h) = self.events.pass(pair, jump, 1.0, min_step);
            self.steps += 1;
            return Ok(());
        }
        if self.h < self.options.min_step {
            return self.drop_pair_at_infinity();
        }
        Ok(())
    }

    /// Two complex branches meeting near infinity: stop following them (reported as lost)
    /// rather than guess their continuation. Anything else is a step-size underflow.
    fn drop_pair_at_infinity(&mut self) -> Result<()> {
        let x = &self.x;
        let (a, b) = closest_pair(x);
        let far = |c: usize| x[c][0].norm_sqr().sqrt() < 1e-3 * norm4(&x[c]) && !real4(&x[c]);
        if !(far(a) && far(b)) {
            return Err(SolverError::NoConvergence(format!(
                "tracking: step size underflow at s = {:.12} (solutions meeting away from a \
                 simple fold or crossing)",
                self.s
            )));
        }
        for c in [b, a] {
            self.lost[self.ids[c]] = Some(self.s);
            self.x.remove(c);
            self.ids.remove(c);
        }
        self.next.truncate(self.x.len());
        self.gaps.truncate(self.x.len());
        self.h = 1e-6;
        Ok(())
    }
}
