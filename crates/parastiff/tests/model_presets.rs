//! What the presets and models compile to (issue 8 §1): the Tripteron preset is the paper's
//! robot, the platform presets close over their workspaces with their seeds, and a model from
//! parts writes a file that reproduces it; checked against forward kinematics written here.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parastiff::{
    Beam, ChainItem, JointKind, LegModel, Model, Section, TripteronLeg, TripteronParams,
};

/// Forward kinematics written here from the format's definitions (independent of the
/// library's posing code): `base · chain(q) · attach⁻¹`, the platform pose that closes `leg`.
fn platform_pose(leg: &LegModel, q: &[f64]) -> Isometry3<f64> {
    let mut t = leg.base;
    let mut values = q.iter();
    for item in &leg.chain {
        t *= match item {
            ChainItem::Joint(j) => {
                let v = *values.next().unwrap();
                match j.kind {
                    JointKind::Revolute => Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_axis_angle(&j.axis, v),
                    ),
                    JointKind::Prismatic => {
                        Isometry3::translation(j.axis.x * v, j.axis.y * v, j.axis.z * v)
                    }
                }
            }
            ChainItem::Link { to, .. } => Isometry3::translation(to.x, to.y, to.z),
            ChainItem::Rigid(iso) => *iso,
        };
    }
    t * leg.attach.inverse()
}

fn rotation_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    (a.rotation.to_rotation_matrix().matrix() - b.rotation.to_rotation_matrix().matrix()).amax()
}

#[test]
fn the_tripteron_preset_is_the_papers_robot() {
    let m = Model::preset("tripteron").unwrap();
    let params = TripteronParams::default();
    let link = Beam::new(0.75, &params.section, &params.material).unwrap();
    assert_eq!(params.section, Section::SolidCircle { diameter: 0.15 });
    assert_eq!(m.legs().len(), 3);
    for (leg, which) in m.legs().iter().zip(TripteronLeg::ALL) {
        assert_eq!(leg.name, which.name());
        let base = which.base();
        let dt = (leg.base.translation.vector - base.translation.vector).amax();
        assert!(dt == 0.0, "{}: base translation off by {dt:e}", leg.name);
        let dr = rotation_error(&leg.base, &base);
        assert!(dr < 1e-15, "{}: base rotation off by {dr:e}", leg.name);
        println!(
            "leg {}: base rotation within {dr:e} of TripteronLeg::base()",
            leg.name
        );
        assert_eq!(leg.attach.translation.vector, Vector3::zeros());
        assert!(rotation_error(&leg.attach, &leg.base) == 0.0);
        // The seed is the closed form's solution at the workspace centre (elbow sin q2 > 0).
        let centre = parastiff::Tripteron::default()
            .leg_inverse_kinematics(which, &nalgebra::Point3::new(0.5, 0.5, 0.5))
            .unwrap();
        let want = [centre.d, centre.q[0], centre.q[1], centre.q[2]];
        for (s, w) in leg.seed.iter().zip(want) {
            assert!(
                (s - w).abs() < 1e-12,
                "{}: seed {:?} vs {want:?}",
                leg.name,
                leg.seed
            );
        }
        let kinds: Vec<String> = leg
            .chain
            .iter()
            .map(|c| match c {
                ChainItem::Joint(j) => {
                    assert_eq!(j.axis.into_inner(), Vector3::z());
                    let elastic = j.kind == JointKind::Prismatic;
                    let want = elastic.then_some(params.actuator_stiffness);
                    assert_eq!(j.stiffness, want);
                    format!("{:?}", j.kind)
                }
                ChainItem::Link {
                    to,
                    beam,
                    elements,
                    local,
                } => {
                    assert_eq!(*to, Vector3::new(0.75, 0.0, 0.0));
                    assert_eq!(*beam, link, "rigidities equal Beam::new's exactly");
                    assert_eq!(*elements, params.elements_per_link);
                    assert_eq!(local.matrix(), &nalgebra::Matrix3::identity());
                    "Link".into()
                }
                ChainItem::Rigid(_) => "Rigid".into(),
            })
            .collect();
        let want = [
            "Prismatic",
            "Revolute",
            "Link",
            "Revolute",
            "Link",
            "Revolute",
        ];
        assert_eq!(kinds, want);
        // The seed is on the elbow branch sin q2 > 0 and keeps the platform frame the world's.
        assert!(leg.seed[2].sin() > 0.0);
        let pose = platform_pose(leg, &leg.seed);
        assert!(rotation_error(&pose, &Isometry3::identity()) < 1e-15);
    }
    let w = m.workspace().unwrap();
    assert_eq!((w.min, w.max, w.rpy), ([0.0; 3], [1.0; 3], [0.0; 3]));
}

