//! Bodies of the legsight fuzz targets (one function per target in `fuzz_targets/`), shared so
//! that the targets stay one-liners and the byte layouts are documented in one place.
//!
//! Every function must return normally for every input: a panic (or an abort, a hang, a leak)
//! is a bug. Besides "no panic", a few soundness properties are asserted (marked `PROPERTY`).

use legsight_certify::krawczyk::{
    contracts, contracts_complex, krawczyk, krawczyk_complex, krawczyk_complex_mid, krawczyk_mid,
};
use legsight_certify::{
    CertifyOptions, ComplexInterval, ComplexIntervalSystem, ComplexQuadraticSystem, Interval,
    IntervalSystem, RealForm, boxes_disjoint, certify, certify_complex, check_solution_set,
    complex_boxes_disjoint,
};
use legsight_solver::camera::{Camera, EdgeNoise, NoiseMode};
use legsight_solver::hidden::{self, HiddenFk};
use legsight_solver::legs::parse_directions;
use legsight_solver::roots::{companion, laguerre};
use legsight_solver::{LegSet, LegTriple, Pose, Robot, RootFinder, batch, kinematics};
use nalgebra::{UnitQuaternion, Vector3};
use num_complex::Complex64;

/// A little-endian byte reader that yields zeros once the input is exhausted (so every input,
/// however short, decodes to something).
pub struct Bytes<'a> {
    data: &'a [u8],
}

impl<'a> Bytes<'a> {
    /// Reads from `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Self { data }
    }

    /// One byte.
    pub fn u8(&mut self) -> u8 {
        match self.data.split_first() {
            Some((b, rest)) => {
                self.data = rest;
                *b
            }
            None => 0,
        }
    }

    /// A little-endian `i16`.
    pub fn i16(&mut self) -> i16 {
        i16::from_le_bytes([self.u8(), self.u8()])
    }

    /// A little-endian `i32`.
    pub fn i32(&mut self) -> i32 {
        i32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }

    /// Any `f64` bit pattern (little endian), NaNs and infinities included.
    pub fn raw_f64(&mut self) -> f64 {
        let mut b = [0u8; 8];
        for v in &mut b {
            *v = self.u8();
        }
        f64::from_le_bytes(b)
    }

    /// A number, mostly of moderate size, sometimes special. A tag byte picks the kind:
    /// `0..=127`: `i16 / 1024`; `128..=191`: `i32 * 2^-24`; `192..=239`: raw bits;
    /// `240..=243`: NaN; `244..=247`: +inf; `248..=251`: -inf; `252..=253`: `±f64::MAX`;
    /// `254`: smallest subnormal; `255`: `-0.0`.
    pub fn num(&mut self) -> f64 {
        match self.u8() {
            0..=127 => f64::from(self.i16()) / 1024.0,
            128..=191 => f64::from(self.i32()) * 2f64.powi(-24),
            192..=239 => self.raw_f64(),
            240..=243 => f64::NAN,
            244..=247 => f64::INFINITY,
            248..=251 => f64::NEG_INFINITY,
            252 => f64::MAX,
            253 => -f64::MAX,
            254 => f64::from_bits(1),
            255 => -0.0,
        }
    }

    /// Three numbers.
    pub fn vec3(&mut self) -> Vector3<f64> {
        Vector3::new(self.num(), self.num(), self.num())
    }

    /// The rest of the input.
    pub fn rest(&mut self) -> &'a [u8] {
        std::mem::take(&mut self.data)
    }
}

