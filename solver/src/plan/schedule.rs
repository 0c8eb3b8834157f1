//! The schedule: which set on which interval between samples, by dynamic programming.
//!
//! Interval `i` joins samples `i` and `i + 1`. Set `j` is *usable* on interval `i` when it is
//! safe at both samples and its actual branch is verified free of meetings between them. A
//! schedule assigns a usable set to every interval; a switch from `k` to `j` at sample `i`
//! is allowed when both are safe there (which holds when `k` is usable on interval `i - 1` and
//! `j` on interval `i`). The cost is lexicographic: the number of switches, then the worst
//! maximal position error over the samples each set is used at. Both parts combine
//! monotonically (a sum and a maximum), so keeping the best cost per (interval, set) is
//! optimal (the principle of optimality holds for the lexicographic pair).

/// The best cost of a schedule so far.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cost {
    switches: usize,
    worst: f64,
}

impl Cost {
    fn better_than(&self, other: &Cost) -> bool {
        self.switches < other.switches
            || (self.switches == other.switches && self.worst < other.worst)
    }
}

/// The fewest switches of any schedule and, per set and interval, whether the set is used
/// there by some schedule with that few switches (`[set][interval]`); or the first interval
/// no set can use.
///
/// With `f[i][j]` the fewest switches of a schedule of intervals `0..=i` that uses `j` on `i`,
/// and `g[i][j]` the same for intervals `i..`, both by the recurrence
/// `f[i][j] = min(f[i-1][j], min_k f[i-1][k] + 1)` on usable `(i, j)`, the pair is used by a
/// schedule of `S = min_j f[last][j]` switches exactly when `f[i][j] + g[i][j] = S`.
pub(crate) fn fewest_switches(usable: &[Vec<bool>]) -> Result<(usize, Vec<Vec<bool>>), usize> {
    let n_sets = usable.len();
    let n = usable.first().map_or(0, |u| u.len());
    let sweep = |order: &mut dyn Iterator<Item = usize>| -> Result<Vec<Vec<usize>>, usize> {
        let mut out = vec![vec![usize::MAX; n_sets]; n];
        let mut prev: Option<usize> = None;
        for i in order {
            let best_prev = prev.map(|p| out[p].iter().copied().min().unwrap_or(usize::MAX));
            for j in (0..n_sets).filter(|&j| usable[j][i]) {
                out[i][j] = match (prev, best_prev) {
                    (Some(p), Some(b)) => out[p][j].min(b.saturating_add(1)),
                    _ => 0,
                };
            }
            if out[i].iter().all(|&c| c == usize::MAX) {
                return Err(i);
            }
            prev = Some(i);
        }
        Ok(out)
    };
    let f = sweep(&mut (0..n))?;
    let g = sweep(&mut (0..n).rev()).expect("every interval has a usable set");
    let fewest = f.last().and_then(|r| r.iter().copied().min()).unwrap_or(0);
    let used = (0..n_sets)
        .map(|j| {
            (0..n)
                .map(|i| usable[j][i] && f[i][j].saturating_add(g[i][j]) == fewest)
                .collect()
        })
        .collect();
    Ok((fewest, used))
}