/// Calls `f` at every point of an `n³` grid over the box `[min, max]`.
fn grid(min: [f64; 3], max: [f64; 3], n: usize, mut f: impl FnMut(Point3<f64>)) {
    let at = |i: usize, k: usize| min[k] + (max[k] - min[k]) * i as f64 / (n - 1) as f64;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                f(Point3::new(at(i, 0), at(j, 1), at(k, 2)));
            }
        }
    }
}

#[test]
fn the_triangular_platform_preset_is_regular_over_its_workspace() {
    let m = Model::preset("tripteron-platform").unwrap();
    let corners: Vec<Vector3<f64>> = m
        .legs()
        .iter()
        .map(|l| l.attach.translation.vector)
        .collect();
    for (i, a) in corners.iter().enumerate() {
        assert!((a.norm() - 0.1).abs() < 1e-15, "corner {i} at 0.1 m");
        assert_eq!(a.z, 0.0, "in the platform's xy-plane");
        let b = corners[(i + 1) % 3];
        assert!(
            ((a - b).norm() - 0.1 * 3f64.sqrt()).abs() < 1e-15,
            "equilateral"
        );
    }
    for (leg, which) in m.legs().iter().zip(TripteronLeg::ALL) {
        assert!(rotation_error(&leg.base, &which.base()) < 1e-15);
        assert!(rotation_error(&leg.attach, &leg.base) == 0.0);
        let lengths: Vec<f64> = leg
            .chain
            .iter()
            .filter_map(|c| match c {
                ChainItem::Link { beam, .. } => Some(beam.length),
                _ => None,
            })
            .collect();
        assert_eq!(lengths, [1.0, 1.0]);
    }
    // Reachable and regular: with the platform frame the world's, each leg's attachment point
    // lies in its 2R plane at a distance d from the actuator line with 0 < d < l1 + l2 and the
    // elbow |sin q2| (cos q2 = d²/2 − 1 for unit links) bounded away from zero.
    let w = m.workspace().unwrap();
    assert_eq!(w.rpy, [0.0; 3]);
    let mut worst_sin: f64 = 1.0;
    grid(w.min, w.max, 9, |p| {
        for leg in m.legs() {
            let local = leg.base.inverse() * (p + leg.attach.translation.vector);
            let d = local.x.hypot(local.y);
            assert!(d > 0.0 && d < 2.0, "{}: unreachable at {p}", leg.name);
            let cos_q2 = d * d / 2.0 - 1.0;
            worst_sin = worst_sin.min((1.0 - cos_q2 * cos_q2).sqrt());
        }
    });
    assert!(worst_sin > 0.1, "smallest |sin q2| {worst_sin}");
}

