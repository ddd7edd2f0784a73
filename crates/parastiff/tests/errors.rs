//! `docs/conventions.md`, "Singular and unreachable poses": singular and unreachable poses and
//! bad parameters give typed errors.

use nalgebra::Vector6;
use parastiff::{
    Error, Material, Method, MsaSolver, Section, Tripteron, TripteronParams, TwoLinkDetail,
    workspace,
};

#[test]
fn folded_legs_on_the_actuator_lines_are_singular() {
    let robot = Tripteron::default();
    // The three cube edges x=y=0 (leg Z), x=0 ∧ z=1 (leg Y), y=1 ∧ z=0 (leg X).
    for (p, leg) in [
        ([0.0, 0.0, 0.4], "Z"),
        ([0.0, 0.3, 1.0], "Y"),
        ([0.7, 1.0, 0.0], "X"),
    ] {
        for method in [
            Method::Vjm,
            Method::Msa(MsaSolver::Dense),
            Method::Msa(MsaSolver::Sparse),
        ] {
            match robot.stiffness(p, method) {
                Err(Error::Singular {
                    leg: l,
                    tolerance,
                    detail:
                        Some(TwoLinkDetail {
                            distance, sin_q2, ..
                        }),
                    ..
                }) => {
                    assert_eq!(l, leg);
                    assert!(distance < 1e-12 && sin_q2.abs() <= tolerance);
                }
                other => panic!("{p:?}: expected Singular for leg {leg}, got {other:?}"),
            }
        }
    }
}

#[test]
fn singularity_tolerance_is_honoured() {
    let p = [1e-4, 0.0, 0.5]; // |sin q₂| ≈ 1.3e-4 for leg Z
    assert!(Tripteron::default().stiffness(p, Method::Vjm).is_ok());
    let strict = Tripteron::new(TripteronParams {
        singularity_tolerance: 1e-3,
        ..Default::default()
    })
    .unwrap();
    assert!(matches!(
        strict.stiffness(p, Method::Vjm),
        Err(Error::Singular { leg, .. }) if leg == "Z"
    ));
}

#[test]
fn poses_out_of_reach_are_unreachable() {
    let short = Tripteron::new(TripteronParams {
        link_lengths: [0.5, 0.5],
        ..Default::default()
    })
    .unwrap();
    match short.stiffness([0.75, 0.75, 0.5], Method::Vjm) {
        Err(Error::Unreachable {
            leg,
            detail: Some(TwoLinkDetail {
                distance, reach, ..
            }),
            ..
        }) => {
            assert_eq!(leg, "Z");
            assert!((distance - 1.125f64.sqrt()).abs() < 1e-12 && reach == 1.0);
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
    let unequal = Tripteron::new(TripteronParams {
        link_lengths: [0.9, 0.6],
        ..Default::default()
    })
    .unwrap();
    assert!(matches!(
        unequal.stiffness([0.1, 0.1, 0.5], Method::Vjm),
        Err(Error::Unreachable { leg, detail: Some(TwoLinkDetail { inner_reach, .. }), .. })
            if leg == "Z" && (inner_reach - 0.3).abs() < 1e-12
    ));
    let msg = short
        .stiffness([0.75, 0.75, 0.5], Method::Vjm)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("leg Z") && msg.contains("1.060660"), "{msg}");
}

#[test]
fn non_finite_and_non_positive_parameters_are_rejected() {
    let d = TripteronParams::default();
    let bad = [
        TripteronParams {
            link_lengths: [0.0, 0.75],
            ..d
        },
        TripteronParams {
            link_lengths: [0.75, f64::NAN],
            ..d
        },
        TripteronParams {
            actuator_stiffness: -1e6,
            ..d
        },
        TripteronParams {
            actuator_stiffness: f64::INFINITY,
            ..d
        },
        TripteronParams {
            section: Section::SolidCircle { diameter: 0.0 },
            ..d
        },
        TripteronParams {
            section: Section::HollowCircle {
                outer: 0.1,
                inner: 0.1,
            },
            ..d
        },
        TripteronParams {
            section: Section::Rectangle {
                width: 0.1,
                height: f64::NAN,
            },
            ..d
        },
        TripteronParams {
            material: Material {
                young_modulus: -7e10,
                ..Material::ALUMINIUM
            },
            ..d
        },
        TripteronParams {
            material: Material {
                shear_modulus: f64::INFINITY,
                ..Material::ALUMINIUM
            },
            ..d
        },
        TripteronParams {
            elements_per_link: 0,
            ..d
        },
        TripteronParams {
            singularity_tolerance: f64::NAN,
            ..d
        },
    ];
    for params in bad {
        assert!(
            matches!(Tripteron::new(params), Err(Error::InvalidParameter { .. })),
            "accepted {params:?}"
        );
    }
}

#[test]
fn non_finite_poses_and_wrenches_are_rejected() {
    let robot = Tripteron::default();
    for p in [
        [f64::NAN, 0.5, 0.5],
        [0.5, f64::INFINITY, 0.5],
        [0.5, 0.5, f64::NEG_INFINITY],
    ] {
        assert!(matches!(
            robot.stiffness(p, Method::Vjm),
            Err(Error::InvalidParameter { .. })
        ));
    }
    let w = Vector6::new(f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0);
    assert!(matches!(
        robot.deflection([0.5; 3], w, Method::Vjm),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(matches!(
        robot.max_deflection([0.5; 3], -1.0, Method::Vjm),
        Err(Error::InvalidParameter { .. })
    ));
}

#[test]
fn batch_reports_failures_in_place_without_aborting() {
    let robot = Tripteron::default();
    let points = [
        [0.5, 0.5, 0.5],
        [0.0, 0.0, 0.2],
        [f64::NAN, 0.0, 0.0],
        [0.2, 0.4, 0.6],
    ];
    let out = workspace::stiffness_map(&robot, &points, Method::Msa(MsaSolver::Sparse));
    assert!(out[0].is_ok() && out[3].is_ok());
    assert!(matches!(&out[1], Err(Error::Singular { leg, .. }) if leg == "Z"));
    assert!(matches!(out[2], Err(Error::InvalidParameter { .. })));
}

#[test]
fn oversized_subdivisions_are_refused_not_aborted() {
    // Beyond MAX_ELEMENTS_PER_LINK the construction itself is refused (it used to build the
    // robot and refuse only the dense solve).
    let params = TripteronParams {
        elements_per_link: 1000,
        ..Default::default()
    };
    assert!(matches!(
        Tripteron::new(params),
        Err(Error::InvalidParameter {
            name: "elements_per_link",
            ..
        })
    ));
}
