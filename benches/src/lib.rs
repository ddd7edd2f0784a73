//! Helpers shared by the parastiff benchmarks and the report's helper binaries:
//! deterministic inputs (a seeded LCG), the fixed poses, the load, the robot variants and the
//! list of stiffness methods under test, so every bench measures exactly the same thing.

use nalgebra::{Point3, Vector6};
use parastiff::{Method, MsaSolver, Tripteron, TripteronParams};

/// The seed of every random point set in the benches.
pub const SEED: u64 = 0x5EED_7219_7E20_2020;

/// A 64-bit linear congruential generator (Knuth's MMIX constants): tiny, fast and
/// bit-for-bit reproducible on every platform.
#[derive(Debug, Clone)]
pub struct Lcg(u64);

impl Lcg {
    /// A generator started at `seed`.
    pub fn new(seed: u64) -> Self {
        Lcg(seed)
    }

    /// The next uniform number in `[0, 1)` (the top 53 bits of the state).
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `n` uniform random platform points in `[0.05, 0.95]³` (all regular and reachable for the
/// paper's robot), deterministic for a given `seed`.
pub fn random_points(n: usize, seed: u64) -> Vec<Point3<f64>> {
    next_points(&mut Lcg::new(seed), n).collect()
}

/// The next `n` points of `rng` in `[0.05, 0.95]³` (x, y, z drawn in that order), so a
/// generator carried across calls gives the same sequence as one call for all of them
/// (`big_map`'s chunks, `map_rate`'s point sets).
pub fn next_points(rng: &mut Lcg, n: usize) -> impl Iterator<Item = Point3<f64>> + '_ {
    (0..n).map(|_| {
        let mut c = || 0.05 + 0.9 * rng.next_f64();
        Point3::new(c(), c(), c())
    })
}

/// The value after `--name` on a helper binary's command line, if any.
pub fn arg(args: &[String], name: &str) -> Option<String> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1).cloned())
}

/// The count after `--name` (written as a float, so `1e6` works), if given.
///
/// # Panics
/// If the value is not a number: these are bench helpers, run by the report.
pub fn count_arg(args: &[String], name: &str) -> Option<usize> {
    arg(args, name).map(|s| {
        s.parse::<f64>()
            .map(|v| v as usize)
            .unwrap_or_else(|_| panic!("bad count {s:?} after {name}"))
    })
}

/// The fixed poses of `stiffness_per_pose`: a name and a platform point (m).
pub const FIXED_POSES: [(&str, [f64; 3]); 3] = [
    ("centre", [0.5, 0.5, 0.5]),
    ("off-centre", [0.3, 0.7, 0.2]),
    ("near-corner", [0.9, 0.1, 0.9]),
];

/// The load of every deflection map: 1000 N along +X (the paper's first load case).
pub fn wrench() -> Vector6<f64> {
    Vector6::new(1000.0, 0.0, 0.0, 0.0, 0.0, 0.0)
}

/// The paper's robot with each flexible link split into `n` MSA beam elements.
pub fn robot_with_elements(n: usize) -> Tripteron {
    Tripteron::new(TripteronParams {
        elements_per_link: n,
        ..Default::default()
    })
    .expect("valid parameters")
}

/// Every MSA solver under test, with its bench name (the LU paths first, then the
/// serial-chain condensation).
pub fn msa_solvers() -> Vec<(&'static str, MsaSolver)> {
    vec![
        ("msa-dense", MsaSolver::Dense),
        ("msa-sparse", MsaSolver::Sparse),
        ("msa-chain", MsaSolver::Chain),
    ]
}

/// The fastest MSA solver (the one used for the workspace maps).
pub fn fastest_msa() -> (&'static str, Method) {
    ("msa-chain", Method::Msa(MsaSolver::Chain))
}

/// Every stiffness method under test, with its bench name (VJM first).
pub fn all_methods() -> Vec<(&'static str, Method)> {
    let mut m = vec![
        ("vjm", Method::Vjm),
        ("vjm-fd", Method::VjmFiniteDifference),
    ];
    m.extend(
        msa_solvers()
            .into_iter()
            .map(|(name, s)| (name, Method::Msa(s))),
    );
    m
}

/// Looks a method up by its bench name (`"vjm"`, `"vjm-fd"`, `"msa-dense"`, …).
pub fn method_by_name(name: &str) -> Option<Method> {
    all_methods()
        .into_iter()
        .find(|(n, _)| *n == name)
        .map(|(_, m)| m)
}

