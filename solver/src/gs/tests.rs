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
    eprintln!(
        "dietmaier: {:?}, attempts {}, failed {}",
        t.elapsed(),
        fk.attempts,
        fk.failed_paths
    );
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

/// A random general platform (base points in a disc of radius 0.3 with |z| <= 0.03, platform
/// points in a disc of radius 0.2, |z| <= 0.02) and a random pose above it.
pub(crate) fn random_instance(rng: &mut rng::SplitMix) -> (GsPlatform, Pose) {
    loop {
        let mut pt = |r: f64, h: f64| {
            let rho = r * rng.uniform().sqrt();
            let t = std::f64::consts::TAU * rng.uniform();
            Vector3::new(rho * t.cos(), rho * t.sin(), h * (rng.uniform() - 0.5))
        };
        let base: [Vector3<f64>; 6] = core::array::from_fn(|_| pt(0.3, 0.06));
        let plat: [Vector3<f64>; 6] = core::array::from_fn(|_| pt(0.2, 0.04));
        let Ok(p) = GsPlatform::new(base, plat) else {
            continue;
        };
        let axis = Vector3::new(
            rng.uniform() - 0.5,
            rng.uniform() - 0.5,
            rng.uniform() - 0.5,
        );
        let q = nalgebra::UnitQuaternion::from_scaled_axis(axis * rng.uniform());
        let pos = Vector3::new(
            0.2 * rng.uniform() - 0.1,
            0.2 * rng.uniform() - 0.1,
            0.2 + 0.3 * rng.uniform(),
        );
        return (p, Pose::new(pos, q));
    }
}

#[test]
#[ignore]
fn profile_scratch() {
    use crate::gs::homotopy::Homotopy;
    use crate::gs::track::track;
    let (p, l) = if std::env::var("GS_RANDOM").is_ok() {
        let (p, pose) = random_instance(&mut rng::SplitMix(3));
        let l = p.lengths(&pose);
        (p, l)
    } else {
        dietmaier()
    };
    let problem = Problem::new(&p, &l);
    let data = start::data();
    if std::env::var("GS_TRACE").is_ok() {
        let hom = Homotopy::new(
            &data.params,
            &problem.params,
            C::new(0.8f64.cos(), -0.8f64.sin()),
        );
        let o = TrackOptions {
            predictor_target: 1e-3,
            max_step: 0.5,
            corrector_tolerance: 1e-8,
            ..TrackOptions::default()
        };
        {
            let x = data.solutions[3];
            for sv in [0.99, 0.999999, 1.0] {
                let r = hom.residual(&x, sv, &[C::new(1.0, 0.0); 4]);
                eprintln!("s {sv}: {:?}", r.map(|z| (z.re * 1e6).round() / 1e6));
            }
        }
        for k in [3, 17] {
            let e = track(&hom, &data.solutions[k], &o);
            eprintln!("{:?} {}", e.failure, e.steps);
        }
        return;
    }
    for th in [-1.5f64, -0.8, 0.0, 0.8, 1.5] {
        let hom = Homotopy::new(&data.params, &problem.params, C::new(th.cos(), th.sin()));
        for (pt, ms, ct, ci) in [
            (1e-5, 0.2, 1e-9, 3),
            (1e-4, 0.5, 1e-8, 3),
            (1e-3, 0.5, 1e-8, 3),
            (1e-3, 0.5, 1e-8, 2),
        ] {
            let o = TrackOptions {
                predictor_target: pt,
                max_step: ms,
                corrector_tolerance: ct,
                corrector_iterations: ci,
                ..TrackOptions::default()
            };
            let mut st = vec![];
            let mut fails = 0;
            let mut es = vec![];
            let t = std::time::Instant::now();
            for x in &data.solutions {
                let e = track(&hom, x, &o);
                st.push(e.steps);
                if e.failure.is_some() {
                    fails += 1;
                }
                es.push(
                    study::to_chart(
                        &e.x,
                        &[
                            C::new(1.0, 0.0),
                            C::new(0.0, 0.0),
                            C::new(0.0, 0.0),
                            C::new(0.0, 0.0),
                        ],
                    )
                    .unwrap(),
                );
            }
            let el = t.elapsed();
            let mut dup = 0;
            for i in 0..es.len() {
                for j in 0..i {
                    if crate::gs::track::distance(&es[i], &es[j]) < 1e-6 {
                        dup += 1;
                    }
                }
            }
            st.sort();
            eprintln!(
                "th {th} pt {pt} ms {ms} ct {ct} ci {ci}: {el:?} total {} median {} max {} fails {fails} dups {dup}",
                st.iter().sum::<usize>(),
                st[20],
                st[39]
            );
        }
    }
    let t = std::time::Instant::now();
    let fk = solve(&p, &l, &GsOptions::default()).unwrap();
    eprintln!(
        "uncertified solve {:?} n {}",
        t.elapsed(),
        fk.solutions.len()
    );
    let t = std::time::Instant::now();
    let fk = solve(&p, &l, &GsOptions::certified()).unwrap();
    eprintln!("certified solve {:?} n {}", t.elapsed(), fk.solutions.len());
}

