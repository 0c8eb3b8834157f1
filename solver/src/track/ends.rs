//! The branches at `s = 1`: the tracked end points matched one to one to the solutions of the
//! end problem, nearest pairs first.

use super::collision::{dist, size};
use super::stepping::Tracker;
use super::{Branch, END_MATCH_TOLERANCE};
use crate::hidden::HiddenFk;
use crate::hidden::projective::{C3, affine};
use num_complex::Complex64;

/// One [`Branch`] per start solution, from the tracker's end state.
pub(super) fn branches<F: Fn(f64) -> crate::error::Result<crate::hidden::HiddenSystem>>(
    tracker: &Tracker<'_, F>,
    start: &HiddenFk,
    end: &HiddenFk,
    start_real: &[bool],
    l: f64,
) -> Vec<Branch> {
    let n = start.solutions.len();
    let ids = &tracker.ids;
    let t: Vec<C3> = tracker
        .x
        .iter()
        .map(|p| affine(p).unwrap_or([Complex64::new(f64::MAX, 0.0); 3]))
        .collect();
    let match_of = match_ends(&t, ids, end, l, n);
    let mut end_t: Vec<Option<C3>> = vec![None; n];
    for (a, p) in t.iter().enumerate() {
        end_t[ids[a]] = Some(*p);
    }
    let events = &tracker.events;
    (0..n)
        .map(|a| {
            let (end_index, end_distance) = match match_of[a] {
                Some((e, d)) => (Some(e), d),
                None => (None, f64::INFINITY),
            };
            let end_real = end_index
                .is_some_and(|e| end.solutions[e].real && end_distance <= END_MATCH_TOLERANCE);
            Branch {
                start: start.solutions[a].t,
                end: end_t[a].map(|p| p.map(|v| v * l)),
                end_index,
                end_distance,
                start_real: start_real[a],
                stayed_real: events.stayed_real[a],
                end_real,
                collision_s: events.collision_s[a],
                lost_s: tracker.lost[a],
            }
        })
        .collect()
}

/// For each branch (by index), its end solution and normalised distance: all pairs sorted by
/// distance, each branch and each end solution taken at most once.
fn match_ends(
    t: &[C3],
    ids: &[usize],
    end: &HiddenFk,
    l: f64,
    n: usize,
) -> Vec<Option<(usize, f64)>> {
    let targets: Vec<C3> = end.solutions.iter().map(|e| e.t.map(|v| v / l)).collect();
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(t.len() * targets.len());
    for (a, p) in t.iter().enumerate() {
        for (e, y) in targets.iter().enumerate() {
            pairs.push((dist(p, y) / size(y), a, e));
        }
    }
    pairs.sort_by(|p, q| p.0.total_cmp(&q.0));
    let mut match_of: Vec<Option<(usize, f64)>> = vec![None; n];
    let mut used = vec![false; targets.len()];
    for (d, a, e) in pairs {
        if match_of[ids[a]].is_none() && !used[e] {
            match_of[ids[a]] = Some((e, d));
            used[e] = true;
        }
    }
    match_of
}
