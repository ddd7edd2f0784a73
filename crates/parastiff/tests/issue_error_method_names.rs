//! Regression: an error names the method the caller asked for.
//!
//! The LU paths of MSA (`msa-dense`, `msa-sparse`) check their result against the chain
//! condensation of the same leg, computed first. When that reference failed (a singular or
//! ill-conditioned leg), its error came out as it was, naming `msa-chain`, a method the
//! caller never asked for. It now names the requested LU path and keeps the cause.

use parastiff::{Element, Error, Method, MsaSolver, PosedLeg, Tripteron, analysis, msa};

/// The legs of the paper's robot at the cube centre, with the bending rigidity of leg X's
/// first beam made negative (`Beam`'s fields are public, so `Beam::new`'s checks can be
/// bypassed): every formulation must refuse it.
fn legs_with_a_negative_beam() -> Vec<PosedLeg> {
    let mut legs = Tripteron::default().posed_legs([0.5, 0.5, 0.5]).unwrap();
    let beam = legs[0]
        .elements
        .iter_mut()
        .find_map(|e| match e {
            Element::Beam(b) => Some(b),
            _ => None,
        })
        .expect("leg X has a beam");
    beam.beam.rigidity.ei_y = -beam.beam.rigidity.ei_y;
    legs
}

/// The method an error is reported under (typed: `Error` carries the `Method`), by name, for
/// the two kinds a failed solve gives.
fn method_of(error: &Error) -> Option<&'static str> {
    match error {
        Error::SingularSystem {
            method: Some(method),
            ..
        }
        | Error::IllConditioned { method, .. } => Some(method.name()),
        _ => None,
    }
}

#[test]
fn a_failing_chain_reference_is_reported_under_the_requested_lu_path() {
    let legs = legs_with_a_negative_beam();
    for (solver, name) in [
        (MsaSolver::Dense, "msa-dense"),
        (MsaSolver::Sparse, "msa-sparse"),
        (MsaSolver::Chain, "msa-chain"),
    ] {
        let leg = msa::leg_stiffness(&legs[0], solver).unwrap_err();
        assert_eq!(method_of(&leg), Some(name), "{solver:?}: {leg}");
        assert!(leg.to_string().starts_with(name), "{leg}");
        let estimated = msa::leg_stiffness_estimated(&legs[0], solver).unwrap_err();
        assert_eq!(estimated, leg, "{solver:?}");
        let all = analysis::stiffness_of_legs(&legs, Method::Msa(solver)).unwrap_err();
        assert_eq!(method_of(&all), Some(name), "{solver:?}: {all}");
    }
}

#[test]
fn the_cause_of_the_reference_failure_is_kept() {
    let legs = legs_with_a_negative_beam();
    let chain = msa::leg_stiffness(&legs[0], MsaSolver::Chain).unwrap_err();
    let dense = msa::leg_stiffness(&legs[0], MsaSolver::Dense).unwrap_err();
    match (chain, dense) {
        (Error::SingularSystem { detail: a, .. }, Error::SingularSystem { detail: b, .. }) => {
            assert_eq!(a, b)
        }
        (
            Error::IllConditioned {
                estimate: a,
                bound: x,
                ..
            },
            Error::IllConditioned {
                estimate: b,
                bound: y,
                ..
            },
        ) => assert_eq!((a, x), (b, y)),
        (a, b) => panic!("different kinds: {a:?} vs {b:?}"),
    }
}