#[test]
#[ignore]
fn start_selection_scratch() {
    use crate::gs::homotopy::Homotopy;
    use crate::gs::track::track;
    let mut targets = vec![];
    let mut rng = rng::SplitMix(99);
    for _ in 0..6 {
        let (p, pose) = random_instance(&mut rng);
        targets.push(Problem::new(&p, &p.lengths(&pose)).params);
    }
    let (p, l) = dietmaier();
    targets.push(Problem::new(&p, &l).params);
    let kind = std::env::var("GS_START").unwrap_or_default();
    let d = if kind == "real" {
        let (p, pose) = random_instance(&mut rng::SplitMix(12345));
        let pr = Problem::new(&p, &p.lengths(&pose));
        let x0 = pr.study_of(&pose);
        monodromy::generate_from(7, pr.params, x0, 80, 1).unwrap()
    } else if kind == "cplx" {
        let (p, pose) = random_instance(&mut rng::SplitMix(12345));
        let mut pr = Problem::new(&p, &p.lengths(&pose));
        let x0 = pr.study_of(&pose);
        let mut r = rng::SplitMix(77);
        for leg in pr.params.iter_mut() {
            for v in leg.a.iter_mut().chain(leg.b.iter_mut()) {
                *v += r.complex_gaussian() * 0.2;
            }
            let (e, g) = study::split(&x0);
            let q = study::LegQuadric::new(&leg.a, &leg.b, study::ZERO, study::ZERO);
            leg.c = -q.value(&e, &g) / quat::dot4(&e, &e);
        }
        monodromy::generate_from(7, pr.params, x0, 80, 1).unwrap()
    } else {
        start::data()
    };
    for (pt, mg, sh, ct) in [(1e-3, 2.0, 0.5, 1e-6)] {
        {
            let mut per = vec![];
            let mut fails = 0;
            for q in &targets {
                let th: f64 = std::env::var("GS_THETA")
                    .ok()
                    .and_then(|v| v.parse().ok())
                    .unwrap_or(0.0);
                let hom = Homotopy::new(&d.params, q, C::new(th.cos(), th.sin()));
                let o = TrackOptions {
                    predictor_target: pt,
                    max_step: 0.5,
                    corrector_tolerance: ct,
                    max_growth: mg,
                    shrink: sh,
                    ..TrackOptions::default()
                };
                let mut st = 0;
                let mut es = vec![];
                let mut steps = 0;
                let mut rej = 0;
                for x in &d.solutions {
                    let e = track(&hom, x, &o);
                    st += e.evals;
                    steps += e.steps;
                    rej += e.rejected;
                    if e.failure.is_some() {
                        fails += 1;
                    }
                    es.push(
                        study::to_chart(
                            &e.x,
                            &[
                                C::new(1.0, 0.0),
                                C::new(0.0, 0.0),
                                C::new(0.0, 0.0),
                                C::new(0.0, 0.0),
                            ],
                        )
                        .unwrap(),
                    );
                }
                for i in 0..es.len() {
                    for j in 0..i {
                        if crate::gs::track::distance(&es[i], &es[j]) < 1e-6 {
                            fails += 100;
                        }
                    }
                }
                per.push((st, steps, rej));
            }
            eprintln!(
                "pt {pt} mg {mg} sh {sh} ct {ct}: evals {per:?} total {} fails {fails}",
                per.iter().map(|p| p.0).sum::<usize>()
            );
        }
    }
}