/// A 6-UPS Gough–Stewart hexapod built from parts (the geometry of the core's
/// `model_gough_stewart` test, until the `gough-stewart` preset lands): base points on a
/// 0.5 m circle, platform points on a 0.25 m circle, home height 0.6 m; each leg
/// `U(x, y) · cylinder 0.3 m · P(z, 1e7 N/m) · piston 0.25 m · S(x, y, z)`, steel rods of
/// 30 mm.
pub fn gough_stewart() -> parastiff::Model {
    use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
    use parastiff::{Beam, ChainItem, ChainJoint, IkSettings, JointKind, LegModel, Material};
    let link = |length: f64| {
        // Local x along the link (the current z), local z the current y made orthogonal.
        let local = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
            Vector3::z(),
            Vector3::x(),
            Vector3::y(),
        ]));
        let section = parastiff::Section::SolidCircle { diameter: 0.03 };
        ChainItem::Link {
            to: Vector3::new(0.0, 0.0, length),
            beam: Beam::new(length, &section, &Material::STEEL).expect("valid beam"),
            elements: 1,
            local,
        }
    };
    let joint = |kind, axis: Vector3<f64>, stiffness| {
        ChainItem::Joint(ChainJoint {
            kind,
            axis: Unit::new_normalize(axis),
            stiffness,
        })
    };
    let r = |axis| joint(JointKind::Revolute, axis, None);
    let legs = (0..6)
        .map(|i| {
            let k = (i / 2) as f64;
            let side = if i % 2 == 0 { -1.0 } else { 1.0 };
            let (tb, tp) = (
                (120.0 * k + 15.0 * side).to_radians(),
                (120.0 * k + 60.0 * side).to_radians(),
            );
            let b = Vector3::new(0.5 * tb.cos(), 0.5 * tb.sin(), 0.0);
            let a = Vector3::new(0.25 * tp.cos(), 0.25 * tp.sin(), 0.0);
            let strut = a + Vector3::new(0.0, 0.0, 0.6) - b;
            let n = strut.normalize();
            LegModel {
                name: format!("S{}", i + 1),
                base: Isometry3::from_parts(Translation3::from(b), UnitQuaternion::identity()),
                attach: Isometry3::from_parts(Translation3::from(a), UnitQuaternion::identity()),
                seed: vec![
                    (-n.y).atan2(n.z),
                    n.x.asin(),
                    strut.norm() - 0.55,
                    0.0,
                    0.0,
                    0.0,
                ],
                chain: vec![
                    r(Vector3::x()),
                    r(Vector3::y()),
                    link(0.3),
                    joint(JointKind::Prismatic, Vector3::z(), Some(1e7)),
                    link(0.25),
                    r(Vector3::x()),
                    r(Vector3::y()),
                    r(Vector3::z()),
                ],
            }
        })
        .collect();
    parastiff::Model::from_parts(Some("6-UPS".into()), legs, None, IkSettings::default())
        .expect("a valid model")
}

/// `n` random Gough–Stewart poses around home: ±5 cm, up to 0.2 rad about a random axis.
pub fn random_hexapod_poses(n: usize, seed: u64) -> Vec<nalgebra::Isometry3<f64>> {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    let mut rng = Lcg::new(seed);
    (0..n)
        .map(|_| {
            let mut c = |s: f64| s * (2.0 * rng.next_f64() - 1.0);
            let t = Vector3::new(c(0.05), c(0.05), 0.6 + c(0.05));
            let axis = Vector3::new(c(1.0), c(1.0), c(1.0));
            let angle = c(0.2);
            Isometry3::from_parts(
                Translation3::from(t),
                UnitQuaternion::from_scaled_axis(axis.normalize() * angle),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `big_map` draws its chunks with one generator carried across `next_points` calls; the
    /// points must be the ones a single draw gives (so chunked and whole maps see the same
    /// poses), and inside the bench box.
    #[test]
    fn points_drawn_in_chunks_are_the_points_drawn_at_once() {
        let whole = random_points(10, SEED);
        let mut rng = Lcg::new(SEED);
        let mut chunked: Vec<_> = next_points(&mut rng, 3).collect();
        chunked.extend(next_points(&mut rng, 7));
        assert_eq!(whole, chunked);
        assert!(
            whole
                .iter()
                .all(|p| p.iter().all(|&c| (0.05..0.95).contains(&c)))
        );
        assert_ne!(whole[0], whole[1]);
    }
}
