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
