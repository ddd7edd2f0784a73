//! The model file (TOML): its serde schema, parsing with key paths and lines, and writing.
//!
//! The schema mirrors `docs/model-format.md` key for key. Every table denies unknown keys, so
//! a typo is an error naming its key path. A chain item is one struct with every key optional:
//! which combination is present is checked afterwards (in `build`), which gives clearer
//! messages ("a link takes no `axis`") than serde's "data did not match any variant".
//!
//! Semantic errors found after parsing (an unknown material, a zero-length link) carry a
//! [`KeyPath`]; [`line_of`] finds that path's line in the source text through toml's spans.

use std::collections::BTreeMap;
use std::fmt;

use serde::Deserialize;

mod exact;
mod write;
use exact::{exact, exact_axes, exact_option};
pub(crate) use write::write;

/// The whole model file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ModelFile {
    pub name: Option<String>,
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialSpec>,
    #[serde(default)]
    pub sections: BTreeMap<String, SectionSpec>,
    pub defaults: Option<DefaultsSpec>,
    pub workspace: Option<WorkspaceSpec>,
    pub ik: Option<IkSpec>,
    pub legs: Vec<LegSpec>,
}

/// `[materials.NAME]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MaterialSpec {
    pub young_modulus: f64,
    pub shear_modulus: f64,
}

/// The `shape` of a `[sections.NAME]` table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum Shape {
    Circle,
    Tube,
    Rectangle,
}

impl Shape {
    fn keyword(self) -> &'static str {
        match self {
            Shape::Circle => "circle",
            Shape::Tube => "tube",
            Shape::Rectangle => "rectangle",
        }
    }
}

/// `[sections.NAME]`: which dimensions are required depends on `shape` (checked in `build`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SectionSpec {
    pub shape: Shape,
    pub diameter: Option<f64>,
    pub inner_diameter: Option<f64>,
    pub width: Option<f64>,
    pub height: Option<f64>,
}

/// `[defaults]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DefaultsSpec {
    pub material: Option<String>,
    pub section: Option<String>,
    /// Signed, so that a negative count gets this crate's message rather than serde's.
    pub elements: Option<i64>,
}

/// `[workspace]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct WorkspaceSpec {
    #[serde(deserialize_with = "exact")]
    pub min: [f64; 3],
    #[serde(deserialize_with = "exact")]
    pub max: [f64; 3],
    #[serde(default, deserialize_with = "exact_option")]
    pub rpy: Option<[f64; 3]>,
}

/// `[ik]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct IkSpec {
    pub tolerance: Option<f64>,
    pub singularity_tolerance: Option<f64>,
}

/// `base = { .. }` and `attach = { .. }`: a rotation by `rpy` or by an exact unit
/// `quaternion` (`[w, x, y, z]`), not both (checked in `build`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct FrameSpec {
    #[serde(deserialize_with = "exact")]
    pub xyz: [f64; 3],
    #[serde(default, deserialize_with = "exact_option")]
    pub rpy: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "exact_option")]
    pub quaternion: Option<[f64; 4]>,
}

/// One `[[legs]]` entry.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LegSpec {
    pub name: String,
    pub base: FrameSpec,
    pub attach: FrameSpec,
    pub seed: Option<Vec<f64>>,
    pub chain: Vec<ChainItemSpec>,
}

/// The `joint = ".."` keyword of a chain item.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum JointType {
    Prismatic,
    Revolute,
    Universal,
    Spherical,
}

impl JointType {
    pub(crate) fn keyword(self) -> &'static str {
        match self {
            JointType::Prismatic => "prismatic",
            JointType::Revolute => "revolute",
            JointType::Universal => "universal",
            JointType::Spherical => "spherical",
        }
    }
}

/// One chain item, every key optional; `build` checks that exactly one of `joint`, `link`,
/// `rigid` is present with only the keys that kind takes.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ChainItemSpec {
    pub joint: Option<JointType>,
    #[serde(default, deserialize_with = "exact_option")]
    pub axis: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "exact_axes")]
    pub axes: Option<[[f64; 3]; 2]>,
    pub stiffness: Option<f64>,
    #[serde(default, deserialize_with = "exact_option")]
    pub link: Option<[f64; 3]>,
    pub section: Option<String>,
    pub material: Option<String>,
    pub elements: Option<i64>,
    #[serde(default, deserialize_with = "exact_option")]
    pub rigid: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "exact_option")]
    pub rpy: Option<[f64; 3]>,
}