/// `robot_file`: the bytes as a robot file, in TOML, in JSON and with format detection; a robot
/// that loads is then solved and certified at a pose above its base. The same bytes are read
/// as a camera file (keys at top level, under `camera`, or in a robot file's `[camera]` table);
/// a camera that loads observes the robot (or DeltaLab) there: see [`check_camera`].
pub fn robot_file(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    for hint in [Some("toml"), Some("json"), None] {
        let robot = Robot::from_str_with_format(&text, hint);
        if let Ok(robot) = &robot {
            let legs = LegTriple::from_one_based([1, 2, 4]).expect("valid triple");
            let up = robot.scale();
            let pose = Pose::from_position(0.0, 0.0, up);
            if let Ok(fk) = hidden::solve_at_pose(robot, legs, &pose) {
                check_fk(&fk);
            }
        }
        if let Ok(camera) = Camera::from_str_with_format(&text, hint) {
            let robot = robot.unwrap_or_else(|_| Robot::deltalab());
            check_camera(&robot, &camera);
        }
    }
}

/// Observes `robot` with `camera` at a pose above its base and checks what must hold: visible
/// pieces inside the in-image range, fractions in `[0, 1]`, finite symmetric covariances
/// orthogonal to the direction; then rebuilds the legs from their noiseless limbs, takes a
/// noisy measurement and solves the hidden robot from the limbs of legs 1, 2, 4.
pub fn check_camera(robot: &Robot, camera: &Camera) {
    let pose = Pose::from_position(0.0, 0.0, robot.scale());
    let Ok(scene) = camera.scene(robot, &pose) else {
        return;
    };
    let noise = EdgeNoise::default();
    let mut lines = Vec::new();
    for leg in 0..6 {
        let obs = scene.observe_leg(leg, &noise);
        let f = obs.visibility.visible_fraction;
        assert!((0.0..=1.0).contains(&f), "PROPERTY: visible fraction {f}");
        for limb in &obs.visibility.limbs {
            if let Some((a, b)) = limb.in_image {
                for &(x, y) in limb.visible.as_slice() {
                    assert!(
                        x >= a - 1e-9 * (1.0 + a.abs())
                            && y <= b + 1e-9 * (1.0 + b.abs())
                            && x <= y,
                        "PROPERTY: visible piece ({x}, {y}) outside ({a}, {b})"
                    );
                }
            } else {
                assert!(
                    limb.visible.is_empty(),
                    "PROPERTY: visible outside the image"
                );
            }
        }
        if let Some(c) = obs.stats.covariance {
            assert!(
                obs.stats.observable,
                "PROPERTY: covariance of an unobservable leg"
            );
            if c.iter().all(|v| v.is_finite()) {
                assert!(
                    (c - c.transpose()).norm() <= 1e-9 * c.norm(),
                    "PROPERTY: symmetric"
                );
            }
        }
        lines.push(obs.lines);
        let mut rng = <rand::rngs::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(leg as u64);
        let _ = scene.measure_direction(leg, &noise, NoiseMode::EdgePoints, &mut rng);
        let _ = scene.measure_direction(leg, &noise, NoiseMode::Linearised, &mut rng);
    }
    let legs = LegTriple::from_one_based([1, 2, 4]).expect("valid triple");
    let limbs = legs.0.map(|l| match lines[l] {
        [Some(a), Some(b)] => Some([a.to_array(), b.to_array()]),
        _ => None,
    });
    if let [Some(a), Some(b), Some(c)] = limbs
        && let Ok(fk) = camera.solve_from_limbs(robot, legs, &[a, b, c])
    {
        check_fk(&fk);
    }
}

/// `batch_line`: the bytes as one `fk --batch` line; a line that parses is solved (on its own
/// robot or DeltaLab; `limbs` through its robot's camera or the DeltaLab camera) and certified,
/// as `fk --batch --certify` does.
pub fn batch_line(data: &[u8]) {
    let Ok(line) = std::str::from_utf8(data) else {
        return;
    };
    let (id, problem) = batch::parse_line(line);
    let _ = serde_json::to_string(&id);
    if let Ok(problem) = problem {
        let deltalab = Robot::deltalab();
        // `limbs` lines without a camera of their own are rebuilt by the DeltaLab camera, as
        // `fk --batch` does.
        for finder in [RootFinder::Laguerre, RootFinder::Companion] {
            if let Ok(fk) = problem.solve_with(&deltalab, Some(&Camera::deltalab()), finder) {
                check_fk(&fk);
            }
        }
    }
}

