//! Writing a [`ModelFile`] as TOML: the inverse of [`super::parse`], exact for every float.

use std::fmt::Write as _;

use super::{ChainItemSpec, FrameSpec, LegSpec, ModelFile};

/// Writes `file` as TOML that parses back to an equal `ModelFile`: floats in Rust's shortest
/// round-trip form, chain items as inline tables, one line each.
pub(crate) fn write(file: &ModelFile) -> String {
    let mut out = String::new();
    if let Some(name) = &file.name {
        let _ = writeln!(out, "name = {}\n", string(name));
    }
    for (name, m) in &file.materials {
        let _ = writeln!(out, "[materials.{}]", key(name));
        let _ = writeln!(out, "young_modulus = {}", float(m.young_modulus));
        let _ = writeln!(out, "shear_modulus = {}\n", float(m.shear_modulus));
    }
    for (name, s) in &file.sections {
        let _ = writeln!(out, "[sections.{}]", key(name));
        let _ = writeln!(out, "shape = {}", string(s.shape.keyword()));
        let dims = [
            ("diameter", s.diameter),
            ("inner_diameter", s.inner_diameter),
            ("width", s.width),
            ("height", s.height),
        ];
        for (k, v) in dims {
            if let Some(v) = v {
                let _ = writeln!(out, "{k} = {}", float(v));
            }
        }
        out.push('\n');
    }
    if let Some(d) = &file.defaults {
        out.push_str("[defaults]\n");
        push_opt(&mut out, "material", d.material.as_deref().map(string));
        push_opt(&mut out, "section", d.section.as_deref().map(string));
        push_opt(&mut out, "elements", d.elements.map(|n| n.to_string()));
        out.push('\n');
    }
    if let Some(w) = &file.workspace {
        out.push_str("[workspace]\n");
        let _ = writeln!(out, "min = {}", vector(&w.min));
        let _ = writeln!(out, "max = {}", vector(&w.max));
        push_opt(&mut out, "rpy", w.rpy.as_ref().map(vector));
        out.push('\n');
    }
    if let Some(ik) = &file.ik {
        out.push_str("[ik]\n");
        push_opt(&mut out, "tolerance", ik.tolerance.map(float));
        let singular = ik.singularity_tolerance.map(float);
        push_opt(&mut out, "singularity_tolerance", singular);
        out.push('\n');
    }
    for leg in &file.legs {
        write_leg(&mut out, leg);
    }
    out
}

fn write_leg(out: &mut String, leg: &LegSpec) {
    out.push_str("[[legs]]\n");
    let _ = writeln!(out, "name = {}", string(&leg.name));
    let _ = writeln!(out, "base = {}", frame(&leg.base));
    let _ = writeln!(out, "attach = {}", frame(&leg.attach));
    if let Some(seed) = &leg.seed {
        let values: Vec<String> = seed.iter().map(|&v| float(v)).collect();
        let _ = writeln!(out, "seed = [{}]", values.join(", "));
    }
    out.push_str("chain = [\n");
    for item in &leg.chain {
        let _ = writeln!(out, "  {},", chain_item(item));
    }
    out.push_str("]\n\n");
}

fn push_opt(out: &mut String, k: &str, value: Option<String>) {
    if let Some(v) = value {
        let _ = writeln!(out, "{k} = {v}");
    }
}

fn chain_item(item: &ChainItemSpec) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut put = |k: &str, v: Option<String>| {
        if let Some(v) = v {
            parts.push(format!("{k} = {v}"));
        }
    };
    put("joint", item.joint.map(|j| string(j.keyword())));
    put("axis", item.axis.as_ref().map(vector));
    put(
        "axes",
        item.axes
            .as_ref()
            .map(|[a, b]| format!("[{}, {}]", vector(a), vector(b))),
    );
    put("stiffness", item.stiffness.map(float));
    put("link", item.link.as_ref().map(vector));
    put("rigid", item.rigid.as_ref().map(vector));
    put("rpy", item.rpy.as_ref().map(vector));
    put("section", item.section.as_deref().map(string));
    put("material", item.material.as_deref().map(string));
    put("elements", item.elements.map(|n| n.to_string()));
    format!("{{ {} }}", parts.join(", "))
}

fn frame(f: &FrameSpec) -> String {
    let mut out = format!("{{ xyz = {}", vector(&f.xyz));
    if let Some(rpy) = &f.rpy {
        let _ = write!(out, ", rpy = {}", vector(rpy));
    }
    if let Some(q) = &f.quaternion {
        let values: Vec<String> = q.iter().map(|&v| float(v)).collect();
        let _ = write!(out, ", quaternion = [{}]", values.join(", "));
    }
    out.push_str(" }");
    out
}

fn vector(v: &[f64; 3]) -> String {
    format!("[{}, {}, {}]", float(v[0]), float(v[1]), float(v[2]))
}

/// A TOML float that parses back to exactly `v`: Rust's `{:?}` is the shortest round-trip
/// decimal (`0.75`, `1000000.0`, `1e-7`), all valid TOML floats; non-finite values (never in
/// a valid model) use TOML's own spelling.
fn float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{v:?}")
    }
}

/// A TOML basic string.
fn string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 || c as u32 == 0x7f => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A TOML key: bare when it can be, quoted otherwise.
fn key(k: &str) -> String {
    let bare = !k.is_empty()
        && k.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-');
    if bare { k.to_owned() } else { string(k) }
}
