//! Model files (issue 8 §1, §4): the presets parse and round-trip through `to_toml`; no input
//! makes the reader panic; every TOML example of `docs/model-format.md` parses; floats are
//! written exactly. Bad files: `model_format_errors`; what the presets compile to:
//! `model_presets`.

use nalgebra::Vector3;
use parastiff::{Beam, ChainItem, Error, Material, Model, Section};
use proptest::prelude::*;

/// A small valid file; the bad-file cases edit one line of it. Line numbers matter.
pub(crate) const BASE: &str = r#"name = "test"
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
pub(crate) fn edit(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "{from:?} not in BASE");
    BASE.replacen(from, to, 1)
}

/// The path, line and reason of an `InvalidModel` error (panics on anything else).
pub(crate) fn invalid(text: &str) -> (String, Option<usize>, String) {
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
