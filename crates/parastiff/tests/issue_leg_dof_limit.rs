//! Regression: a leg with more joint DOF than the inverse kinematics handles was accepted.
//!
//! The IK kernels go to [`MAX_DOF`] (12) joints. A model with a 13-DOF leg was built without
//! complaint, then every pose failed with the same error. Now the model is refused when it
//! is built: from parts with [`Error::TooManyJoints`] (leg name, DOF, limit), from a file with
//! an [`Error::InvalidModel`] at the leg's chain (key path and line, like every file problem).

use nalgebra::{Unit, Vector3};
use parastiff::kinematics::ik::MAX_DOF;
use parastiff::{ChainItem, ChainJoint, Error, JointKind, LegModel, Model, Tripteron};

/// The paper's Tripteron as a model, with leg `Y` given passive revolutes about its end frame's
/// `z` (zero seed) until it has `dof` joint DOF.
fn tripteron_with_leg_dof(dof: usize) -> Vec<LegModel> {
    let model = Tripteron::default().to_model();
    let mut legs = model.legs().to_vec();
    let leg = &mut legs[1];
    while leg.dof() < dof {
        leg.chain.push(ChainItem::Joint(ChainJoint {
            kind: JointKind::Revolute,
            axis: Unit::new_normalize(Vector3::z()),
            stiffness: None,
        }));
        leg.seed.push(0.0);
    }
    legs
}

fn build(legs: Vec<LegModel>) -> parastiff::Result<Model> {
    Model::from_parts(None, legs, None, Default::default())
}

#[test]
fn a_leg_beyond_the_ik_limit_is_refused_with_its_numbers() {
    for dof in [MAX_DOF + 1, MAX_DOF + 5] {
        let err = build(tripteron_with_leg_dof(dof)).unwrap_err();
        assert_eq!(
            err,
            Error::TooManyJoints {
                leg: "Y".into(),
                dof,
                limit: MAX_DOF,
            }
        );
        let message = err.to_string();
        assert!(
            message.contains("leg Y") && message.contains(&format!("{dof} joint DOF")),
            "{message}"
        );
    }
}

#[test]
fn a_leg_at_the_ik_limit_is_built() {
    let model = build(tripteron_with_leg_dof(MAX_DOF)).unwrap();
    assert_eq!(model.legs()[1].dof(), MAX_DOF);
}

/// A one-leg model file whose chain has `joints` passive revolutes, then an actuator and a
/// link.
fn model_file(joints: usize) -> String {
    let revolutes = "  { joint = \"revolute\", axis = [0, 0, 1] },\n".repeat(joints);
    format!(
        r#"[materials.steel]
young_modulus = 2.1e11
shear_modulus = 8.1e10
[sections.rod]
shape = "circle"
diameter = 0.02
[[legs]]
name = "A"
base = {{ xyz = [0, 0, 0] }}
attach = {{ xyz = [0, 0, 0] }}
chain = [
{revolutes}  {{ joint = "prismatic", axis = [0, 0, 1], stiffness = 1e6 }},
  {{ link = [0, 0, 0.5], material = "steel", section = "rod" }},
]
"#
    )
}

#[test]
fn a_model_file_with_such_a_leg_names_the_chain_and_its_line() {
    assert_eq!(
        Model::from_toml_str(&model_file(MAX_DOF - 1))
            .unwrap()
            .legs()[0]
            .dof(),
        MAX_DOF
    );
    match Model::from_toml_str(&model_file(MAX_DOF)) {
        Err(Error::InvalidModel {
            path, line, reason, ..
        }) => {
            assert_eq!(path, "legs[0].chain");
            assert_eq!(line, Some(11), "the line of `chain = [`");
            let expected = format!("{} joint DOF", MAX_DOF + 1);
            assert!(reason.contains(&expected), "{reason}");
            assert!(reason.contains(&format!("at most {MAX_DOF}")), "{reason}");
        }
        other => panic!("{other:?}"),
    }
}
