//! Tests of the whole solve.

use super::*;
use nalgebra::Vector3;

/// Dietmaier's platform with 40 real assembly modes (Dietmaier 1998).
pub(crate) fn dietmaier() -> (GsPlatform, [f64; 6]) {
    let base = [
        [0.0, 0.0, 0.0],
        [1.107915, 0.0, 0.0],
        [0.549094, 0.756063, 0.0],
        [0.735077, -0.223935, 0.525991],
        [0.514188, -0.526063, -0.368418],
        [0.590473, 0.094733, -0.205018],
    ];
    let platform = [
        [0.0, 0.0, 0.0],
        [0.542805, 0.0, 0.0],
        [0.956919, -0.528915, 0.0],
        [0.665885, -0.353482, 1.402538],
        [0.478359, 1.158742, 0.107672],
        [-0.137087, -0.235121, 0.353913],
    ];
    let lengths = [1.0, 0.645275, 1.086284, 1.503439, 1.281933, 0.771071];
    let p = GsPlatform::new(base.map(Vector3::from), platform.map(Vector3::from)).unwrap();
    (p, lengths)
}

#[test]
fn dietmaier_has_40_real_certified_solutions() {
    let (p, l) = dietmaier();
    let t = std::time::Instant::now();
    let fk = solve(&p, &l, &GsOptions::certified()).unwrap();
    eprintln!("dietmaier: {:?}, attempts {}, failed {}", t.elapsed(), fk.attempts, fk.failed_paths);
    assert_eq!(fk.solutions.len(), 40);
    assert_eq!(fk.n_real(), 40);
    assert_eq!(fk.complete, Some(true));
    for s in &fk.solutions {
        assert_eq!(s.certified, Some(true));
        let pose = s.pose.unwrap();
        let q = p.lengths(&pose);
        for n in 0..6 {
            assert!((q[n] - l[n]).abs() < 1e-10, "{q:?}");
        }
    }
}
