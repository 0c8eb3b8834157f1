//! Certified hidden forward model: solve + 8 Krawczyk certificates + completeness.

use criterion::{Criterion, criterion_group, criterion_main};
use legsight_solver::{LegTriple, Pose, Robot, hidden, kinematics};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let robot = Robot::deltalab();
    let cases = [
        ([1, 2, 4], Pose::from_position(-0.1, 0.1, 0.3)),
        (
            [1, 3, 5],
            Pose::try_from_parts([0.03, -0.04, 0.38], [0.99, 0.05, -0.08, 0.1]).unwrap(),
        ),
    ];
    for (legs, pose) in cases {
        let legs = LegTriple::from_one_based(legs).unwrap();
        let u = kinematics::inverse(&robot, &pose).unwrap().directions;
        let dirs = legs.0.map(|i| u[i]);
        let fk = hidden::solve(&robot, legs, &dirs).unwrap();
        assert!(hidden::certify(&fk).complete);
        let name = legs.one_based().map(|n| n.to_string()).join("");
        c.bench_function(&format!("certified_fk_deltalab_{name}"), |b| {
            b.iter(|| {
                let fk = hidden::solve(black_box(&robot), legs, black_box(&dirs)).unwrap();
                let cert = hidden::certify(&fk);
                assert!(cert.complete);
                cert
            })
        });
        c.bench_function(&format!("certify_only_deltalab_{name}"), |b| {
            b.iter(|| hidden::certify(black_box(&fk)))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
