//! Model files (issue 8 §1, §4): the presets parse, compile to what they claim and round-trip
//! through `to_toml`; bad files give `InvalidModel` with the right key path and line; no input
//! makes the reader panic; every TOML example of `docs/model-format.md` parses.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parastiff::{
    Beam, ChainItem, Error, JointKind, LegModel, Material, Model, Section, TripteronLeg,
    TripteronParams,
};
use proptest::prelude::*;

/// A small valid file; the bad-file cases edit one line of it. Line numbers matter.
const BASE: &str = r#"name = "test"
[materials.steel]
young_modulus = 2.1e11
shear_modulus = 8.1e10
[sections.rod]
shape = "circle"
diameter = 0.02
[defaults]
material = "steel"
section = "rod"
[workspace]
min = [0, 0, 0]
max = [1, 1, 1]
[[legs]]
name = "A"
base = { xyz = [0, 0, 0], rpy = [0, 0, 0] }
attach = { xyz = [0, 0, 0] }
seed = [0.0, 0.0]
chain = [
  { joint = "prismatic", axis = [0, 0, 1], stiffness = 1e6 },
  { link = [0, 0, 0.5], elements = 2 },
  { joint = "revolute", axis = [1, 0, 0] },
]
[[legs]]
name = "B"
base = { xyz = [1, 0, 0] }
attach = { xyz = [0, 0, 0] }
chain = [
  { joint = "universal", axes = [[1, 0, 0], [0, 1, 0]] },
  { rigid = [0, 0, 0.1], rpy = [0, 0, 0.5] },
  { joint = "spherical" },
]
"#;

/// `BASE` with the first occurrence of `from` replaced by `to` (which must exist).
fn edit(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "{from:?} not in BASE");
    BASE.replacen(from, to, 1)
}

/// The path, line and reason of an `InvalidModel` error (panics on anything else).
fn invalid(text: &str) -> (String, Option<usize>, String) {
    match Model::from_toml_str(text) {
        Err(Error::InvalidModel {
            path, line, reason, ..
        }) => (path, line, reason),
        other => panic!("expected InvalidModel, got {other:?}"),
    }
}

#[test]
fn the_base_file_is_valid() {
    let m = Model::from_toml_str(BASE).unwrap();
    assert_eq!(m.name(), Some("test"));
    assert_eq!(m.legs().len(), 2);
    assert_eq!(m.legs()[0].dof(), 2);
    assert_eq!(m.legs()[1].dof(), 5);
    assert_eq!(m.legs()[1].seed, vec![0.0; 5]);
    match m.legs()[0].chain[1] {
        ChainItem::Link { elements, beam, .. } => {
            assert_eq!(elements, 2);
            let section = Section::SolidCircle { diameter: 0.02 };
            assert_eq!(beam, Beam::new(0.5, &section, &Material::STEEL).unwrap());
        }
        ref other => panic!("{other:?}"),
    }
}