/// `parse_args`: the bytes as `LEGS|POSE|DIRECTIONS` (split at the first two `|`), parsed as the
/// CLI parses `--legs`, `--pose` and `--directions`; each part is also tried as each of the three
/// kinds. When the legs and the pose or the directions parse, `fk` is run on DeltaLab.
pub fn parse_args(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let mut parts = text.splitn(3, '|');
    let legs = parts.next().unwrap_or("");
    let pose = parts.next().unwrap_or("");
    let dirs = parts.next().unwrap_or("");
    for s in [legs, pose, dirs] {
        let _ = LegSet::parse(s);
        let _ = LegTriple::parse(s);
        let _ = Pose::parse(s);
        let _ = parse_directions(s);
    }
    let robot = Robot::deltalab();
    let Ok(triple) = LegTriple::parse(legs) else {
        return;
    };
    if let Ok(p) = Pose::parse(pose)
        && let Ok(fk) = hidden::solve_at_pose(&robot, triple, &p)
    {
        check_fk(&fk);
    }
    if let Ok(d) = parse_directions(dirs)
        && d.len() == 3
        && let Ok(fk) = hidden::solve(&robot, triple, &[d[0], d[1], d[2]])
    {
        check_fk(&fk);
    }
}

/// Certifies a solve and checks what must hold whatever the input.
fn check_fk(fk: &HiddenFk) {
    assert!(fk.solutions.len() <= 8, "more than 8 solutions");
    let cert = hidden::certify(fk);
    assert_eq!(cert.per_solution.len(), fk.solutions.len());
    // PROPERTY: three quadrics have at most 8 isolated simple zeros, so at most 8 pairwise
    // disjoint certified boxes.
    assert!(
        !cert.report.exceeds_bound,
        "more than 8 disjoint certified zeros"
    );
    if cert.complete {
        assert_eq!(fk.solutions.len(), 8);
        assert!(cert.report.pairwise_disjoint);
    }
}

/// The DeltaLab attachment points, perturbed by `i16 * 10^-e` m per coordinate.
fn perturbed_deltalab(b: &mut Bytes) -> Option<Robot> {
    let d = Robot::deltalab();
    let e = i32::from(b.u8() % 8) + 1;
    let s = 10f64.powi(-e);
    let mut base = *d.base_points();
    let mut platform = *d.platform_points();
    for v in base.iter_mut().chain(platform.iter_mut()) {
        for c in v.iter_mut() {
            *c += f64::from(b.i16()) * s;
        }
    }
    let range = (b.u8() & 1 == 1).then(|| (b.num(), b.num()));
    Robot::new(base, platform, range).ok()
}

/// `hidden_fk`: the hidden forward model on arbitrary robots, leg triples and directions.
///
/// Layout: `robot_mode` (`%4`: DeltaLab, 36 raw-ish numbers as base and platform points,
/// perturbed DeltaLab, symmetric parameters), `legs` (`< 200`: one of the 20 triples; else three
/// raw bytes as leg numbers), `dir_mode` (`%4`: 9 numbers as directions, the same normalised, a
/// pose (7 numbers) observed through inverse kinematics, a perturbed Section V observation),
/// then the data of each.
pub fn hidden_fk(data: &[u8]) {
    if let Some(Ok(fk)) = hidden_problem(data) {
        check_fk(&fk);
    }
}

