//! The crate's error type.

use crate::method::{Method, MsaSolver};

/// Everything that can go wrong in parastiff.
///
/// Every variant carries the numbers that explain it, so a caller (or the Python layer) can
/// report the leg, the distance and the limit without parsing the message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// No closure exists for a leg: the least-squares residual of its closure
    /// `base · chain(q) = T(p, R) · attach` stays above the tolerance. The numerical IK
    /// searches the seed's branch only ([`crate::kinematics::ik`]): a pose that only another
    /// branch closes, or that the seed's branch reaches only through a fold, is unreachable.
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
    #[error("{}: singular system ({detail})", solve_name(*method))]
    SingularSystem {
        /// The method that failed, or `None` for the solve of a quantity derived from a
        /// given `K` (a deflection or compliance; named `"deflection"`).
        method: Option<Method>,
        /// What was singular.
        detail: &'static str,
    },
    /// A result failed its verification ([`crate::stiffness::verify`]): its estimated relative
    /// error (or asymmetry) exceeds the bound. The system is too ill-conditioned for the method,
    /// e.g. the LU paths of MSA near a folded leg; the chain path or VJM is accurate there.
    #[error(
        "{}: ill-conditioned, the estimated relative error {} of the result exceeds {}; {}",
        method.name(),
        crate::error::number(*estimate),
        crate::error::number(*bound),
        ill_conditioned_hint(*method)
    )]
    IllConditioned {
        /// The method that produced the result.
        method: Method,
        /// The a-posteriori estimate of the result's relative error: `max |δK| / max |K|`
        /// (or the relative asymmetry), or for a leg's condensation the largest entry's
        /// error relative to its own scale `√(K_rr K_cc)`, bounded a priori or measured
        /// against the leg's dense LU (`stiffness/msa/confirm.rs`).
        estimate: f64,
        /// The bound it exceeds.
        bound: f64,
    },
    /// The legs do not hold the platform, or hold it too weakly for `quantity` (a compliance,
    /// deflection, worst case, eigenvalue or condition number) to be resolved in double
    /// precision: its error bound from `K`'s conditioning exceeds `limit`
    /// ([`crate::stiffness::verify::held`]). A passive actuator, a missing leg, an actuator of
    /// 1e-30 N/m. `free` names the free (or nearly free) directions as unit twists
    /// `[vx, vy, vz, ωx, ωy, ωz]`, softest first. A batch row with this error is
    /// [`RowStatus::Singular`](crate::batch::RowStatus::Singular): a singularity of the
    /// mechanism, which no method or solver resolves.
    #[error(
        "{quantity}: the legs do not hold the platform (or too weakly to resolve in double precision): \
         condition bound {} of the equilibrated stiffness, error bound {} > {}; free direction{} \
         (unit twists [vx, vy, vz, wx, wy, wz]): {}",
        crate::error::number(*condition),
        crate::error::number(*bound),
        crate::error::number(*limit),
        if free.len() == 1 { "" } else { "s" },
        twists(free)
    )]
    Unheld {
        /// What was refused (`"deflection"`, `"compliance"`, `"worst case"`, `"eigenvalues"`,
        /// `"condition number"`, or the method whose `K` is singular to within its rounding).
        quantity: &'static str,
        /// The condition measure of the bound: `κ̄ = 6 Σ Kᵢᵢ (K⁻¹)ᵢᵢ` of the equilibrated `K`,
        /// or `cond₂(K)` for the eigenvalues and the condition number (∞ when `K` is not
        /// positive definite).
        condition: f64,
        /// The error bound (relative) that exceeds `limit`.
        bound: f64,
        /// The largest error bound returned.
        limit: f64,
        /// The free directions as unit twists, softest first. (Boxed: it keeps `Error` small.)
        free: Box<[[f64; 6]]>,
    },
    /// A bug of parastiff, not of the input: a buffer of the wrong length handed between its
    /// own layers, a row asked of a block that does not hold it, … A batch row with it is
    /// [`RowStatus::Failed`](crate::batch::RowStatus::Failed), never `invalid`; Python raises
    /// `InternalError`. Please report it.
    #[error("internal error of parastiff ({detail}); please report it")]
    Internal {
        /// What went wrong.
        detail: &'static str,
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
    /// A large buffer could not be allocated: the memory (or the address space, under
    /// `ulimit -v`) left is too small for `bytes` more. The solvers of the aggregated MSA
    /// system (dense and sparse LU) allocate their matrices, factors and scratch fallibly, and
    /// a batch its chunks, and return this instead of letting the process abort. It is not a
    /// property of a pose: a batch stops at the first row that meets it and returns it as the
    /// batch's error, whatever the row policy (so no row gets a status for it;
    /// [`RowStatus::of`] calls it [`RowStatus::Failed`]). Python raises `OutOfMemoryError`, a
    /// `MemoryError`; the CLI prints it and exits with 1.
    ///
    /// [`RowStatus::of`]: crate::batch::RowStatus::of
    /// [`RowStatus::Failed`]: crate::batch::RowStatus::Failed
    #[error(
        "out of memory: {}could not allocate {} for {what}{}; {}",
        method.map_or(String::new(), |m| format!("{} ", m.name())),
        bytes.map_or_else(|| "the memory".to_owned(), crate::error::bytes),
        bytes.map_or_else(String::new, |n| format!(" ({n} bytes)")),
        out_of_memory_hint(*method)
    )]
    OutOfMemory {
        /// The method whose solve asked for the memory, or `None` for a batch's own buffers.
        method: Option<Method>,
        /// The bytes asked for by the allocation that failed; `None` for one of faer's own
        /// inside a sparse factorisation, which does not report its size.
        bytes: Option<usize>,
        /// What the memory was for.
        what: &'static str,
    },
}

