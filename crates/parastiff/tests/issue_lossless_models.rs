//! Regression (issue 23, item 6): `Model::from_toml_str(&m.to_toml())` was not `m` for
//! `Tripteron::to_model()`: the model was built from compiled parts and described from them
//! (materials and sections from rigidities by `sqrt` and division, frames through
//! `euler_angles` → `rpy`), which lost the last bits (K differed by 1 ulp). Now the model is
//! compiled from a file of its parameters, frames as exact quaternions, and writes that file.
//!
//! For every preset and for Tripteron models with non-round parameters: the round trip is
//! equal, writes the same text again, and gives the same K bit for bit at 20 fixed regular
//! poses, VJM and every MSA solver; `to_model()`'s legs are still the closed-form robot's
//! parts bit for bit (so its K did not change).

use nalgebra::{Isometry3, Point3, Rotation3, Translation3, Vector3};
use parastiff::{
    Beam, ChainItem, ChainJoint, Elbow, JointKind, LegModel, Material, Method, Model, MsaSolver,
    Section, Tripteron, TripteronLeg, TripteronParams,
};

const METHODS: [Method; 5] = [
    Method::Vjm,
    Method::Msa(MsaSolver::Dense),
    Method::Msa(MsaSolver::Sparse),
    Method::Msa(MsaSolver::Chain),
    Method::Msa(MsaSolver::Auto),
];

/// Tripterons whose parameters have no short decimal form, on both elbow branches and with
/// every section shape.
fn odd_tripterons() -> Vec<Tripteron> {
    let material = Material {
        young_modulus: 6.9e10 + 1.0,
        shear_modulus: 2.6e10 / 3.0,
    };
    let base = TripteronParams {
        link_lengths: [0.7310000000000001, 0.6930000000000001],
        section: Section::SolidCircle {
            diameter: 0.1234567,
        },
        material,
        actuator_stiffness: 1.0e6 / 3.0,
        elbow: Elbow::Negative,
        elements_per_link: 3,
        singularity_tolerance: 1.1e-6,
    };
    let sections = [
        base.section,
        Section::HollowCircle {
            outer: 0.1234567,
            inner: 0.1 / 3.0,
        },
        Section::Rectangle {
            width: 0.07 + 1e-17,
            height: 0.1 / 7.0,
        },
    ];
    let mut out = vec![Tripteron::default()];
    for (i, section) in sections.into_iter().enumerate() {
        let elbow = if i % 2 == 0 {
            Elbow::Negative
        } else {
            Elbow::Positive
        };
        out.push(
            Tripteron::new(TripteronParams {
                section,
                elbow,
                ..base
            })
            .unwrap(),
        );
    }
    out
}

/// 20 fixed poses well inside `[lo, hi]` (regular for every model here).
fn poses(lo: [f64; 3], hi: [f64; 3]) -> Vec<Point3<f64>> {
    let t = [0.25, 0.4, 0.5, 0.6, 0.75];
    (0..20)
        .map(|i| {
            let f = [t[i % 5], t[(i / 5 + i) % 5], t[(3 * i + 1) % 5]];
            Point3::from(std::array::from_fn(|k| lo[k] + f[k] * (hi[k] - lo[k])))
        })
        .collect()
}

/// `m` round-trips through its text: equal, the same text again, and K bit for bit.
fn assert_lossless(m: &Model, what: &str) {
    let text = m.to_toml();
    let again = Model::from_toml_str(&text).unwrap_or_else(|e| panic!("{what}: {e}\n{text}"));
    assert!(again == *m, "{what}: the round trip differs\n{text}");
    assert_eq!(again.to_toml(), text, "{what}: to_toml is stable");
    let (lo, hi) = match m.workspace() {
        Some(w) => (w.min, w.max),
        None => ([0.0; 3], [1.0; 3]),
    };
    for p in poses(lo, hi) {
        for method in METHODS {
            let k = m.stiffness(p, method).unwrap();
            let k2 = again.stiffness(p, method).unwrap();
            let bits = |k: &nalgebra::Matrix6<f64>| -> Vec<u64> {
                k.iter().map(|v| v.to_bits()).collect()
            };
            assert_eq!(bits(&k), bits(&k2), "{what} at {p:?}, {method:?}");
        }
    }
}

#[test]
fn every_preset_round_trips_bit_for_bit() {
    for name in Model::presets() {
        assert_lossless(&Model::preset(name).unwrap(), name);
    }
}