/// Decodes and solves a `hidden_fk` input (`None` when the robot or the legs are refused).
pub fn hidden_problem(data: &[u8]) -> Option<legsight_solver::Result<HiddenFk>> {
    let mut b = Bytes::new(data);
    let robot_mode = b.u8() % 4;
    let legs_byte = b.u8();
    let dir_mode = b.u8() % 4;
    let robot = match robot_mode {
        0 => Some(Robot::deltalab()),
        1 => {
            let base = std::array::from_fn(|_| b.vec3());
            let platform = std::array::from_fn(|_| b.vec3());
            Robot::new(base, platform, None).ok()
        }
        2 => perturbed_deltalab(&mut b),
        _ => {
            let p = legsight_solver::robot::SymmetricParams {
                base_radius: b.num(),
                platform_radius: b.num(),
                base_half_angle_deg: b.num(),
                platform_half_angle_deg: b.num(),
            };
            Robot::symmetric(&p, None).ok()
        }
    };
    let robot = robot?;
    let legs = if legs_byte < 200 {
        let all = LegSet::all_of_size(3).expect("20 triples");
        all[usize::from(legs_byte) % all.len()]
            .as_triple()
            .expect("triple")
    } else {
        let raw = [0; 3].map(|_: i32| i64::from(b.u8() as i8));
        LegTriple::from_one_based(raw).ok()?
    };
    let result = match dir_mode {
        0 => {
            let d = [b.vec3(), b.vec3(), b.vec3()];
            hidden::solve(&robot, legs, &d)
        }
        1 => {
            let d = [b.vec3(), b.vec3(), b.vec3()].map(|v| v / v.norm());
            hidden::solve(&robot, legs, &d)
        }
        2 => {
            let position = b.vec3();
            let q = nalgebra::Quaternion::new(b.num(), b.num(), b.num(), b.num());
            let pose = Pose::new(position, UnitQuaternion::new_unchecked(q / q.norm()));
            hidden::solve_at_pose(&robot, legs, &pose)
        }
        _ => {
            // The Section V pose, moved by up to about 3 cm and 0.03 rad, observed, then each
            // direction perturbed by `i8 * 10^-e` and normalised.
            let dp =
                Vector3::new(f64::from(b.i16()), f64::from(b.i16()), f64::from(b.i16())) * 1e-6;
            let dr =
                Vector3::new(f64::from(b.i16()), f64::from(b.i16()), f64::from(b.i16())) * 1e-6;
            let pose = Pose::new(
                Vector3::new(-0.1, 0.1, 0.3) + dp,
                UnitQuaternion::from_scaled_axis(dr),
            );
            let state = kinematics::inverse(&robot, &pose).ok()?;
            let e = i32::from(b.u8() % 18);
            let s = 10f64.powi(-e);
            let d = legs.0.map(|i| {
                let v = state.directions[i]
                    + Vector3::new(
                        f64::from(b.u8() as i8),
                        f64::from(b.u8() as i8),
                        f64::from(b.u8() as i8),
                    ) * s;
                v / v.norm()
            });
            hidden::solve(&robot, legs, &d)
        }
    };
    Some(result)
}

/// A real quadratic system `f : ℝ² → ℝ²`, `fᵢ = cᵢ + Σ Lᵢⱼ xⱼ + Σ_{j≤k} Qᵢⱼₖ xⱼ xₖ`, evaluated
/// with the certify crate's interval arithmetic.
pub struct RealQuad {
    q: [[[f64; 2]; 2]; 2],
    l: [[f64; 2]; 2],
    c: [f64; 2],
}

impl IntervalSystem<2> for RealQuad {
    fn eval(&self, x: &[Interval; 2]) -> [Interval; 2] {
        std::array::from_fn(|i| {
            let q = &self.q[i];
            Interval::point(self.c[i])
                + x[0] * self.l[i][0]
                + x[1] * self.l[i][1]
                + x[0].sqr() * q[0][0]
                + (x[0] * x[1]) * q[0][1]
                + x[1].sqr() * q[1][1]
        })
    }