#[test]
#[ignore]
fn micro_scratch() {
    use crate::gs::homotopy::Homotopy;
    let (p, l) = dietmaier();
    let problem = Problem::new(&p, &l);
    let d = start::data();
    let hom = Homotopy::new(&d.params, &problem.params, C::new(1.0, 0.0));
    let x = d.solutions[0];
    let ch = [C::new(1.0, 0.0); 4];
    let n = 200_000;
    if let Ok(w) = std::env::var("GS_MICRO") {
        let v = hom.eval(&x, 0.5, &ch);
        let lu = lu::Lu::factor(&v.hx).unwrap();
        for i in 0..1_000_000 {
            match w.as_str() {
                "eval" => {
                    std::hint::black_box(hom.eval(
                        std::hint::black_box(&x),
                        0.3 + 1e-9 * i as f64,
                        &ch,
                    ));
                }
                "res" => {
                    std::hint::black_box(hom.residual(
                        std::hint::black_box(&x),
                        0.3 + 1e-9 * i as f64,
                        &ch,
                    ));
                }
                "lu" => {
                    std::hint::black_box(lu::Lu::factor(std::hint::black_box(&v.hx)));
                }
                _ => {
                    std::hint::black_box(lu.solve(std::hint::black_box(&v.h)));
                }
            }
        }
        return;
    }
    for _ in 0..3 {
        let t = std::time::Instant::now();
        for i in 0..n {
            std::hint::black_box(hom.eval(std::hint::black_box(&x), 0.3 + 1e-9 * i as f64, &ch));
        }
        let te = t.elapsed() / n;
        let v = hom.eval(&x, 0.5, &ch);
        let t = std::time::Instant::now();
        for _ in 0..n {
            std::hint::black_box(lu::Lu::factor(std::hint::black_box(&v.hx)));
        }
        let tl = t.elapsed() / n;
        let lu = lu::Lu::factor(&v.hx).unwrap();
        let t = std::time::Instant::now();
        for _ in 0..n {
            std::hint::black_box(lu.solve(std::hint::black_box(&v.h)));
        }
        eprintln!("eval {te:?} lu {tl:?} solve {:?}", t.elapsed() / n);
    }
    eprintln!("{}", std::fs::read_to_string("/proc/loadavg").unwrap());
}

#[test]
#[ignore]
fn timing_scratch() {
    let n: usize = std::env::var("GS_N")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20);
    let certify = std::env::var("GS_CERT").is_ok();
    let mut rng = rng::SplitMix(99);
    let inst: Vec<_> = (0..5).map(|_| random_instance(&mut rng)).collect();
    let o = if certify {
        GsOptions::certified()
    } else {
        GsOptions::default()
    };
    let mut found = 0;
    let t = std::time::Instant::now();
    for i in 0..n {
        let (p, pose) = &inst[i % 5];
        let fk = solve_at_pose(p, pose, &o).unwrap();
        found += fk.solutions.len();
    }
    eprintln!(
        "{n} solves: {:?} per solve, found {found}",
        t.elapsed() / n as u32
    );
}