/// The optimal assignment of a set to every interval, or the first interval no set can use.
pub(crate) fn schedule(usable: &[Vec<bool>], error: &[Vec<f64>]) -> Result<Vec<usize>, usize> {
    let n_sets = usable.len();
    let n_intervals = usable.first().map_or(0, |u| u.len());
    let mut best: Vec<Option<Cost>> = (0..n_sets)
        .map(|j| {
            usable[j].first().copied().unwrap_or(false).then(|| Cost {
                switches: 0,
                worst: error[j][0].max(error[j][1]),
            })
        })
        .collect();
    if best.iter().all(Option::is_none) {
        return Err(0);
    }
    // from[i][j]: the set used on interval i - 1 by the best schedule using j on interval i.
    let mut from = vec![vec![usize::MAX; n_sets]; n_intervals];
    for i in 1..n_intervals {
        let mut next: Vec<Option<Cost>> = vec![None; n_sets];
        for j in (0..n_sets).filter(|&j| usable[j][i]) {
            let e = error[j][i + 1];
            for (k, c) in best.iter().enumerate() {
                let Some(c) = *c else { continue };
                let cand = if k == j {
                    Cost {
                        switches: c.switches,
                        worst: c.worst.max(e),
                    }
                } else {
                    Cost {
                        switches: c.switches + 1,
                        worst: c.worst.max(e).max(error[j][i]),
                    }
                };
                // Ties keep staying (k == j is tried among the others in order; a strict
                // improvement is needed to replace it).
                let replace = match next[j] {
                    None => true,
                    Some(cur) => cand.better_than(&cur) || (k == j && cand == cur),
                };
                if replace {
                    next[j] = Some(cand);
                    from[i][j] = k;
                }
            }
        }
        if next.iter().all(Option::is_none) {
            return Err(i);
        }
        best = next;
    }
    // Backtrack from the best last set.
    let mut j = (0..n_sets)
        .filter(|&j| best[j].is_some())
        .min_by(|&a, &b| {
            let (ca, cb) = (best[a].unwrap(), best[b].unwrap());
            if ca.better_than(&cb) {
                std::cmp::Ordering::Less
            } else if cb.better_than(&ca) {
                std::cmp::Ordering::Greater
            } else {
                std::cmp::Ordering::Equal
            }
        })
        .expect("a set survives");
    let mut out = vec![0; n_intervals];
    for i in (0..n_intervals).rev() {
        out[i] = j;
        if i > 0 {
            j = from[i][j];
        }
    }
    Ok(out)
}

/// The worst error of a schedule.
pub(crate) fn worst_error(assignment: &[usize], error: &[Vec<f64>]) -> f64 {
    assignment
        .iter()
        .enumerate()
        .map(|(i, &j)| error[j][i].max(error[j][i + 1]))
        .fold(0.0, f64::max)
}