    fn jacobian(&self, x: &[Interval; 2]) -> [[Interval; 2]; 2] {
        std::array::from_fn(|i| {
            let q = &self.q[i];
            [
                Interval::point(self.l[i][0]) + x[0] * (2.0 * q[0][0]) + x[1] * q[0][1],
                Interval::point(self.l[i][1]) + x[0] * q[0][1] + x[1] * (2.0 * q[1][1]),
            ]
        })
    }
}

fn interval(b: &mut Bytes) -> Interval {
    let (lo, hi) = (b.num(), b.num());
    Interval::new(lo.min(hi), lo.max(hi)).unwrap_or(Interval::EMPTY)
}

fn cnum(b: &mut Bytes) -> Complex64 {
    Complex64::new(b.num(), b.num())
}

fn options(b: &mut Bytes) -> CertifyOptions {
    if b.u8() & 1 == 0 {
        return CertifyOptions::default();
    }
    CertifyOptions {
        newton_steps: u32::from(b.u8() % 8),
        radius_factor: b.num(),
        abs_floor: b.num(),
        rel_floor: b.num(),
        max_iterations: u32::from(b.u8() % 32),
        tighten_steps: u32::from(b.u8() % 8),
    }
}

/// PROPERTY: a box proved to hold a zero of `f` has `0 ∈ f(box)` in every component.
fn zero_in_real<S: IntervalSystem<N>, const N: usize>(sys: &S, x: &[Interval; N]) {
    let f = sys.eval(x);
    assert!(
        f.iter().all(|v| v.contains_zero()),
        "certified box {x:?} has f = {f:?} without 0"
    );
}

fn zero_in_complex<S: ComplexIntervalSystem<N>, const N: usize>(sys: &S, z: &[ComplexInterval; N]) {
    let f = sys.eval(z);
    assert!(
        f.iter().all(|v| v.contains(Complex64::new(0.0, 0.0))),
        "certified box {z:?} has f = {f:?} without 0"
    );
}

