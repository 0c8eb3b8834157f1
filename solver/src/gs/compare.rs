//! The paper's comparison: at one pose, the GS platform's real assembly modes beside the real
//! assembly modes of the hidden robot of every leg triple.
//!
//! A hidden robot (three observed leg directions, [`crate::hidden`]) keeps the three observed
//! lines but not the leg lengths; its real assembly modes that are not GS modes have leg lengths
//! that differ from the ones the robot has at the pose, so the encoders would tell them apart.
//! A hidden mode is a GS mode exactly when its six leg lengths equal those at the pose
//! ([`LENGTH_MATCH`], relative to the robot size); it is then one of the GS platform's real
//! solutions ([`HiddenMode::gs_mode`]).

use super::{GsFk, GsOptions, GsPlatform, GsResult, solve};
use crate::hidden;
use crate::legs::{LegSet, LegTriple};
use crate::pose::Pose;
use crate::robot::Robot;

/// Largest leg-length difference, relative to the robot size, for a hidden mode to count as a
/// GS mode.
pub const LENGTH_MATCH: f64 = 1e-8;

/// One real assembly mode of a hidden robot at the pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HiddenMode {
    /// The mode's pose.
    pub pose: Pose,
    /// The six leg lengths the real robot would have at this pose (m).
    pub lengths: [f64; 6],
    /// `max_n |q_n(mode) - q_n(pose)|` (m): zero for a GS mode.
    pub max_length_difference: f64,
    /// The leg lengths match those at the pose: the mode is also a GS mode.
    pub is_gs_mode: bool,
    /// Index of the matching real solution in [`Comparison::gs`] (when it is a GS mode).
    pub gs_mode: Option<usize>,
    /// The mode is the pose the comparison was made at.
    pub is_given_pose: bool,
    /// Physical for the hidden robot (positive line parameters, within the leg range).
    pub physical: bool,
}

/// The real hidden modes of one leg triple.
#[derive(Debug, Clone, PartialEq)]
pub struct TripleComparison {
    /// The observed legs.
    pub legs: LegTriple,
    /// Its real assembly modes.
    pub modes: Vec<HiddenMode>,
}

impl TripleComparison {
    /// Number of real hidden modes that are not GS modes (the encoders tell them apart).
    pub fn not_gs_modes(&self) -> usize {
        self.modes.iter().filter(|m| !m.is_gs_mode).count()
    }
}

/// The comparison at one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The pose.
    pub pose: Pose,
    /// The leg lengths at the pose (m).
    pub lengths: [f64; 6],
    /// The GS platform's forward geometry for those lengths.
    pub gs: GsFk,
    /// The 20 leg triples' hidden robots.
    pub triples: Vec<TripleComparison>,
}

/// The GS platform's assembly modes at `pose` beside the hidden robots' of all 20 triples (see
/// the [module docs](self)).
///
/// # Errors
/// A pose at which inverse geometry fails (a leg of zero length) or a hidden solve error.
pub fn compare_at_pose(robot: &Robot, pose: &Pose, options: &GsOptions) -> GsResult<Comparison> {
    let platform = GsPlatform::from_robot(robot);
    let lengths = platform.lengths(pose);
    let gs = solve(&platform, &lengths, options)?;
    let l = platform.scale();
    let mut triples = Vec::new();
    for set in LegSet::all_of_size(3)? {
        let Some(legs) = set.as_triple() else {
            continue;
        };
        let fk = hidden::solve_at_pose(robot, legs, pose)?;
        let modes = fk
            .solutions
            .iter()
            .filter_map(|s| s.pose.map(|p| (p, s.physical)))
            .map(|(p, physical)| {
                let q = platform.lengths(&p);
                let diff = (0..6)
                    .map(|n| (q[n] - lengths[n]).abs())
                    .fold(0.0, f64::max);
                let is_gs_mode = diff <= LENGTH_MATCH * l;
                let gs_mode = if is_gs_mode {
                    gs.nearest_to(&p, l)
                        .filter(|(_, d)| *d <= 1e-6 * l)
                        .map(|(i, _)| i)
                } else {
                    None
                };
                HiddenMode {
                    pose: p,
                    lengths: q,
                    max_length_difference: diff,
                    is_gs_mode,
                    gs_mode,
                    is_given_pose: p.distance_to(pose) + l * p.angle_to(pose) <= 1e-6 * l,
                    physical,
                }
            })
            .collect();
        triples.push(TripleComparison { legs, modes });
    }
    Ok(Comparison {
        pose: *pose,
        lengths,
        gs,
        triples,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Section V of the paper: at the desired pose the hidden robot of legs {1,2,4} has a
    /// second real assembly mode (x = -0.066, y = 0.090, z = 0.239) that is not a GS mode.
    #[test]
    fn section_v_second_mode_is_not_a_gs_mode() {
        let robot = Robot::deltalab();
        let pose = Pose::from_position(-0.1, 0.1, 0.3);
        let c = compare_at_pose(&robot, &pose, &GsOptions::default()).unwrap();
        assert_eq!(c.triples.len(), 20);
        for t in &c.triples {
            // The pose itself is a mode of every hidden robot, and a GS mode.
            let given: Vec<_> = t.modes.iter().filter(|m| m.is_given_pose).collect();
            assert_eq!(given.len(), 1, "legs {}", t.legs);
            assert!(given[0].is_gs_mode && given[0].gs_mode.is_some());
            for m in &t.modes {
                assert_eq!(m.is_gs_mode, m.max_length_difference <= LENGTH_MATCH * 0.27);
            }
        }
        let t124 = c
            .triples
            .iter()
            .find(|t| t.legs.one_based() == [1, 2, 4])
            .unwrap();
        let second = t124
            .modes
            .iter()
            .find(|m| !m.is_given_pose)
            .expect("a second real mode");
        let p = second.pose.position;
        assert!(
            (p.x + 0.066).abs() < 1e-3 && (p.y - 0.090).abs() < 1e-3 && (p.z - 0.239).abs() < 1e-3
        );
        assert!(!second.is_gs_mode);
        assert!(second.max_length_difference > 0.1);
        assert_eq!(t124.not_gs_modes(), 1);
    }
}