#[test]
fn tripteron_models_round_trip_bit_for_bit() {
    for robot in odd_tripterons() {
        let what = format!("{:?}", robot.params());
        assert_lossless(&robot.to_model(), &what);
    }
}

/// `to_model()` as it was built before (from the robot's compiled parts, with the seeds it
/// computes): its legs, to the last bit (`{:?}` tells `-0.0` from `0.0`).
#[test]
fn to_model_legs_are_the_closed_form_parts_bit_for_bit() {
    for robot in odd_tripterons() {
        let p = robot.params();
        let model = robot.to_model();
        let joint = |kind, stiffness| {
            ChainItem::Joint(ChainJoint {
                kind,
                axis: Vector3::z_axis(),
                stiffness,
            })
        };
        let link = |l: f64| ChainItem::Link {
            to: Vector3::new(l, 0.0, 0.0),
            beam: Beam::new(l, &p.section, &p.material).unwrap(),
            elements: p.elements_per_link,
            local: Rotation3::identity(),
        };
        let parts: Vec<LegModel> = TripteronLeg::ALL
            .into_iter()
            .zip(model.legs())
            .map(|(leg, compiled)| LegModel {
                name: leg.name().to_owned(),
                base: leg.base(),
                attach: Isometry3::from_parts(Translation3::identity(), leg.base().rotation),
                seed: compiled.seed.clone(),
                chain: vec![
                    joint(JointKind::Prismatic, Some(p.actuator_stiffness)),
                    joint(JointKind::Revolute, None),
                    link(p.link_lengths[0]),
                    joint(JointKind::Revolute, None),
                    link(p.link_lengths[1]),
                    joint(JointKind::Revolute, None),
                ],
            })
            .collect();
        assert_eq!(format!("{parts:?}"), format!("{:?}", model.legs()));
        assert_eq!(
            model.ik_settings().singularity_tolerance,
            p.singularity_tolerance
        );
        assert!(model.workspace().is_none());
    }
}

/// The written file holds the parameters as given (the values a user typed).
#[test]
fn a_tripteron_file_holds_its_parameters() {
    let robot = &odd_tripterons()[1];
    let text = robot.to_model().to_toml();
    for value in [
        "0.7310000000000001",
        "0.6930000000000001",
        "0.1234567",
        "69000000001.0",
    ] {
        assert!(text.contains(value), "{value} not in\n{text}");
    }
    assert!(text.contains("quaternion = ["), "{text}");
}

/// A frame's quaternion: exact when unit to rounding, normalised within the axis tolerance,
/// refused beyond it or beside an `rpy`.
#[test]
fn frame_quaternions_are_checked() {
    let text = |frame: &str| {
        format!(
            "[[legs]]\nname = \"A\"\nbase = {frame}\nattach = {{ xyz = [0, 0, 0] }}\n\
             chain = [{{ joint = \"prismatic\", axis = [0, 0, 1] }}]\n"
        )
    };
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let m = Model::from_toml_str(&text(&format!(
        "{{ xyz = [0, 0, 0], quaternion = [{h:?}, 0, {h:?}, -0.0] }}"
    )))
    .unwrap();
    let q = m.legs()[0].base.rotation.quaternion();
    assert_eq!(
        [q.w, q.i, q.j, q.k].map(f64::to_bits),
        [h, 0.0, h, -0.0].map(f64::to_bits)
    );
    let m = Model::from_toml_str(&text(
        "{ xyz = [0, 0, 0], quaternion = [1.0000000001, 0, 0, 0] }",
    ))
    .unwrap();
    assert_eq!(m.legs()[0].base.rotation.quaternion().w, 1.0);
    for bad in [
        "{ xyz = [0, 0, 0], quaternion = [1.1, 0, 0, 0] }",
        "{ xyz = [0, 0, 0], quaternion = [0, 0, 0, 0] }",
        "{ xyz = [0, 0, 0], quaternion = [nan, 0, 0, 0] }",
        "{ xyz = [0, 0, 0], quaternion = [1, 0, 0] }",
        "{ xyz = [0, 0, 0], rpy = [0, 0, 0], quaternion = [1, 0, 0, 0] }",
    ] {
        match Model::from_toml_str(&text(bad)) {
            Err(parastiff::Error::InvalidModel { path, .. }) => {
                assert!(path.starts_with("legs[0].base"), "{bad}: {path}")
            }
            other => panic!("{bad}: {other:?}"),
        }
    }
}