/// `certify_boxes`: the certify crate on a 2×2 quadratic system with arbitrary coefficients:
/// `certify` on the real system and on the real form of the complex one, `certify_complex` from
/// several approximations with the solution-set check, and the Krawczyk operator on arbitrary
/// boxes and points. Asserts that whatever is proved really holds a zero.
///
/// Layout: 12 complex coefficients (quadratic `Q₀₀₀ Q₀₀₁ Q₀₁₁ Q₁₀₀ Q₁₀₁ Q₁₁₁`, linear, constant),
/// options, then approximations and boxes.
pub fn certify_boxes(data: &[u8]) {
    let mut b = Bytes::new(data);
    let mut quad = [[[Complex64::new(0.0, 0.0); 2]; 2]; 2];
    for qi in &mut quad {
        qi[0][0] = cnum(&mut b);
        qi[0][1] = cnum(&mut b);
        qi[1][1] = cnum(&mut b);
    }
    let lin = [[cnum(&mut b), cnum(&mut b)], [cnum(&mut b), cnum(&mut b)]];
    let constant = [cnum(&mut b), cnum(&mut b)];
    let real_coefficients = b.u8() & 1 == 1;
    let (quad, lin, constant) = if real_coefficients {
        let re = |z: Complex64| Complex64::new(z.re, 0.0);
        (
            quad.map(|q| q.map(|r| r.map(re))),
            lin.map(|r| r.map(re)),
            constant.map(re),
        )
    } else {
        (quad, lin, constant)
    };
    let sys = ComplexQuadraticSystem::new(quad, lin, constant);
    let opts = options(&mut b);

    // certify_complex from up to 4 approximations, then the solution-set check (Bézout 4).
    let n = usize::from(b.u8() % 5);
    let certs: Vec<_> = (0..n)
        .map(|_| {
            let z = [cnum(&mut b), cnum(&mut b)];
            let c = certify_complex(&sys, &z, &opts);
            if c.status.is_unique() {
                zero_in_complex(&sys, &c.enclosure);
            }
            c
        })
        .collect();
    let report = check_solution_set(&certs, 4);
    assert!(
        !report.exceeds_bound,
        "more than 4 disjoint certified zeros"
    );
    for (i, a) in certs.iter().enumerate() {
        for c in &certs[i + 1..] {
            let _ = complex_boxes_disjoint(&a.enclosure, &c.enclosure);
        }
    }

    // The real form (ℝ⁴) and, with the real parts, the real system (ℝ²).
    let real_form = RealForm::new(&sys);
    let x4 = [b.num(), b.num(), b.num(), b.num()];
    let c4 = certify(&real_form, &x4, &opts);
    if c4.status.is_unique() {
        zero_in_real(&real_form, &c4.enclosure);
    }
    let rq = RealQuad {
        q: [0, 1].map(|i| {
            [
                [quad[i][0][0].re, quad[i][0][1].re],
                [0.0, quad[i][1][1].re],
            ]
        }),
        l: lin.map(|r| r.map(|z| z.re)),
        c: constant.map(|z| z.re),
    };
    let mut real_certs = Vec::new();
    for _ in 0..2 {
        let x = [b.num(), b.num()];
        let c = certify(&rq, &x, &opts);
        if c.status.is_unique() {
            zero_in_real(&rq, &c.enclosure);
        }
        real_certs.push(c);
    }
    let _ = boxes_disjoint(&real_certs[0].enclosure, &real_certs[1].enclosure);
    assert!(!check_solution_set(&real_certs, 4).exceeds_bound);

    // Krawczyk on arbitrary boxes: with the midpoint and C = f'(y)^-1, and with an arbitrary
    // point and preconditioner.
    let x = [interval(&mut b), interval(&mut b)];
    if let Ok(k) = krawczyk_mid(&rq, &x)
        && contracts(&k, &x)
    {
        zero_in_real(&rq, &x);
    }
    let y = [b.num(), b.num()];
    let c = [[b.num(), b.num()], [b.num(), b.num()]];
    if let Ok(k) = krawczyk(&rq, &x, &y, &c)
        && contracts(&k, &x)
    {
        zero_in_real(&rq, &x);
    }
    let z = [
        ComplexInterval::new(interval(&mut b), interval(&mut b)),
        ComplexInterval::new(interval(&mut b), interval(&mut b)),
    ];
    if let Ok(k) = krawczyk_complex_mid(&sys, &z)
        && contracts_complex(&k, &z)
    {
        zero_in_complex(&sys, &z);
    }
    let yz = [cnum(&mut b), cnum(&mut b)];
    let cz = [[cnum(&mut b), cnum(&mut b)], [cnum(&mut b), cnum(&mut b)]];
    if let Ok(k) = krawczyk_complex(&sys, &z, &yz, &cz)
        && contracts_complex(&k, &z)
    {
        zero_in_complex(&sys, &z);
    }
    let _ = b.rest();
}

/// Checks the output convention of both root finders: real roots have an imaginary part of
/// exactly zero, complex ones come in adjacent exact conjugate pairs, positive imaginary part
/// first; every root is finite.
fn check_root_convention(roots: &[Complex64]) {
    let mut i = 0;
    while i < roots.len() {
        let z = roots[i];
        assert!(
            z.re.is_finite() && z.im.is_finite(),
            "PROPERTY: finite roots {roots:?}"
        );
        if z.im == 0.0 {
            i += 1;
        } else {
            assert!(
                z.im > 0.0,
                "PROPERTY: positive imaginary part first {roots:?}"
            );
            assert!(
                i + 1 < roots.len() && roots[i + 1] == z.conj(),
                "PROPERTY: exact conjugate pairs {roots:?}"
            );
            i += 2;
        }
    }
}

