//! Issue 10, items 5, 6 and 9 (core side): hostile sizes and magnitudes crashed, hung or
//! failed late with a misleading message.
//!
//! 5. `elements_per_link = 2^62` with the dense or sparse solver panicked (`col <
//!    self.ncols()`: the size computation overflowed), `10^8` sparse panicked on an
//!    `AllocError`.
//! 6. `2^62` with the chain solver looped (practically) forever.
//! 9. `diameter = 1e308`, `1e-308`, `width = 1e308` constructed, then failed at the first
//!    solve with "leg compliance is not positive definite"; numbers in messages were
//!    printed with up to 300 digits.
//!
//! Now the subdivision is capped ([`parastiff::msa::MAX_ELEMENTS_PER_LINK`]) at construction
//! and in every solver (for hand-built legs), sizes are computed saturating, and the
//! parameters' derived properties are validated at construction.

use std::time::Instant;

use parastiff::msa::{self, MAX_ELEMENTS_PER_LINK};
use parastiff::{
    Element, Error, Material, Method, MsaSolver, Section, Tripteron, TripteronParams, analysis,
};

const SOLVERS: [MsaSolver; 4] = [
    MsaSolver::Dense,
    MsaSolver::Sparse,
    MsaSolver::Chain,
    MsaSolver::Auto,
];

fn refused(n: usize) -> bool {
    matches!(
        Tripteron::new(TripteronParams {
            elements_per_link: n,
            ..Default::default()
        }),
        Err(Error::InvalidParameter {
            name: "elements_per_link",
            ..
        })
    )
}

#[test]
fn huge_subdivisions_are_refused_at_construction() {
    for n in [MAX_ELEMENTS_PER_LINK + 1, 100_000_000, 1 << 62, usize::MAX] {
        assert!(refused(n), "elements_per_link = {n} accepted");
    }
    assert!(!refused(MAX_ELEMENTS_PER_LINK));
}

#[test]
fn hand_built_legs_with_huge_subdivisions_are_refused_by_every_solver() {
    let robot = Tripteron::default();
    let mut legs = robot.posed_legs([0.5; 3]).unwrap();
    for leg in &mut legs {
        for e in &mut leg.elements {
            if let Element::Beam(b) = e {
                b.elements = 1 << 62;
            }
        }
    }
    assert!(msa::system_size(&legs[0]) >= usize::MAX - 6); // saturates, no overflow
    let start = Instant::now();
    for solver in SOLVERS {
        let leg = msa::leg_stiffness(&legs[0], solver);
        let all = analysis::stiffness_of_legs(&legs, Method::Msa(solver));
        for r in [leg, all] {
            assert!(
                matches!(
                    r,
                    Err(Error::InvalidParameter {
                        name: "elements_per_link",
                        ..
                    })
                ),
                "{solver:?}: {r:?}"
            );
        }
    }
    assert!(
        start.elapsed().as_secs_f64() < 1.0,
        "took {:?}",
        start.elapsed()
    );
}

/// The reason an `elements_per_link` error gives, which must name the limit.
fn subdivision_reason(r: parastiff::Result<impl std::fmt::Debug>) -> &'static str {
    match r {
        Err(Error::InvalidParameter {
            name: "elements_per_link",
            reason,
            ..
        }) => reason,
        other => panic!("{other:?}"),
    }
}

/// The limit is formatted from [`MAX_ELEMENTS_PER_LINK`] into every message (they hard-coded
/// "(30)": changing the constant would have left them stating the old limit).
#[test]
fn subdivision_messages_state_the_limit_constant() {
    let limit = format!("MAX_ELEMENTS_PER_LINK ({MAX_ELEMENTS_PER_LINK})");
    let mut leg = Tripteron::default()
        .posed_legs([0.5; 3])
        .unwrap()
        .swap_remove(0);
    for e in &mut leg.elements {
        if let Element::Beam(b) = e {
            b.elements = MAX_ELEMENTS_PER_LINK + 1;
        }
    }
    for solver in SOLVERS {
        let reason = subdivision_reason(msa::leg_stiffness(&leg, solver));
        assert!(reason.contains(&limit), "{solver:?}: {reason}");
    }
    let params = TripteronParams {
        elements_per_link: MAX_ELEMENTS_PER_LINK + 1,
        ..Default::default()
    };
    let reason = subdivision_reason(Tripteron::new(params));
    assert!(reason.contains(&limit), "Tripteron::new: {reason}");
}

fn construction_error(params: TripteronParams) -> Error {
    Tripteron::new(params).expect_err("constructed")
}

#[test]
fn extreme_sections_fail_at_construction_naming_the_parameter() {
    let d = TripteronParams::default();
    let cases = [
        (
            Section::SolidCircle { diameter: 1e308 },
            "diameter",
            "1e308",
        ),
        (
            Section::SolidCircle { diameter: 1e-308 },
            "diameter",
            "1e-308",
        ),
        (
            Section::SolidCircle { diameter: 1e-80 },
            "diameter",
            "1e-80",
        ),
        (
            Section::Rectangle {
                width: 1e308,
                height: 0.1,
            },
            "width",
            "1e308",
        ),
        (
            Section::Rectangle {
                width: 0.1,
                height: 1e-200,
            },
            "height",
            "1e-200",
        ),
        (
            Section::HollowCircle {
                outer: 1e200,
                inner: 1.0,
            },
            "outer_diameter",
            "1e200",
        ),
    ];
    for (section, name, shown) in cases {
        let e = construction_error(TripteronParams { section, ..d });
        let Error::InvalidParameter { name: got, .. } = e else {
            panic!("{section:?}: {e}")
        };
        assert_eq!(got, name, "{section:?}");
        let message = e.to_string();
        assert!(message.contains(shown) && message.len() < 200, "{message}");
    }
}

#[test]
fn extreme_moduli_and_lengths_fail_at_construction() {
    let d = TripteronParams::default();
    let soft = Material {
        young_modulus: 1e-308,
        shear_modulus: 1e-308,
    };
    for (params, name) in [
        (
            TripteronParams {
                material: soft,
                ..d
            },
            "young_modulus",
        ),
        (
            TripteronParams {
                link_lengths: [1e-120, 0.75],
                ..d
            },
            "length",
        ),
        (
            TripteronParams {
                link_lengths: [1e120, 0.75],
                ..d
            },
            "length",
        ),
    ] {
        let e = construction_error(params);
        assert!(
            matches!(e, Error::InvalidParameter { name: n, .. } if n == name),
            "{params:?}: {e}"
        );
        assert!(e.to_string().len() < 200, "{e}");
    }
}

#[test]
fn numbers_in_messages_are_short() {
    let e = Error::InvalidParameter {
        name: "x",
        value: 1e-308,
        reason: "r",
    };
    assert_eq!(e.to_string(), "invalid parameter x = 1e-308: r");
    let e = Error::InvalidParameter {
        name: "x",
        value: 0.15,
        reason: "r",
    };
    assert_eq!(e.to_string(), "invalid parameter x = 0.15: r");
    let e = Error::IllConditioned {
        method: parastiff::Method::Msa(parastiff::MsaSolver::Dense),
        estimate: 1.234_567_890_123e-5,
        bound: 1e-11,
    };
    let m = e.to_string();
    assert!(
        m.contains("1.234567890123e-5") && m.contains("1e-11"),
        "{m}"
    );
}
