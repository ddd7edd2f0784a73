//! Regression (issue 24, A4 and B): an ill-conditioned but valid robot gave `ok` numbers that
//! were wrong: one actuator at 1e-30 N/m gave a compliance with `|K·C − I|` up to 7e4. Every
//! quantity derived from `K` now carries the error bound `ROUNDING · κ̄` of the equilibrated
//! `K` (`verify::held`); past `DERIVED_BOUND` it is refused. And an ill-conditioned result's
//! message suggested "the chain solver or VJM" to a user of the chain solver: it now names
//! only alternatives that exist.
//!
//! The references: a Tripteron leg is a spring of the actuator's stiffness `k` in series with
//! the leg's links, so `C_xx(k) = 1/k + c` with `c` independent of `k` (the links' part); the
//! equilibrated residual `D (K C − I) D⁻¹` of every returned compliance is within its bound.

use parastiff::nalgebra::{Matrix6, Vector6};
use parastiff::{Error, Method, Model, MsaSolver, analysis, verify::held};

use crate::common::Lcg;

/// The Tripteron preset with its three actuators at `k` (N/m), in the order X, Y, Z.
fn tripteron(k: [f64; 3]) -> Model {
    let mut text = Model::preset("tripteron").unwrap().to_toml();
    for (i, k) in k.iter().enumerate() {
        let needle = "stiffness = 1000000.0";
        // The first actuator left at the preset's value is leg `i`'s.
        let at = text.find(needle).unwrap_or_else(|| panic!("{i}"));
        text = format!(
            "{}stiffness = {k:e}{}",
            &text[..at],
            &text[at + needle.len()..]
        );
    }
    assert!(!text.contains("stiffness = 1000000.0"));
    Model::from_toml_str(&text).unwrap()
}

/// `max |D (K C − I) D⁻¹|`, `D = diag(Kᵢᵢ)^{1/2}`: the residual of `C` relative to the
/// equilibrated `K`, the quantity the bound is stated for.
fn equilibrated_residual(k: &Matrix6<f64>, c: &Matrix6<f64>) -> f64 {
    let r = k * c - Matrix6::identity();
    let mut worst = 0.0f64;
    for i in 0..6 {
        for j in 0..6 {
            worst = worst.max(r[(i, j)].abs() * (k[(j, j)] / k[(i, i)]).sqrt());
        }
    }
    worst
}

const METHODS: [Method; 3] = [
    Method::Vjm,
    Method::Msa(MsaSolver::Chain),
    Method::Msa(MsaSolver::Dense),
];

/// All actuators at `k` from 1e6 down to 1e-12 N/m: the Tripteron's equilibrated `K` stays
/// perfectly conditioned (the translations decouple from the rotations), so every compliance
/// is returned, and it is the series spring `1/k + c` to within its bound.
#[test]
fn soft_actuators_give_the_series_spring_within_the_bound() {
    let point = [0.5, 0.5, 0.5];
    for method in [Method::Vjm, Method::Msa(MsaSolver::Chain)] {
        // The links' part `c`, where it is resolved to 1e-13 (k = 1 N/m: c·k ≈ 2e-7).
        let k1 = analysis::stiffness(&tripteron([1.0; 3]), point, method).unwrap();
        let c_links = analysis::compliance(&k1).unwrap()[(0, 0)] - 1.0;
        assert!(c_links > 1e-8 && c_links < 1e-6, "{c_links:e}");
        for e in -12..=6 {
            let k = 10f64.powi(e);
            let stiffness = analysis::stiffness(&tripteron([k; 3]), point, method).unwrap();
            let c = analysis::compliance(&stiffness).unwrap();
            let bound = held::compliance_bound(held::condition_bound(&stiffness));
            assert!(bound < 1e-12, "k = {k:e}: bound {bound:e}");
            let want = 1.0 / k + c_links;
            let err = (c[(0, 0)] - want).abs() / want;
            // The reference's own rounding (c measured to ~1e-9 relative at k = 1).
            let reference = 1e-9 * c_links / want + 4.0 * f64::EPSILON;
            assert!(
                err <= bound + reference,
                "{} k = {k:e}: {err:e} > {bound:e}",
                method.name()
            );
            assert!(equilibrated_residual(&stiffness, &c) <= bound);
        }
    }
}

/// One actuator at 1e-30 N/m: held, physically, 36 orders of magnitude more weakly along X
/// than along the others, which double precision cannot resolve. No method returns `ok`
/// for a derived quantity; where the leg condensation accepts the leg, the refusal is
/// `Unheld` with the free direction X.
#[test]
fn an_actuator_of_1e_minus_30_is_not_resolved() {
    let robot = tripteron([1e-30, 1e6, 1e6]);
    let w = Vector6::new(1000.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut unheld, mut refused) = (0, 0);
    for method in crate::common::every_method() {
        for point in [[0.5, 0.5, 0.5], [0.2, 0.7, 0.4]] {
            let results = [
                analysis::deflection_at(&robot, point, &w, method).map(|_| ()),
                analysis::worst_case_at(&robot, point, 1000.0, method).map(|_| ()),
                analysis::condition_number_at(&robot, point, method).map(|_| ()),
            ];
            for r in results {
                match r {
                    Ok(()) => panic!("{} at {point:?}: ok", method.name()),
                    Err(Error::Unheld { free, .. }) => {
                        assert!((free[0][0] - 1.0).abs() < 1e-6, "{free:?}");
                        unheld += 1;
                    }
                    // The leg condensation itself refuses the 1e-30 leg.
                    Err(Error::IllConditioned { .. }) => refused += 1,
                    Err(e) => panic!("{}: {e}", method.name()),
                }
            }
            if let Ok(k) = analysis::stiffness(&robot, point, method) {
                assert!(matches!(
                    analysis::compliance(&k),
                    Err(Error::Unheld { .. })
                ));
            }
        }
    }
    assert_eq!(unheld + refused, 36);
}