/// One step of a key path: a table key or an array index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Segment {
    Key(String),
    Index(usize),
}

/// A key path into the file, displayed as `legs[2].chain[3].link`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub(crate) struct KeyPath(pub Vec<Segment>);

impl KeyPath {
    /// This path extended by a key.
    pub fn key(&self, key: &str) -> KeyPath {
        let mut out = self.clone();
        out.0.push(Segment::Key(key.to_owned()));
        out
    }

    /// This path extended by an index.
    pub fn index(&self, index: usize) -> KeyPath {
        let mut out = self.clone();
        out.0.push(Segment::Index(index));
        out
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, segment) in self.0.iter().enumerate() {
            match segment {
                Segment::Key(k) if i == 0 => f.write_str(k)?,
                Segment::Key(k) => write!(f, ".{k}")?,
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// A parse failure: the key path (possibly empty), the line if known, and the message; a
/// syntax error (which has no key path) also has its column and the source line with a caret.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ParseFailure {
    pub path: KeyPath,
    pub line: Option<usize>,
    pub column: Option<usize>,
    pub snippet: Option<String>,
    pub reason: String,
}

/// Parses `text` into the schema. Syntax errors, type errors, unknown and missing keys all
/// come back with the key path serde was at and toml's line; syntax errors also with the
/// column and the offending line ([`Excerpt`]).
pub(crate) fn parse(text: &str) -> Result<ModelFile, ParseFailure> {
    let deserializer = toml::Deserializer::parse(text).map_err(|e| {
        let at = e.span().map(|s| Excerpt::new(text, s));
        ParseFailure {
            path: KeyPath::default(),
            line: at.as_ref().map(|a| a.line),
            column: at.as_ref().map(|a| a.column),
            snippet: at.map(|a| a.snippet),
            reason: e.message().trim_end().to_owned(),
        }
    })?;
    serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let mut path = convert_path(e.path());
        let inner = e.into_inner();
        let reason = inner.message().to_owned();
        // serde_path_to_error ends the path at the offending key itself; the issue's form
        // names the table that holds it: `legs[2].chain[3]: unknown field "lenght"`.
        if reason.starts_with("unknown field") {
            path.0.pop();
        }
        let line = inner
            .span()
            .map(|s| line_at(text, s.start))
            .or_else(|| line_of(text, &path));
        ParseFailure {
            path,
            line,
            column: None,
            snippet: None,
            reason,
        }
    })
}

/// Where a byte span of the source is: its 1-based line and column (in characters) and the
/// source line with carets under the span (at least one), e.g. at line 3, column 17:
///
/// ```text
///  3 | young_modulus = nanx
///    |                 ^^^^
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Excerpt {
    pub line: usize,
    pub column: usize,
    pub snippet: String,
}

impl Excerpt {
    pub fn new(text: &str, span: std::ops::Range<usize>) -> Excerpt {
        let mut start = span.start.min(text.len());
        while !text.is_char_boundary(start) {
            start -= 1;
        }
        let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
        let source_line = text[line_start..line_end].trim_end_matches('\r');
        let before = &text[line_start..start];
        let end = span.end.clamp(start, line_end); // the carets stop at the end of the line
        let marked = text.get(start..end).map_or(0, |s| s.chars().count());
        let line = line_at(text, start);
        let number = line.to_string();
        let gutter = " ".repeat(number.len());
        // Tabs stay tabs under the text, so the carets line up in any terminal.
        let pad: String = before
            .chars()
            .map(|c| if c == '\t' { '\t' } else { ' ' })
            .collect();
        let snippet = format!(
            " {number} | {source_line}\n {gutter} | {pad}{}",
            "^".repeat(marked.max(1))
        );
        Excerpt {
            line,
            column: before.chars().count() + 1,
            snippet,
        }
    }
}

fn convert_path(path: &serde_path_to_error::Path) -> KeyPath {
    use serde_path_to_error::Segment as S;
    KeyPath(
        path.iter()
            .filter_map(|s| match s {
                S::Seq { index } => Some(Segment::Index(*index)),
                S::Map { key } | S::Enum { variant: key } => Some(Segment::Key(key.clone())),
                S::Unknown => None,
            })
            .collect(),
    )
}