#[test]
fn the_gough_stewart_preset_closes_at_home_with_its_seed() {
    let m = Model::preset("gough-stewart").unwrap();
    assert_eq!(m.legs().len(), 6);
    let home = Isometry3::translation(0.0, 0.0, 0.8);
    for leg in m.legs() {
        assert_eq!(leg.dof(), 6, "UPS: 2 + 1 + 3");
        let b = leg.base.translation.vector;
        let a = leg.attach.translation.vector;
        assert!(
            (b.xy().norm() - 0.5).abs() < 1e-15 && b.z == 0.0,
            "base on a 0.5 m circle"
        );
        assert!(
            (a.xy().norm() - 0.3).abs() < 1e-15 && a.z == 0.0,
            "platform on 0.3 m"
        );
        // The seed closes the leg at home: the spherical (and universal) angles are zero.
        let pose = platform_pose(leg, &leg.seed);
        let dp = (pose.translation.vector - home.translation.vector).amax();
        assert!(dp < 1e-14, "{}: home closure off by {dp:e} m", leg.name);
        assert!(rotation_error(&pose, &home) < 1e-14);
        assert!(
            leg.seed
                .iter()
                .enumerate()
                .all(|(i, &v)| i == 2 || v == 0.0)
        );
        // Only the actuator is elastic.
        let elastic: Vec<Option<f64>> = leg
            .chain
            .iter()
            .filter_map(|c| match c {
                ChainItem::Joint(j) => Some(j.stiffness),
                _ => None,
            })
            .collect();
        assert_eq!(elastic, [None, None, Some(2e7), None, None, None]);
    }
    // Over the workspace box (orientation rpy = 0) every strut stays within 0.5 rad of its
    // home direction (the U joint far from its lock) and its length within ±0.15 m of home.
    let w = m.workspace().unwrap();
    assert!((0..3).all(|k| w.min[k] < home.translation.vector[k] && home.translation.vector[k] < w.max[k]));
    grid(w.min, w.max, 5, |p| {
        for leg in m.legs() {
            let strut = leg.base.inverse() * (p + leg.attach.translation.vector);
            let home_length = 0.8 + leg.seed[2];
            assert!(strut.coords.angle(&Vector3::z()) < 0.5, "{}: {p}", leg.name);
            assert!(
                (strut.coords.norm() - home_length).abs() < 0.15,
                "{}: {p}",
                leg.name
            );
        }
    });
}

#[test]
fn a_model_from_parts_writes_a_file_that_reproduces_it_to_rounding() {
    for name in Model::presets() {
        let file = Model::preset(name).unwrap();
        let parts = Model::from_parts(
            file.name().map(String::from),
            file.legs().to_vec(),
            file.workspace().copied(),
            *file.ik_settings(),
        )
        .unwrap();
        let again = Model::from_toml_str(&parts.to_toml()).unwrap();
        assert_eq!(again.workspace(), parts.workspace());
        assert_eq!(again.ik_settings(), parts.ik_settings());
        for (a, b) in again.legs().iter().zip(parts.legs()) {
            assert_eq!((&a.name, &a.seed), (&b.name, &b.seed));
            assert_eq!(a.base.translation, b.base.translation);
            assert!(rotation_error(&a.base, &b.base) < 1e-15);
            assert!(rotation_error(&a.attach, &b.attach) < 1e-15);
            assert_eq!(a.chain.len(), b.chain.len());
            for (x, y) in a.chain.iter().zip(&b.chain) {
                match (x, y) {
                    (ChainItem::Joint(p), ChainItem::Joint(q)) => assert_eq!(p, q),
                    (
                        ChainItem::Link {
                            to,
                            beam,
                            elements,
                            local,
                        },
                        ChainItem::Link {
                            to: t2,
                            beam: b2,
                            elements: e2,
                            local: l2,
                        },
                    ) => {
                        assert_eq!((to, elements, local), (t2, e2, l2));
                        let r = [
                            beam.rigidity.ea,
                            beam.rigidity.ei_y,
                            beam.rigidity.ei_z,
                            beam.rigidity.gj,
                        ];
                        let s = [
                            b2.rigidity.ea,
                            b2.rigidity.ei_y,
                            b2.rigidity.ei_z,
                            b2.rigidity.gj,
                        ];
                        for (u, v) in r.iter().zip(s) {
                            assert!((u - v).abs() <= 1e-14 * v, "{name}: rigidity {u} vs {v}");
                        }
                    }
                    (ChainItem::Rigid(p), ChainItem::Rigid(q)) => {
                        assert!((p.translation.vector - q.translation.vector).amax() < 1e-15);
                        assert!(rotation_error(p, q) < 1e-15);
                    }
                    other => panic!("{name}: {other:?}"),
                }
            }
        }
    }
}