/// Moves every switch, within the stretch where both sets are usable, to the sample with the
/// largest safety margin of the two sets, without raising the worst error above `bound`
/// (the number of switches and the worst error stay optimal).
pub(crate) fn centre_switches(
    assignment: &mut [usize],
    usable: &[Vec<bool>],
    error: &[Vec<f64>],
    margin: &[Vec<f64>],
    bound: f64,
) {
    let n = assignment.len();
    let mut i = 1;
    while i < n {
        if assignment[i] == assignment[i - 1] {
            i += 1;
            continue;
        }
        let (k, j) = (assignment[i - 1], assignment[i]);
        // Segment of k starts at a, segment of j ends at b (intervals).
        let a = (0..i)
            .rev()
            .take_while(|&m| assignment[m] == k)
            .last()
            .unwrap_or(i - 1);
        let b = (i..n)
            .take_while(|&m| assignment[m] == j)
            .last()
            .unwrap_or(i);
        // Candidate switch samples c in (a, b]: k on intervals a..c, j on c..=b.
        let ok_k = |m: usize| usable[k][m] && error[k][m].max(error[k][m + 1]) <= bound;
        let ok_j = |m: usize| usable[j][m] && error[j][m].max(error[j][m + 1]) <= bound;
        let mut best = (i, margin[k][i].min(margin[j][i]));
        // Move earlier: j must be usable on the intervals it takes over.
        let mut c = i;
        while c > a + 1 && ok_j(c - 1) {
            c -= 1;
            let m = margin[k][c].min(margin[j][c]);
            if m > best.1 {
                best = (c, m);
            }
        }
        let mut c = i;
        while c < b && ok_k(c) {
            c += 1;
            let m = margin[k][c].min(margin[j][c]);
            if m > best.1 {
                best = (c, m);
            }
        }
        let c = best.0;
        assignment[a..c].fill(k);
        assignment[c..=b].fill(j);
        i = b + 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fewest_switches_then_the_smallest_worst_error() {
        // Set 0 usable on intervals 0..3, set 1 on 2..6, set 2 everywhere but worse.
        let usable = vec![
            vec![true, true, true, false, false, false],
            vec![false, false, true, true, true, true],
            vec![true; 6],
        ];
        let error = vec![vec![1.0; 7], vec![1.0; 7], vec![5.0; 7]];
        // Set 2 alone has no switch: fewest switches win over accuracy.
        assert_eq!(schedule(&usable, &error).unwrap(), vec![2; 6]);
        // Without set 2, one switch from 0 to 1 at sample 2 or 3.
        let two = &usable[..2];
        let a = schedule(two, &error[..2]).unwrap();
        assert_eq!(a[0], 0);
        assert_eq!(a[5], 1);
        assert_eq!(a.windows(2).filter(|w| w[0] != w[1]).count(), 1);
        // A gap no set covers: the first uncovered interval.
        let gap = vec![vec![true, false, true], vec![true, false, false]];
        assert_eq!(schedule(&gap, &[vec![1.0; 4], vec![1.0; 4]]), Err(1));
    }

    #[test]
    fn the_sets_of_the_fewest_switch_schedules() {
        // Set 0 on intervals 0..3, set 1 on 2..6, set 2 on 0..2 only: one switch, from 0 or
        // 2 to 1; set 2 cannot be used after interval 1, set 0 not after 3.
        let usable = vec![
            vec![true, true, true, true, false, false],
            vec![false, false, true, true, true, true],
            vec![true, true, false, false, false, false],
        ];
        let (fewest, used) = fewest_switches(&usable).unwrap();
        assert_eq!(fewest, 1);
        assert_eq!(used[0], [true, true, true, true, false, false]);
        assert_eq!(used[1], [false, false, true, true, true, true]);
        // Set 2 then 1 needs a switch at sample 2 from 2 to 1: fine (one switch).
        assert_eq!(used[2], [true, true, false, false, false, false]);
        // A set usable on one interval in the middle only needs two switches: not used.
        let mut more = usable.clone();
        more.push(vec![false, false, false, true, false, false]);
        let (fewest, used) = fewest_switches(&more).unwrap();
        assert_eq!(fewest, 1);
        assert_eq!(used[3], [false; 6]);
        // Every set everywhere: no switch, every pair used.
        let (fewest, used) = fewest_switches(&[vec![true; 3], vec![true; 3]]).unwrap();
        assert_eq!((fewest, used), (0, vec![vec![true; 3]; 2]));
        // A gap: the first interval without a set.
        let gap = vec![vec![true, false, true], vec![true, false, false]];
        assert_eq!(fewest_switches(&gap), Err(1));
    }

    #[test]
    fn ties_in_switches_go_to_the_better_accuracy() {
        let usable = vec![vec![true; 4], vec![true; 4]];
        let error = vec![vec![2.0, 2.0, 3.0, 2.0, 2.0], vec![1.0; 5]];
        assert_eq!(schedule(&usable, &error).unwrap(), vec![1; 4]);
    }

    #[test]
    fn switches_move_to_the_largest_margin() {
        let usable = vec![
            vec![true, true, true, true, false],
            vec![false, true, true, true, true],
        ];
        let error = vec![vec![1.0; 6], vec![1.0; 6]];
        let mut a = schedule(&usable, &error).unwrap();
        let margin = vec![
            vec![2.0, 2.0, 2.0, 9.0, 2.0, 2.0],
            vec![2.0, 2.0, 5.0, 9.0, 5.0, 2.0],
        ];
        centre_switches(&mut a, &usable, &error, &margin, 1.0);
        assert_eq!(a, vec![0, 0, 0, 1, 1]);
    }
}