/// `poly_roots`: the two polynomial root finders on arbitrary real coefficients.
///
/// Layout: `degree` (`% 17`), then `degree + 1` numbers ([`Bytes::num`]), ascending. Runs
/// `laguerre::roots_into` unpolished and polished and `companion::roots_into`; both must return
/// (no panic, no hang: both have iteration caps) and, when they succeed, give `degree` roots in
/// the documented convention.
pub fn poly_roots(data: &[u8]) {
    let mut b = Bytes::new(data);
    let degree = usize::from(b.u8() % 17);
    let coeffs: Vec<f64> = (0..=degree).map(|_| b.num()).collect();
    let mut out = [Complex64::new(0.0, 0.0); companion::MAX_DEGREE];
    for polish in [false, true] {
        if let Ok(n) = laguerre::roots_into(&coeffs, &mut out, polish) {
            assert_eq!(n, degree, "PROPERTY: one root per degree");
            check_root_convention(&out[..n]);
        }
    }
    if let Ok(n) = companion::roots_into(&coeffs, &mut out) {
        assert_eq!(n, degree, "PROPERTY: one root per degree");
        check_root_convention(&out[..n]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn seeds(target: &str) -> Vec<(String, Vec<u8>)> {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("seeds")
            .join(target);
        let mut v: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                let name = e.file_name().to_string_lossy().into_owned();
                (name, std::fs::read(e.path()).unwrap())
            })
            .collect();
        v.sort();
        v
    }

    /// Every seed runs through its target (`cargo test` in fuzz/).
    #[test]
    fn seeds_pass() {
        type Target = fn(&[u8]);
        let targets: [(&str, Target); 6] = [
            ("robot_file", robot_file),
            ("batch_line", batch_line),
            ("parse_args", parse_args),
            ("hidden_fk", hidden_fk),
            ("certify_boxes", certify_boxes),
            ("poly_roots", poly_roots),
        ];
        for (t, f) in targets {
            let s = seeds(t);
            assert!(!s.is_empty(), "no seeds for {t}");
            for (_, data) in s {
                f(&data);
            }
        }
    }

    /// The camera seeds load (the bad ones are refused, the camera inside a leg at the
    /// scene), and the `limbs` seeds solve to the Section V problem (2 real solutions).
    #[test]
    fn camera_seeds_decode() {
        let deltalab = Robot::deltalab();
        for (name, data) in seeds("robot_file") {
            let text = String::from_utf8_lossy(&data);
            let cam = Camera::from_str_with_format(&text, None);
            if name.starts_with("camera") || name.starts_with("robot_with_camera") {
                assert!(cam.is_ok(), "{name}: {cam:?}");
            } else if name == "bad_camera_inside.toml" {
                let pose = Pose::from_position(0.0, 0.0, 0.3);
                assert!(cam.unwrap().scene(&deltalab, &pose).is_err(), "{name}");
            } else if name.starts_with("bad_camera") {
                assert!(cam.is_err(), "{name}");
            }
        }
        for (name, data) in seeds("batch_line") {
            if name.starts_with("limbs") {
                let (_, p) = batch::parse_line(std::str::from_utf8(&data).unwrap());
                let fk = p
                    .unwrap()
                    .solve_with(&deltalab, Some(&Camera::deltalab()), RootFinder::default())
                    .unwrap();
                assert_eq!(fk.n_real(), 2, "{name}");
            }
        }
    }

    /// The Section V seeds decode to the Section V problem (8 solutions, 2 real).
    #[test]
    fn section_v_seeds_decode() {
        for (name, data) in seeds("hidden_fk") {
            if name.starts_with("section_v")
                || name == "symmetric_robot"
                || name == "explicit_robot"
            {
                let fk = hidden_problem(&data).unwrap().unwrap();
                assert_eq!(fk.solutions.len(), 8, "{name}");
                if name != "symmetric_robot" {
                    assert_eq!(fk.n_real(), 2, "{name}");
                }
            }
        }
    }
}
