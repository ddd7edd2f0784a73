//! The crate's error type.

/// Everything that can go wrong in parastiff.
///
/// Every variant carries the numbers that explain it, so a caller (or the Python layer) can
/// report the leg, the distance and the limit without parsing the message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// No closure exists for a leg: the least-squares residual of its closure
    /// `base · chain(q) = T(p, R) · attach` stays above the tolerance.
    ///
    /// `residual = ‖Δp‖ / size + ‖Δθ‖` (dimensionless: the translation error in m over the
    /// model's length scale plus the rotation error in rad). The closed-form Tripteron fills
    /// `detail` with its planar numbers.
    #[error(
        "pose unreachable by leg {leg}: closure residual {residual:.3e} > tolerance {tolerance:.3e}{}",
        reach_detail(detail)
    )]
    Unreachable {
        /// Name of the leg (`"X"`, `"Y"`, `"Z"` for the Tripteron).
        leg: String,
        /// The smallest closure residual found (dimensionless, see above).
        residual: f64,
        /// The residual accepted as zero.
        tolerance: f64,
        /// The planar two-link numbers, for the closed-form Tripteron.
        detail: Option<TwoLinkDetail>,
    },
    /// A closed leg is singular: its joint twists lose rank, so the pose alone does not
    /// determine its configuration (a folded or fully stretched Tripteron leg).
    ///
    /// `measure` is scale-free: the smallest over the largest singular value of the leg's
    /// joint twists, translations divided by the model's size (for the closed-form
    /// Tripteron, `|sin q₂|`).
    #[error(
        "singular pose for leg {leg}: rank measure {measure:.3e} <= tolerance {tolerance:.3e}{}",
        reach_detail(detail)
    )]
    Singular {
        /// Name of the leg.
        leg: String,
        /// The rank measure of the closed leg's joint twists.
        measure: f64,
        /// The tolerance on `measure` that declared the leg singular.
        tolerance: f64,
        /// The planar two-link numbers, for the closed-form Tripteron.
        detail: Option<TwoLinkDetail>,
    },
    /// A parameter or input is NaN, infinite, non-positive or otherwise out of its domain.
    #[error("invalid parameter {name} = {}: {reason}", crate::error::number(*value))]
    InvalidParameter {
        /// The parameter's name (as in the API).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// A linear solve failed: the assembled structure is singular (e.g. a leg without elastic
    /// elements, or a mechanism with a non-rigid platform).
    #[error("{method}: singular system ({detail})")]
    SingularSystem {
        /// The method that failed (`"vjm"`, `"msa-dense"`, …).
        method: &'static str,
        /// What was singular.
        detail: &'static str,
    },
    /// A result failed its verification ([`crate::stiffness::verify`]): its estimated relative
    /// error (or asymmetry) exceeds the bound. The system is too ill-conditioned for the method,
    /// e.g. the LU paths of MSA near a folded leg; the chain path or VJM is accurate there.
    #[error(
        "{method}: ill-conditioned, the estimated relative error {} of the result exceeds {}; use the chain solver or VJM",
        crate::error::number(*estimate),
        crate::error::number(*bound)
    )]
    IllConditioned {
        /// The method that produced the result.
        method: &'static str,
        /// The a-posteriori estimate of `max |δK| / max |K|` (or the relative asymmetry).
        estimate: f64,
        /// The bound it exceeds.
        bound: f64,
    },
    /// A model description (file or parts) is invalid: unknown or missing key, wrong type,
    /// zero-length link, non-unit axis, unknown material, NaN, …
    ///
    /// Displayed as `SOURCE: PATH: line L: REASON`, leaving out what is not known; a TOML
    /// syntax error (which has no key path) as `SOURCE: line L, column C: REASON` followed by
    /// its `snippet`, the offending source line with carets under the offending text.
    #[error(
        "{}",
        invalid_model_message(source_name, path, *line, *column, snippet.as_deref(), reason)
    )]
    InvalidModel {
        /// Where the model came from: the file path, `preset NAME`, or empty.
        source_name: String,
        /// The key path of the offending entry, e.g. `legs[2].chain[3]`; empty for the whole
        /// model.
        path: String,
        /// The 1-based line in the file, when known.
        line: Option<usize>,
        /// The 1-based column (in characters) in that line, for TOML syntax errors.
        column: Option<usize>,
        /// For TOML syntax errors, the offending line with carets under the offending text,
        /// two lines (` 31 | x = nanx` and `    |     ^^^^`). (Boxed: it keeps `Error` small.)
        snippet: Option<Box<str>>,
        /// What is wrong, in words.
        reason: String,
    },
    /// A leg has more joint DOF than the inverse kinematics handles
    /// ([`MAX_DOF`](crate::mechanism::kinematics::ik::MAX_DOF)), refused when a model is built from
    /// parts ([`Model::from_parts`](crate::Model::from_parts)); a model file gives an
    /// [`Error::InvalidModel`] with the chain's key path and line instead, like every file
    /// problem.
    #[error("leg {leg} has {dof} joint DOF; the inverse kinematics handles at most {limit}")]
    TooManyJoints {
        /// Name of the leg.
        leg: String,
        /// Its joint DOF.
        dof: usize,
        /// The most the inverse kinematics handles.
        limit: usize,
    },
}

/// A number in `%g` style for messages: plain when it reads well (`0.15`, `8000`), otherwise
/// in scientific notation (`1e308`, `1.2345e-9`), never hundreds of digits.
pub(crate) fn number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || ((1e-4..1e6).contains(&a) && format!("{v}").len() <= 12) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// The numbers of a planar two-link (2R) leg, as the closed-form Tripteron reports them in
/// [`Error::Unreachable`] and [`Error::Singular`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoLinkDetail {
    /// Distance of the platform point from the leg's actuator line, m.
    pub distance: f64,
    /// Smallest reachable distance `|l₁ − l₂|`, m.
    pub inner_reach: f64,
    /// Largest reachable distance `l₁ + l₂`, m.
    pub reach: f64,
    /// The elbow sine `sin q₂` (NaN when the point is out of reach).
    pub sin_q2: f64,
}

/// `" (distance D m from its actuator line, reach [I, R] m, sin q2 S)"` or nothing.
fn reach_detail(detail: &Option<TwoLinkDetail>) -> String {
    match detail {
        None => String::new(),
        Some(d) => format!(
            " (distance {} m from its actuator line, reachable [{}, {}] m, sin q2 = {:.3e})",
            number(d.distance),
            number(d.inner_reach),
            number(d.reach),
            d.sin_q2
        ),
    }
}

/// `Result` with parastiff's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        })
    }
}

/// `"SOURCE: PATH: line L, column C: REASON"` (and the snippet on the next lines), leaving
/// out the parts that are not known.
fn invalid_model_message(
    source: &str,
    path: &str,
    line: Option<usize>,
    column: Option<usize>,
    snippet: Option<&str>,
    reason: &str,
) -> String {
    let mut out = String::new();
    for part in [source, path] {
        if !part.is_empty() {
            out.push_str(part);
            out.push_str(": ");
        }
    }
    match (line, column) {
        (Some(l), Some(c)) => out.push_str(&format!("line {l}, column {c}: ")),
        (Some(l), None) => out.push_str(&format!("line {l}: ")),
        (None, _) => {}
    }
    out.push_str(reason);
    if let Some(s) = snippet {
        out.push('\n');
        out.push_str(s);
    }
    out
}
