//! Bad model files (issue 8 §4): each gives `InvalidModel` with the right key path and line,
//! missing legs, unknown presets and unreadable files too.

use parastiff::{Error, Model};

use crate::model_format::{BASE, edit, invalid};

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
