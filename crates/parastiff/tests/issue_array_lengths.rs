//! Issue 24, A6: extra array entries were dropped silently. serde reads a `[f64; 3]` from the
//! first three entries of a longer array, so `xyz`, `rpy`, `axis`, `link`, `rigid`, the
//! workspace's `min`/`max` and a universal joint's `axes` took strings or a million extra
//! entries, the model equalled the file without them and `to_toml()` dropped them. Every
//! fixed-length array now has exactly its length, or the file is an `InvalidModel` naming the
//! key path, its line and the length.

use crate::model_format::{BASE, edit, invalid};

#[test]
fn every_fixed_length_array_refuses_extra_entries() {
    let cases = [
        ("min = [0, 0, 0]", "min = [0, 0, 0, 0]", "workspace.min", 12),
        (
            "max = [1, 1, 1]",
            "max = [1, 1, 1, \"x\"]",
            "workspace.max",
            13,
        ),
        (
            "base = { xyz = [0, 0, 0], rpy = [0, 0, 0] }",
            "base = { xyz = [0, 0, 0, \"junk\"], rpy = [0, 0, 0] }",
            "legs[0].base.xyz",
            16,
        ),
        (
            "base = { xyz = [0, 0, 0], rpy = [0, 0, 0] }",
            "base = { xyz = [0, 0, 0], rpy = [0, 0, 0, 0] }",
            "legs[0].base.rpy",
            16,
        ),
        (
            "axis = [0, 0, 1],",
            "axis = [0, 0, 1, 7],",
            "legs[0].chain[0].axis",
            20,
        ),
        (
            "link = [0, 0, 0.5]",
            "link = [0, 0, 0.5, 0.5]",
            "legs[0].chain[1].link",
            21,
        ),
        (
            "axes = [[1, 0, 0], [0, 1, 0]]",
            "axes = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]",
            "legs[1].chain[0].axes",
            29,
        ),
        (
            "axes = [[1, 0, 0], [0, 1, 0]]",
            "axes = [[1, 0, 0, 0], [0, 1, 0]]",
            "legs[1].chain[0].axes[0]",
            29,
        ),
        (
            "rigid = [0, 0, 0.1], rpy = [0, 0, 0.5]",
            "rigid = [0, 0, 0.1, \"s\"], rpy = [0, 0, 0.5]",
            "legs[1].chain[1].rigid",
            30,
        ),
        (
            "rigid = [0, 0, 0.1], rpy = [0, 0, 0.5]",
            "rigid = [0, 0, 0.1], rpy = [0, 0, 0.5, 0]",
            "legs[1].chain[1].rpy",
            30,
        ),
    ];
    for (from, to, path, line) in cases {
        let (p, l, reason) = invalid(&edit(from, to));
        assert_eq!((p.as_str(), l), (path, Some(line)), "{to}: {reason}");
        assert!(reason.contains("invalid length"), "{to}: {reason}");
        assert!(reason.contains("exactly"), "{to}: {reason}");
    }
}

#[test]
fn a_million_extra_entries_are_refused_too() {
    let many = format!("xyz = [1, 0, 0{}]", ", 0".repeat(1_000_000));
    let (path, _, reason) = invalid(&edit("xyz = [1, 0, 0]", &many));
    assert_eq!(path, "legs[1].base.xyz");
    assert!(reason.contains("invalid length 1000003"), "{reason}");
}

#[test]
fn a_quaternion_has_four_entries_exactly() {
    let text = edit(
        "attach = { xyz = [0, 0, 0] }\nseed",
        "attach = { xyz = [0, 0, 0], quaternion = [1, 0, 0, 0, 0] }\nseed",
    );
    let (path, _, reason) = invalid(&text);
    assert_eq!(path, "legs[0].attach.quaternion");
    assert!(reason.contains("invalid length 5"), "{reason}");
    // The right lengths still read (the base file itself is valid).
    assert!(parastiff::Model::from_toml_str(BASE).is_ok());
}
