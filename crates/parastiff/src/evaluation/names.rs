//! The one table of method and solver names, shared by the bindings, the CLI and the benches.
//!
//! Every front end parses `method=` / `solver=` through [`method_from_names`] and lists the
//! accepted names from [`METHODS`] and [`SOLVERS`], so a new solver is added here once.
//! `"msa"` without a solver means [`MsaSolver::default()`], whatever the core's default is.

use std::fmt;

use crate::method::{Method, MsaSolver};

/// The accepted `method=` names, in the order they are documented.
pub const METHODS: &[&str] = &[
    "vjm",
    "msa",
    "vjm-fd",
    "msa-dense",
    "msa-sparse",
    "msa-chain",
];

/// The accepted `solver=` names (only with `method="msa"`), each with its solver.
pub const SOLVERS: &[(&str, MsaSolver)] = &[
    ("auto", MsaSolver::Auto),
    ("dense", MsaSolver::Dense),
    ("sparse", MsaSolver::Sparse),
    ("chain", MsaSolver::Chain),
];

/// An unknown or inconsistent `method=` / `solver=` name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NameError {
    /// The argument at fault: `"method"` or `"solver"`.
    pub name: &'static str,
    /// The name that was given.
    pub value: String,
    /// What the argument must be.
    pub reason: String,
}

impl fmt::Display for NameError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid parameter {} = {:?}: {}",
            self.name, self.value, self.reason
        )
    }
}

impl std::error::Error for NameError {}

/// `"a", "b" or "c"`.
fn quoted_list<'a>(names: impl Iterator<Item = &'a str>) -> String {
    let quoted: Vec<String> = names.map(|n| format!("\"{n}\"")).collect();
    match quoted.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}

/// The solver called `name`.
///
/// # Example
/// ```
/// use parastiff::{MsaSolver, names};
/// assert_eq!(names::solver_from_name("sparse"), Ok(MsaSolver::Sparse));
/// assert!(names::solver_from_name("qr").is_err());
/// ```
pub fn solver_from_name(name: &str) -> Result<MsaSolver, NameError> {
    SOLVERS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, s)| *s)
        .ok_or_else(|| NameError {
            name: "solver",
            value: name.to_owned(),
            reason: format!("must be {}", quoted_list(SOLVERS.iter().map(|(n, _)| *n))),
        })
}

/// The name of `solver` in [`SOLVERS`].
pub fn solver_name(solver: MsaSolver) -> &'static str {
    SOLVERS
        .iter()
        .find(|(_, s)| *s == solver)
        .map_or("unknown", |(n, _)| n)
}

/// The [`Method`] named by `method` and the optional `solver`.
///
/// `solver` is only allowed with an MSA method; with `"msa-<solver>"` it must repeat the
/// implied solver. `"msa"` alone is MSA with [`MsaSolver::default()`].
///
/// # Example
/// ```
/// use parastiff::{Method, MsaSolver, names::method_from_names};
/// assert_eq!(method_from_names("vjm", None), Ok(Method::Vjm));
/// assert_eq!(method_from_names("msa", None), Ok(Method::Msa(MsaSolver::default())));
/// assert_eq!(method_from_names("msa-chain", Some("chain")), Ok(Method::Msa(MsaSolver::Chain)));
/// assert!(method_from_names("vjm", Some("dense")).is_err());
/// assert!(method_from_names("msa-dense", Some("sparse")).is_err());
/// assert!(method_from_names("fem", None).is_err());
/// ```
pub fn method_from_names(method: &str, solver: Option<&str>) -> Result<Method, NameError> {
    let no_solver = |m: Method| match solver {
        None => Ok(m),
        Some(s) => Err(NameError {
            name: "solver",
            value: s.to_owned(),
            reason: format!("must be omitted unless method=\"msa\" (got method={method:?})"),
        }),
    };
    match method {
        "vjm" => no_solver(Method::Vjm),
        "vjm-fd" => no_solver(Method::VjmFiniteDifference),
        "msa" => Ok(Method::Msa(
            solver.map_or(Ok(MsaSolver::default()), solver_from_name)?,
        )),
        _ if METHODS.contains(&method) && method.starts_with("msa-") => {
            let implied = &method["msa-".len()..];
            match solver {
                Some(s) if s != implied => Err(NameError {
                    name: "solver",
                    value: s.to_owned(),
                    reason: format!("must match method={method:?} or be omitted"),
                }),
                _ => Ok(Method::Msa(solver_from_name(implied)?)),
            }
        }
        other => Err(NameError {
            name: "method",
            value: other.to_owned(),
            reason: format!("must be {}", quoted_list(METHODS.iter().copied())),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_method_parses() {
        for m in METHODS {
            assert!(method_from_names(m, None).is_ok(), "{m}");
        }
        for (s, solver) in SOLVERS {
            assert_eq!(method_from_names("msa", Some(s)), Ok(Method::Msa(*solver)));
            assert_eq!(solver_name(*solver), *s);
        }
        assert_eq!(
            solver_name(MsaSolver::default()),
            "auto",
            "\"msa\" alone is the default"
        );
    }

    #[test]
    fn every_msa_method_names_a_listed_solver() {
        for m in METHODS.iter().filter(|m| m.starts_with("msa-")) {
            let Ok(Method::Msa(s)) = method_from_names(m, None) else {
                panic!("{m} is not MSA");
            };
            assert_eq!(format!("msa-{}", solver_name(s)), *m);
        }
    }

    #[test]
    fn errors_list_the_choices() {
        let e = method_from_names("fem", None).unwrap_err();
        assert_eq!(e.name, "method");
        assert!(e.reason.contains("\"vjm\", ") && e.reason.ends_with("or \"msa-chain\""));
        let e = solver_from_name("qr").unwrap_err();
        assert_eq!(
            e.reason,
            "must be \"auto\", \"dense\", \"sparse\" or \"chain\""
        );
    }
}
