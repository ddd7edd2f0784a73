//! The choice of stiffness method and MSA solver, named by every layer.
//!
//! A kernel takes the [`Method`] it runs as, to name itself in errors and to pick its
//! verification bound; only the evaluation layer (`crate::evaluation`) dispatches on it.

/// Which stiffness model to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
pub enum Method {
    /// Virtual Joint Modelling with analytic Jacobians (the fast default).
    #[default]
    Vjm,
    /// VJM with finite-difference Jacobians of eq. 9 (the paper's way; for verification).
    VjmFiniteDifference,
    /// Matrix Structural Analysis with the given solver.
    Msa(MsaSolver),
}

impl Method {
    /// A short stable name: `"vjm"`, `"vjm-fd"`, `"msa"` (the automatic solver),
    /// `"msa-dense"`, `"msa-sparse"`, `"msa-chain"`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Vjm => "vjm",
            Method::VjmFiniteDifference => "vjm-fd",
            Method::Msa(MsaSolver::Dense) => "msa-dense",
            Method::Msa(MsaSolver::Sparse) => "msa-sparse",
            Method::Msa(MsaSolver::Chain) => "msa-chain",
            Method::Msa(_) => "msa",
        }
    }
}

/// The linear solver MSA uses for `A⁻¹ B`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
pub enum MsaSolver {
    /// The paper's faithful aggregated system (eq. 38) with a dense LU with partial pivoting
    /// (faer), `O(m³)` in the system size `m`. Accurate to ~1e-13 relative at ordinary poses
    /// with up to ~30 elements per link (2.3e-11 at 100); near a folded or stretched leg
    /// (`|sin q₂| ≲ 1e-2`) the result is rejected with
    /// [`Error::IllConditioned`](crate::Error::IllConditioned).
    Dense,
    /// The paper's faithful aggregated system with a sparse LU (faer), symbolic analysis
    /// reused across poses with the same leg structure. Same accuracy as [`MsaSolver::Dense`].
    Sparse,
    /// Serial-chain condensation (node-by-node block elimination, module `msa::chain`):
    /// the fastest path, `O(N)` on the stack; round-off accurate at any pose the IK accepts
    /// and any subdivision; equal to the LU paths where those are accurate.
    Chain,
    /// The default: the fastest exact path, today always [`MsaSolver::Chain`] (every posed
    /// leg is a serial chain).
    #[default]
    Auto,
}

impl MsaSolver {
    /// The solver [`MsaSolver::Auto`] stands for (legs are serial chains: the chain path).
    pub(crate) fn resolved(self) -> Self {
        match self {
            MsaSolver::Auto => MsaSolver::Chain,
            other => other,
        }
    }
}