/// A size in bytes for messages, in decimal units: `"415.3 MB"`, `"512 bytes"`.
pub(crate) fn bytes(n: usize) -> String {
    const UNITS: [&str; 6] = ["kB", "MB", "GB", "TB", "PB", "EB"];
    if n < 1000 {
        return format!("{n} bytes");
    }
    let mut v = n as f64 / 1000.0;
    let mut unit = UNITS[0];
    for u in &UNITS[1..] {
        if v < 1000.0 {
            break;
        }
        v /= 1000.0;
        unit = u;
    }
    format!("{v:.1} {unit}")
}

/// What to do about an [`Error::OutOfMemory`] of `method`: the LU paths of MSA have the chain
/// solver, which condenses a leg node by node on the stack.
fn out_of_memory_hint(method: Option<Method>) -> &'static str {
    match method {
        Some(Method::Msa(MsaSolver::Dense)) => {
            "free memory, or use the sparse or chain solver (solver=\"chain\" needs no matrix)"
        }
        Some(Method::Msa(MsaSolver::Sparse)) => {
            "free memory, or use the chain solver (solver=\"chain\" needs no matrix)"
        }
        _ => "free memory, or ask for fewer points",
    }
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

/// What to do about an [`Error::IllConditioned`] result of `method`: only alternatives that
/// exist and are more accurate. The LU paths of MSA have the chain solver and VJM; finite
/// differences have the analytic VJM; the analytic VJM and the chain condensation (which
/// `msa` with the automatic solver is, for serial legs) are the round-off accurate
/// formulations themselves and the reference of the LU paths, so no other method does better
/// (an LU result is refused with its reference's error, named msa-chain).
fn ill_conditioned_hint(method: Method) -> &'static str {
    match method {
        Method::Msa(MsaSolver::Dense | MsaSolver::Sparse) => {
            "use the chain solver (solver=\"chain\") or VJM"
        }
        Method::VjmFiniteDifference => "use the analytic VJM (method=\"vjm\")",
        _ => {
            "no other method does better: every method is checked against this leg's serial \
             condensation (the leg is too ill-conditioned: check its stiffnesses and sections)"
        }
    }
}

/// The name of a failed solve: its method's, or `"deflection"` for a quantity's own solve.
pub(crate) fn solve_name(method: Option<Method>) -> &'static str {
    method.map_or("deflection", Method::name)
}

/// Twists as `[1, 0, 0, 0, 0, 0]`, four decimals, `; `-separated (`none` for none).
fn twists(free: &[[f64; 6]]) -> String {
    if free.is_empty() {
        return "none".to_owned();
    }
    let one = |t: &[f64; 6]| {
        let parts: Vec<String> = t
            .iter()
            .map(|&v| {
                let s = format!("{v:.4}");
                let s = s.trim_end_matches('0').trim_end_matches('.');
                if s == "-0" {
                    "0".to_owned()
                } else {
                    s.to_owned()
                }
            })
            .collect();
        format!("[{}]", parts.join(", "))
    };
    free.iter().map(one).collect::<Vec<_>>().join("; ")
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
