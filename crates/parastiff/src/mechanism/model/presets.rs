//! The shipped model presets: model files compiled into the crate (`include_str!`), written
//! by `scripts/generate_presets.py` and documented in `docs/model-format.md`.

/// The preset names, sorted (what [`Model::presets`](super::Model::presets) returns).
pub(crate) const NAMES: [&str; 3] = ["gough-stewart", "tripteron", "tripteron-platform"];

/// The text of the preset `name`, if there is one.
pub(crate) fn text(name: &str) -> Option<&'static str> {
    match name {
        "gough-stewart" => Some(include_str!("presets/gough-stewart.toml")),
        "tripteron" => Some(include_str!("presets/tripteron.toml")),
        "tripteron-platform" => Some(include_str!("presets/tripteron-platform.toml")),
        _ => None,
    }
}
