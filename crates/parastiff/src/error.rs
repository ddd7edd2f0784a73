//! The crate's error type.

/// Everything that can go wrong in parastiff.
///
/// Every variant carries the numbers that explain it, so a caller (or the Python layer) can
/// report the leg, the distance and the limit without parsing the message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The platform point is outside the annulus a leg can reach:
    /// `distance ∉ [inner_reach, reach]`, with `reach = l₁ + l₂` and `inner_reach = |l₁ − l₂|`.
    #[error(
        "pose unreachable by leg {leg}: distance {distance:.6} m from its actuator line is outside [{inner_reach:.6}, {reach:.6}] m"
    )]
    Unreachable {
        /// Name of the leg (`"X"`, `"Y"`, `"Z"` for the Tripteron).
        leg: &'static str,
        /// Distance of the platform point from the leg's actuator line, m.
        distance: f64,
        /// Smallest reachable distance `|l₁ − l₂|`, m.
        inner_reach: f64,
        /// Largest reachable distance `l₁ + l₂`, m.
        reach: f64,
    },
    /// A leg is folded or fully stretched (`|sin q₂| ≤ tolerance`): its passive joints lose
    /// rank and the pose alone does not determine its configuration.
    #[error(
        "singular pose for leg {leg}: |sin q2| = {sin_q2:.3e} <= tolerance {tolerance:.3e} (distance {distance:.6} m from its actuator line)"
    )]
    Singular {
        /// Name of the leg.
        leg: &'static str,
        /// Distance of the platform point from the leg's actuator line, m.
        distance: f64,
        /// The elbow sine `sin q₂` found by the inverse kinematics.
        sin_q2: f64,
        /// The tolerance on `|sin q₂|` that declared the leg singular.
        tolerance: f64,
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
    /// A result failed its verification ([`crate::verify`]): its estimated relative error (or
    /// asymmetry) exceeds the bound. The system is too ill-conditioned for the method, e.g.
    /// the LU paths of MSA near a folded leg; the chain path or VJM is accurate there.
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
    #[error("{}", invalid_model_message(source_name, path, *line, reason))]
    InvalidModel {
        /// Where the model came from: the file path, `preset NAME`, or empty.
        source_name: String,
        /// The key path of the offending entry, e.g. `legs[2].chain[3]`; empty for the whole
        /// model.
        path: String,
        /// The 1-based line in the file, when known.
        line: Option<usize>,
        /// What is wrong, in words.
        reason: String,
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

/// `"SOURCE: PATH: line L: REASON"`, leaving out the parts that are not known.
fn invalid_model_message(source: &str, path: &str, line: Option<usize>, reason: &str) -> String {
    let mut out = String::new();
    for part in [source, path] {
        if !part.is_empty() {
            out.push_str(part);
            out.push_str(": ");
        }
    }
    if let Some(l) = line {
        out.push_str(&format!("line {l}: "));
    }
    out.push_str(reason);
    out
}