/// The property: over random actuator stiffnesses from 1e-30 to 1e8 N/m per leg and random
/// poses, no returned compliance has an equilibrated residual above its stated bound, and no
/// returned deflection differs from `C w` by more than the bound (in the equilibrated norm);
/// both outcomes occur.
#[test]
fn no_returned_compliance_exceeds_its_bound() {
    let mut rng = Lcg(24);
    let (mut returned, mut refused) = (0, 0);
    for _ in 0..80 {
        let ks = [0, 1, 2].map(|_| 10f64.powf(-30.0 + 38.0 * rng.next_f64()));
        let robot = tripteron(ks);
        let p = rng.point(0.2, 0.8);
        let point = [p.x, p.y, p.z];
        for method in METHODS {
            let Ok(k) = analysis::stiffness(&robot, point, method) else {
                refused += 1;
                continue;
            };
            match analysis::compliance(&k) {
                Ok(c) => {
                    let bound = held::compliance_bound(held::condition_bound(&k));
                    assert!(bound <= held::DERIVED_BOUND);
                    let r = equilibrated_residual(&k, &c);
                    assert!(
                        r <= bound,
                        "{ks:?} {}: residual {r:e} > {bound:e}",
                        method.name()
                    );
                    let w = Vector6::new(1.0, -2.0, 0.5, 0.1, 0.3, -0.2);
                    let t = analysis::deflection(&k, &w).unwrap();
                    let d = Vector6::from_fn(|i, _| k[(i, i)].sqrt());
                    let want = c * w;
                    let err = (t - want).component_mul(&d).norm() / want.component_mul(&d).norm();
                    assert!(err <= 2.0 * bound, "{ks:?}: deflection {err:e} > {bound:e}");
                    returned += 1;
                }
                Err(Error::Unheld { .. }) => {
                    assert!(analysis::deflection(&k, &Vector6::repeat(1.0)).is_err());
                    refused += 1;
                }
                Err(e) => panic!("{e}"),
            }
        }
    }
    // Hexapods with struts from 1e-30 to 1e8 N/m: a soft strut couples translations and
    // rotations, and the equilibrated K's conditioning decides.
    let mut unheld = 0;
    let text = Model::preset("gough-stewart").unwrap().to_toml();
    for _ in 0..40 {
        let mut t = text.clone();
        for _ in 0..6 {
            let k = 10f64.powf(-30.0 + 38.0 * rng.next_f64());
            let needle = "stiffness = 20000000.0";
            let at = t.find(needle).unwrap();
            t = format!("{}stiffness = {k:e}{}", &t[..at], &t[at + needle.len()..]);
        }
        let robot = Model::from_toml_str(&t).unwrap();
        let point = [0.05 * rng.next_signed(), 0.05 * rng.next_signed(), 0.8];
        for method in METHODS {
            let Ok(k) = analysis::stiffness(&robot, point, method) else {
                continue;
            };
            match analysis::compliance(&k) {
                Ok(c) => {
                    let bound = held::compliance_bound(held::condition_bound(&k));
                    let r = equilibrated_residual(&k, &c);
                    assert!(
                        r <= bound,
                        "hexapod {}: residual {r:e} > {bound:e}",
                        method.name()
                    );
                    returned += 1;
                }
                Err(Error::Unheld { .. }) => unheld += 1,
                Err(e) => panic!("{e}"),
            }
        }
    }
    assert!(
        returned > 60 && refused > 5 && unheld > 5,
        "{returned} returned, {refused} refused, {unheld} unheld"
    );
}

/// Issue 24, B: "use the chain solver or VJM" was said to users of the chain solver and VJM.
#[test]
fn ill_conditioned_messages_suggest_only_alternatives_that_exist() {
    let error = |method| Error::IllConditioned {
        method,
        estimate: 2e-11,
        bound: 1e-11,
    };
    for method in [
        Method::Vjm,
        Method::Msa(MsaSolver::Auto),
        Method::Msa(MsaSolver::Chain),
    ] {
        let m = error(method).to_string();
        assert!(!m.contains("use the chain solver"), "{m}");
        assert!(m.contains("no other method"), "{m}");
    }
    for method in [
        Method::Msa(MsaSolver::Dense),
        Method::Msa(MsaSolver::Sparse),
    ] {
        let m = error(method).to_string();
        assert!(m.contains("chain solver") && m.contains("VJM"), "{m}");
    }
    let fd = error(Method::VjmFiniteDifference).to_string();
    assert!(
        fd.starts_with("vjm-fd: ") && fd.contains("analytic VJM"),
        "{fd}"
    );
    // And from a real leg: every actuator at 1e-30 N/m, refused by the leg condensation.
    let robot = tripteron([1e-30; 3]);
    for method in [Method::Vjm, Method::Msa(MsaSolver::Chain)] {
        let e = analysis::stiffness(&robot, [0.5, 0.5, 0.5], method).unwrap_err();
        let m = e.to_string();
        assert!(matches!(e, Error::IllConditioned { .. }), "{m}");
        assert!(!m.contains("use the chain solver"), "{m}");
    }
}
