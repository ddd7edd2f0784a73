//! A model leg judged "sound by construction" skips the full `PosedLeg::validate` at each pose.
//! The per-item tolerance once allowed each of up to 1000 chain items to be 1e-12 off unit,
//! and those errors add up along the chain: 998 rigid offsets whose quaternions were each
//! 0.99e-12 off gave a beam rotation 2e-9 from orthonormal, past `validate`'s 1e-9. The leg
//! was accepted without its check in release builds (and a debug assertion panicked).

use parastiff::nalgebra::{
    Isometry3, Quaternion, Rotation3, Translation3, Unit, UnitQuaternion, Vector3,
};
use parastiff::section::Section;
use parastiff::{
    Beam, ChainItem, ChainJoint, Error, IkSettings, JointKind, LegModel, Material, Method, Model,
};

/// A leg of `n` rigid offsets each rotating by a quaternion `deviation` off unit norm², then
/// a prismatic joint and a 1 m beam.
fn leg(n: usize, deviation: f64) -> LegModel {
    let w = (1.0f64 + deviation).sqrt();
    let q = UnitQuaternion::new_unchecked(Quaternion::new(w, 0.0, 0.0, 0.0));
    let mut chain: Vec<ChainItem> = (0..n)
        .map(|_| ChainItem::Rigid(Isometry3::from_parts(Translation3::identity(), q)))
        .collect();
    chain.push(ChainItem::Joint(ChainJoint {
        kind: JointKind::Prismatic,
        axis: Unit::new_normalize(Vector3::x()),
        stiffness: Some(1e6),
    }));
    let beam = Beam::new(
        1.0,
        &Section::SolidCircle { diameter: 0.05 },
        &Material::STEEL,
    )
    .unwrap();
    chain.push(ChainItem::Link {
        to: Vector3::x(),
        beam,
        elements: 1,
        local: Rotation3::identity(),
    });
    LegModel {
        name: "a".into(),
        base: Isometry3::identity(),
        attach: Isometry3::identity(),
        seed: vec![0.0],
        chain,
    }
}

#[test]
fn accumulated_item_errors_do_not_skip_the_validation() {
    let pose = Isometry3::translation(1.2, 0.0, 0.0);
    let model = Model::from_parts(None, vec![leg(998, 0.99e-12)], None, IkSettings::default())
        .expect("the model builds");
    // Whatever path posing takes, a posed leg that is returned passes the full validation,
    // and an invalid one is refused with the validation's error.
    match model.posed_legs(pose) {
        Ok(legs) => assert_eq!(legs[0].validate(), Ok(())),
        Err(e) => assert!(matches!(e, Error::InvalidModel { .. }), "{e:?}"),
    }
    // And the stiffness is refused rather than computed from an unchecked leg.
    if model.posed_legs(pose).is_err() {
        assert!(model.stiffness(pose, Method::Vjm).is_err());
    }
}

#[test]
fn a_clean_long_leg_still_poses() {
    // The same leg with exact unit quaternions is valid: the stricter tolerance refuses no
    // sound leg.
    let pose = Isometry3::translation(1.2, 0.0, 0.0);
    let model = Model::from_parts(None, vec![leg(998, 0.0)], None, IkSettings::default())
        .expect("the model builds");
    let legs = model.posed_legs(pose).expect("posed");
    assert_eq!(legs[0].validate(), Ok(()));
}