/// The 1-based line of byte `offset` in `text`.
fn line_at(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// The line of the value at `path` in `text` (or of its deepest existing ancestor), from
/// toml's spans; `None` when the text does not parse or the path leads nowhere.
pub(crate) fn line_of(text: &str, path: &KeyPath) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let root = DeTable::parse(text).ok()?;
    let mut span = root.span();
    let mut value: Option<&DeValue<'_>> = None;
    let mut table: Option<&DeTable<'_>> = Some(root.get_ref());
    for segment in &path.0 {
        let next = match (segment, table, value) {
            (Segment::Key(k), Some(t), _) => t
                .iter()
                .find(|(key, _)| key.get_ref().as_ref() == k.as_str())
                .map(|(_, v)| v),
            (Segment::Index(i), _, Some(DeValue::Array(a))) => a.get(*i),
            _ => None,
        };
        let Some(next) = next else { break };
        if !next.span().is_empty() {
            span = next.span();
        }
        value = Some(next.get_ref());
        table = match next.get_ref() {
            DeValue::Table(t) => Some(t),
            _ => None,
        };
    }
    Some(line_at(text, span.start))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model text with `bad` as one of its lines, and that line's 1-based number.
    fn text_with(bad: &str) -> (String, usize) {
        let lines = [
            "name = \"t\"",
            "",
            "[materials.steel]",
            bad,
            "shear_modulus = 8e10",
        ];
        let line = lines.iter().position(|l| *l == bad).unwrap() + 1;
        (lines.join("\n") + "\n", line)
    }

    #[test]
    fn a_syntax_error_has_line_column_and_the_line_with_a_caret() {
        let bad = "young_modulus = nanx";
        let (text, line) = text_with(bad);
        let f = parse(&text).unwrap_err();
        let column = bad.find("nan").unwrap() + 1;
        assert_eq!((f.line, f.column), (Some(line), Some(column)), "{f:?}");
        assert!(f.path.0.is_empty(), "{f:?}");
        let snippet = f.snippet.as_deref().unwrap();
        let rows: Vec<&str> = snippet.lines().collect();
        assert_eq!(rows.len(), 2, "{snippet}");
        assert_eq!(rows[0], format!(" {line} | {bad}"));
        // The first caret sits under the column, in the same layout as the line above.
        let caret = rows[1].find('^').unwrap();
        assert_eq!(
            caret,
            rows[0].find(" | ").unwrap() + 3 + column - 1,
            "{snippet}"
        );
        assert!(rows[1][caret..].chars().all(|c| c == '^'), "{snippet}");
        assert!(!f.reason.is_empty() && !f.reason.contains('\n'), "{f:?}");
    }

    #[test]
    fn the_error_message_renders_line_column_and_snippet() {
        let bad = "young_modulus = [1.0,";
        let (text, line) = text_with(bad);
        let err = crate::Model::from_toml_str(&text).unwrap_err();
        let crate::Error::InvalidModel {
            ref path,
            line: Some(l),
            column: Some(c),
            snippet: Some(ref snippet),
            ref reason,
            ..
        } = err
        else {
            panic!("expected an InvalidModel with a column and a snippet, got {err:?}");
        };
        assert!(path.is_empty());
        let message = err.to_string();
        let (head, rest) = message.split_once('\n').unwrap();
        assert_eq!(head, format!("line {l}, column {c}: {reason}"));
        assert_eq!(rest, &**snippet);
        assert!(l >= line, "{message}");
    }

    #[test]
    fn columns_count_characters_and_tabs_stay_tabs() {
        let text = "a = 1\n\tb = \"é\" é\n";
        let at = text.rfind('é').unwrap();
        let e = Excerpt::new(text, at..at + 'é'.len_utf8());
        assert_eq!((e.line, e.column), (2, 10));
        assert_eq!(e.snippet, " 2 | \tb = \"é\" é\n   | \t        ^");
        // A span at the very end of the text points after the last line.
        let e = Excerpt::new("a = [", 5..5);
        assert_eq!((e.line, e.column), (1, 6));
        assert_eq!(e.snippet, " 1 | a = [\n   |      ^");
    }

    #[test]
    fn errors_with_a_key_path_keep_their_one_line_form() {
        let (text, line) = text_with("young_modulus = \"oops\"");
        let f = parse(&text).unwrap_err();
        assert_eq!(
            (f.line, f.column, f.snippet.as_deref()),
            (Some(line), None, None)
        );
        assert_eq!(f.path.to_string(), "materials.steel.young_modulus");
    }
}