#[test]
fn bad_files_name_their_key_path_and_line() {
    let cases: Vec<(String, &str, usize, &str)> = vec![
        // Unknown keys at several depths.
        (
            edit("name = \"test\"", "nmae = \"test\""),
            "",
            1,
            "unknown field",
        ),
        (
            edit("young_modulus", "young_modulu"),
            "materials.steel",
            3,
            "unknown field",
        ),
        (
            edit("diameter = 0.02", "diametre = 0.02"),
            "sections.rod",
            7,
            "unknown field",
        ),
        (
            edit("seed = [0.0, 0.0]", "sead = [0.0, 0.0]"),
            "legs[0]",
            18,
            "unknown field",
        ),
        (
            edit("[0, 0, 0], rpy", "[0, 0, 0], rpz"),
            "legs[0].base",
            16,
            "unknown field",
        ),
        (
            edit("elements = 2", "lenght = 2"),
            "legs[0].chain[1]",
            21,
            "unknown field",
        ),
        (
            edit("\"spherical\"", "\"helical\""),
            "legs[1].chain[2].joint",
            31,
            "unknown variant",
        ),
        // Missing tables and keys.
        (
            edit("elements = 2", "material = \"iron\""),
            "legs[0].chain[1].material",
            21,
            "unknown material",
        ),
        (
            edit("material = \"steel\"", "material = \"iron\""),
            "defaults.material",
            9,
            "unknown material",
        ),
        (
            edit("section = \"rod\"", "section = \"bar\""),
            "defaults.section",
            10,
            "unknown section",
        ),
        (
            edit("material = \"steel\"\n", ""),
            "legs[0].chain[1]",
            20,
            "no material",
        ),
        (
            edit("[sections.rod]\nshape = \"circle\"\ndiameter = 0.02\n", ""),
            "defaults.section",
            7,
            "unknown section",
        ),
        (
            edit("[sections.rod]\nshape = \"circle\"\ndiameter = 0.02\n", "")
                .replace("section = \"rod\"\n", ""),
            "legs[0].chain[1]",
            17,
            "no section",
        ),
        (
            edit("shape = \"circle\"\n", ""),
            "sections.rod",
            5,
            "missing field `shape`",
        ),
        (
            edit("shape = \"circle\"", "shape = \"tube\""),
            "sections.rod",
            5,
            "needs `inner_diameter`",
        ),
        (
            edit("attach = { xyz = [0, 0, 0] }\nseed", "seed"),
            "legs[0]",
            14,
            "missing field `attach`",
        ),
        // Zero-length links, zero and non-unit axes, NaN.
        (
            edit("link = [0, 0, 0.5]", "link = [0, 0, 0]"),
            "legs[0].chain[1].link",
            21,
            "zero-length",
        ),
        (
            edit("axis = [1, 0, 0]", "axis = [1, 0, 1]"),
            "legs[0].chain[2].axis",
            22,
            "norm",
        ),
        (
            edit("axis = [1, 0, 0]", "axis = [0, 0, 0]"),
            "legs[0].chain[2].axis",
            22,
            "zero",
        ),
        (
            edit("[[1, 0, 0], [0, 1, 0]]", "[[1, 0, 0], [0, 0.5, 0]]"),
            "legs[1].chain[0].axes[1]",
            29,
            "norm",
        ),
        (
            edit("[[1, 0, 0], [0, 1, 0]]", "[[1, 0, 0], [1, 0, 0]]"),
            "legs[1].chain[0].axes",
            29,
            "parallel",
        ),
        (
            edit("stiffness = 1e6", "stiffness = nan"),
            "legs[0].chain[0].stiffness",
            20,
            "finite",
        ),
        (
            edit("xyz = [1, 0, 0]", "xyz = [1, inf, 0]"),
            "legs[1].base.xyz[1]",
            26,
            "finite",
        ),
        (
            edit("seed = [0.0, 0.0]", "seed = [0.0, nan]"),
            "legs[0].seed[1]",
            18,
            "finite",
        ),
        (
            edit("min = [0, 0, 0]", "min = [0, -nan, 0]"),
            "workspace.min[1]",
            12,
            "finite",
        ),
        // Non-positive moduli, dimensions, stiffness; element counts.
        (
            edit("shear_modulus = 8.1e10", "shear_modulus = 0"),
            "materials.steel.shear_modulus",
            4,
            "> 0",
        ),
        (
            edit("diameter = 0.02", "diameter = -0.02"),
            "sections.rod.diameter",
            7,
            "> 0",
        ),
        (
            edit("stiffness = 1e6", "stiffness = -1e6"),
            "legs[0].chain[0].stiffness",
            20,
            "> 0",
        ),
        (
            edit("elements = 2", "elements = 0"),
            "legs[0].chain[1].elements",
            21,
            "between 1",
        ),
        (
            edit("elements = 2", "elements = 1001"),
            "legs[0].chain[1].elements",
            21,
            "between 1",
        ),
        (
            edit("elements = 2", "elements = -3"),
            "legs[0].chain[1].elements",
            21,
            "between 1",
        ),
        // Seeds, names, workspace, chains.
        (
            edit("seed = [0.0, 0.0]", "seed = [0.0]"),
            "legs[0].seed",
            18,
            "1 values given",
        ),
        (
            edit("name = \"B\"", "name = \"A\""),
            "legs[1].name",
            25,
            "duplicate leg name",
        ),
        (
            edit("max = [1, 1, 1]", "max = [1, -1, 1]"),
            "workspace.min",
            12,
            "min[1]",
        ),
        (
            edit(
                "{ link = [0, 0, 0.5], elements = 2 }",
                "{ link = [0, 0, 0.5], joint = \"revolute\" }",
            ),
            "legs[0].chain[1]",
            21,
            "exactly one of",
        ),
        (
            edit(
                "{ joint = \"spherical\" }",
                "{ joint = \"spherical\", axis = [0, 0, 1] }",
            ),
            "legs[1].chain[2].axis",
            31,
            "takes no `axis`",
        ),
        (
            edit(
                "{ joint = \"revolute\", axis = [1, 0, 0] }",
                "{ joint = \"revolute\" }",
            ),
            "legs[0].chain[2]",
            22,
            "needs `axis`",
        ),
        (
            edit("axis = [0, 0, 1],", "axis = [0, 1],"),
            "legs[0].chain[0].axis",
            20,
            "invalid length",
        ),
        (
            edit("xyz = [1, 0, 0]", "xyz = \"here\""),
            "legs[1].base.xyz",
            26,
            "invalid type",
        ),
    ];
    let mut wrong = Vec::new();
    for (text, path, line, reason) in &cases {
        let (p, l, r) = invalid(text);
        if (p.as_str(), l) != (*path, Some(*line)) || !r.contains(reason) {
            wrong.push(format!(
                "want {path:?} line {line} {reason:?}; got {p:?} line {l:?} {r:?}"
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn missing_legs_unknown_preset_and_unreadable_files_are_invalid_models() {
    let (path, _, reason) = invalid("name = \"nothing\"\n");
    assert_eq!(path, "");
    assert!(reason.contains("missing field `legs`"), "{reason}");
    let (_, line, reason) = invalid("legs = [\n");
    assert!(
        line.is_some() && !reason.is_empty(),
        "a syntax error has a line"
    );
    match Model::preset("delta") {
        Err(Error::InvalidModel {
            source_name,
            reason,
            ..
        }) => {
            assert_eq!(source_name, "preset delta");
            for name in Model::presets() {
                assert!(reason.contains(name), "{reason} lacks {name}");
            }
        }
        other => panic!("{other:?}"),
    }
    let missing = std::env::temp_dir().join("parastiff-no-such-model.toml");
    match Model::from_file(&missing) {
        Err(Error::InvalidModel {
            source_name, line, ..
        }) => assert_eq!((source_name, line), (missing.display().to_string(), None)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn from_file_reads_a_file_and_names_it_in_errors() {
    let dir = std::env::temp_dir().join(format!("parastiff-model-format-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good.toml");
    std::fs::write(&good, BASE).unwrap();
    assert_eq!(
        Model::from_file(&good).unwrap(),
        Model::from_toml_str(BASE).unwrap()
    );
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, edit("link = [0, 0, 0.5]", "link = [0, 0, 0]")).unwrap();
    let err = Model::from_file(&bad).unwrap_err();
    let message = err.to_string();
    match err {
        Error::InvalidModel {
            source_name,
            path,
            line,
            ..
        } => {
            assert_eq!(source_name, bad.display().to_string());
            assert_eq!((path.as_str(), line), ("legs[0].chain[1].link", Some(21)));
            assert!(message.starts_with(&format!(
                "{}: legs[0].chain[1].link: line 21: ",
                bad.display()
            )));
        }
        other => panic!("{other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn presets_are_listed_sorted_and_every_one_parses_and_round_trips() {
    assert_eq!(
        Model::presets(),
        ["gough-stewart", "tripteron", "tripteron-platform"]
    );
    for name in Model::presets() {
        let m = Model::preset(name).unwrap();
        let text = m.to_toml();
        let again = Model::from_toml_str(&text).unwrap();
        assert_eq!(again, m, "{name}");
        assert_eq!(again.to_toml(), text, "{name}: to_toml is stable");
        assert!(m.workspace().is_some(), "{name} has a workspace");
    }
    // Equality is on the compiled content: different presets differ.
    assert_ne!(
        Model::preset("tripteron").unwrap(),
        Model::preset("tripteron-platform").unwrap()
    );
}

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

/// Snippets a mutation may insert: syntax, odd numbers, keys of the format.
const TOKENS: &[&str] = &[
    "",
    "0",
    "-1",
    "nan",
    "inf",
    "-inf",
    "1e400",
    "1e-320",
    "99999999999999999999",
    "-0.0",
    "[",
    "]",
    "{",
    "}",
    "=",
    ",",
    "\"",
    "'",
    "\n",
    ".",
    "[[legs]]",
    "[materials.x]",
    "link",
    "joint",
    "axis",
    "axes",
    "rigid",
    "rpy",
    "seed",
    "elements",
    "[0, 0, 0]",
    "[1e308, 1e308, 1e308]",
    "\"spherical\"",
    "\"universal\"",
    "elements = 0",
    "chain = []",
    "x = 1",
    "{ link = [1, 0, 0] }",
];

/// `text` with `len` bytes at `at` replaced by `token` (positions moved to char boundaries).
fn mutate(text: &str, at: usize, len: usize, token: &str) -> String {
    let mut start = at % (text.len() + 1);
    while !text.is_char_boundary(start) {
        start -= 1;
    }
    let mut end = (start + len).min(text.len());
    while !text.is_char_boundary(end) {
        end += 1;
    }
    format!("{}{}{}", &text[..start], token, &text[end..])
}

/// Whatever the input, the reader returns; what it accepts round-trips through `to_toml`.
fn never_panics(text: &str) {
    match Model::from_toml_str(text) {
        Ok(m) => assert_eq!(Model::from_toml_str(&m.to_toml()).as_ref(), Ok(&m)),
        Err(e) => assert!(matches!(e, Error::InvalidModel { .. }), "{e:?}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn floats_are_written_exactly(a in any::<f64>(), b in any::<f64>()) {
        prop_assume!(a.is_finite() && b.is_finite());
        let text = edit("seed = [0.0, 0.0]", &format!("seed = [{a:e}, {b:e}]"));
        let m = Model::from_toml_str(&text).unwrap();
        let again = Model::from_toml_str(&m.to_toml()).unwrap();
        let bits: Vec<u64> = again.legs()[0].seed.iter().map(|v| v.to_bits()).collect();
        prop_assert_eq!(bits, vec![a.to_bits(), b.to_bits()]);
        prop_assert_eq!(again, m);
    }

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        never_panics(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn mutated_valid_files_never_panic(
        which in 0usize..4,
        edits in proptest::collection::vec((any::<usize>(), 0usize..12, 0..TOKENS.len()), 1..5),
    ) {
        let mut text = match which {
            0 => BASE.to_owned(),
            i => Model::preset(Model::presets()[i - 1]).unwrap().to_toml(),
        };
        for (at, len, token) in edits {
            text = mutate(&text, at, len, TOKENS[token]);
        }
        never_panics(&text);
    }
}

/// The ```toml blocks of `docs/model-format.md`, each with the preset it claims to be (from a
/// `<!-- preset: NAME -->` line right before it).
fn doc_blocks() -> Vec<(Option<String>, String)> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/model-format.md");
    let doc = std::fs::read_to_string(path).unwrap();
    let mut blocks = Vec::new();
    let mut claim = None;
    let mut lines = doc.lines();
    while let Some(line) = lines.next() {
        if let Some(name) = line.strip_prefix("<!-- preset: ") {
            claim = Some(name.trim_end_matches("-->").trim().to_owned());
        } else if line.trim_end() == "```toml" {
            let mut block = String::new();
            for l in lines.by_ref().take_while(|l| l.trim_end() != "```") {
                block.push_str(l);
                block.push('\n');
            }
            blocks.push((claim.take(), block));
        } else if !line.trim().is_empty() {
            claim = None;
        }
    }
    blocks
}

#[test]
fn every_toml_example_of_the_format_document_parses_and_presets_match() {
    let blocks = doc_blocks();
    assert!(blocks.len() >= 4, "the document has its examples");
    let mut shown = Vec::new();
    for (claim, block) in &blocks {
        let model = Model::from_toml_str(block)
            .unwrap_or_else(|e| panic!("example {claim:?} does not parse: {e}\n{block}"));
        if let Some(name) = claim {
            assert_eq!(model, Model::preset(name).unwrap(), "{name}");
            let file = concat!(env!("CARGO_MANIFEST_DIR"), "/src/mechanism/model/presets/");
            let text = std::fs::read_to_string(format!("{file}{name}.toml")).unwrap();
            assert_eq!(block, &text, "the document shows preset {name} verbatim");
            shown.push(name.as_str());
        }
    }
    shown.sort_unstable();
    assert_eq!(shown, Model::presets(), "every preset is documented");
}

#[test]
fn deeply_nested_input_is_an_error_not_a_crash() {
    for open in ["[", "{ a = ", "[{ b = "] {
        let close: String = open
            .chars()
            .rev()
            .filter_map(|c| match c {
                '[' => Some(']'),
                '{' => Some('}'),
                _ => None,
            })
            .collect();
        for depth in [100, 50_000] {
            let unclosed = format!("legs = {}", open.repeat(depth));
            let balanced = format!("legs = {}1{}", open.repeat(depth), close.repeat(depth));
            for text in [unclosed, balanced] {
                let result = Model::from_toml_str(&text);
                assert!(matches!(result, Err(Error::InvalidModel { .. })));
            }
        }
    }
}

#[test]
fn extreme_floats_are_written_exactly() {
    let values = [
        -0.0,
        5e-324,
        f64::MIN_POSITIVE,
        f64::MAX,
        -f64::MAX,
        1e-7,
        1e16,
        0.1 + 0.2,
    ];
    for pair in values.chunks(2) {
        let (a, b) = (pair[0], pair[1]);
        let text = edit("seed = [0.0, 0.0]", &format!("seed = [{a:e}, {b:e}]"));
        let m = Model::from_toml_str(&text).unwrap();
        let written = m.to_toml();
        let again = Model::from_toml_str(&written).unwrap();
        let bits: Vec<u64> = again.legs()[0].seed.iter().map(|v| v.to_bits()).collect();
        assert_eq!(bits, [a.to_bits(), b.to_bits()], "{written}");
    }
}

#[test]
fn the_issues_example_file_parses() {
    let text = r#"
name = "Tripteron with a triangular platform"     # optional

[materials.aluminium]                              # any number, referenced by name
young_modulus = 7.0e10                             # Pa
shear_modulus = 2.55e10                            # Pa
[sections.rod]                                     # shape = "circle" (diameter) | "tube" (diameter,
shape = "circle"                                   #   inner_diameter) | "rectangle" (width along the
diameter = 0.15                                    #   beam's local y, height along local z), m
[defaults]                                         # used by every link that names none
material = "aluminium"
section = "rod"
elements = 1                                       # beam elements per link (MSA)

[workspace]                                        # optional: default region and orientation of maps
min = [0.0, 0.0, 0.0]
max = [1.0, 1.0, 1.0]
rpy = [0.0, 0.0, 0.0]

[[legs]]
name = "Z"
base = { xyz = [0, 0, 0], rpy = [0, 0, 0] }        # the chain's first frame in the world
attach = { xyz = [-0.05, 0.0866, 0], rpy = [0, 0, 0] }  # the chain's last frame in the platform frame
seed = [0.0, -0.6, 1.2, -0.6]                      # joint values where IK starts (default: zeros)
chain = [
  { joint = "prismatic", axis = [0, 0, 1], stiffness = 1.0e6 },   # with stiffness: elastic (N/m)
  { joint = "revolute", axis = [0, 0, 1] },                       # without: passive
  { link = [0.75, 0, 0] },                         # flexible beam from the frame origin to this point
  { joint = "revolute", axis = [0, 0, 1] },
  { link = [0.75, 0, 0], section = "rod", elements = 4 },
  { joint = "revolute", axis = [0, 0, 1] },
]
"#;
    let m = Model::from_toml_str(text).unwrap();
    let leg = &m.legs()[0];
    assert_eq!(
        leg.attach.translation.vector,
        Vector3::new(-0.05, 0.0866, 0.0)
    );
    let elements: Vec<usize> = leg
        .chain
        .iter()
        .filter_map(|c| match c {
            ChainItem::Link { elements, .. } => Some(*elements),
            _ => None,
        })
        .collect();
    assert_eq!(elements, [1, 4]);
    assert_eq!(Model::from_toml_str(&m.to_toml()).unwrap(), m);
}

#[test]
fn a_links_local_frame_follows_the_documented_rule() {
    let locals = |to: &str| {
        let m = Model::from_toml_str(&edit("link = [0, 0, 0.5]", &format!("link = {to}"))).unwrap();
        match m.legs()[0].chain[1] {
            ChainItem::Link { local, .. } => local.into_inner(),
            ref other => panic!("{other:?}"),
        }
    };
    let h = std::f64::consts::FRAC_1_SQRT_2;
    // Along z: x = z, z = the current y, y = z × x = the current x.
    let cases = [
        (
            "[0, 0, 0.5]",
            [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        ),
        // Oblique in the xz-plane: z is the current z made orthogonal to the link.
        ("[1, 0, 1]", [[h, 0.0, h], [0.0, 1.0, 0.0], [-h, 0.0, h]]),
        // Along x: the identity.
        (
            "[0.75, 0, 0]",
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        ),
    ];
    for (to, [x, y, z]) in cases {
        let r = locals(to);
        for (k, want) in [x, y, z].iter().enumerate() {
            let err = (r.column(k) - Vector3::from(*want)).amax();
            assert!(err < 1e-15, "link {to}: column {k} = {:?}", r.column(k));
        }
    }
}
