//! Regression (issue 24, A1): a platform that nothing holds was `ok`. A Tripteron with one
//! actuator passive, a Gough–Stewart platform with five legs or one passive actuator: `vjm`,
//! `vjm-fd` and `msa` returned finite deflections (4.5e47 m under 1000 N), compliances, worst
//! cases and condition numbers, the methods disagreeing by 37 orders of magnitude, because the
//! deflection path only checked that the `L D Lᵀ` pivots were positive. Now every quantity
//! derived from `K` carries an error bound from the conditioning of the equilibrated `K`
//! (`verify::held`), and an unresolved one is `Error::Unheld` (row status `singular`), naming
//! the free directions. The references are closed forms: the free twist of a Tripteron whose
//! X actuator is passive is the translation along X, exactly; that of a hexapod missing a
//! strut is the null space of the other five struts' Plücker lines at the home pose.

use parastiff::batch::{self, Outcome, RowStatus, Wrenches};
use parastiff::nalgebra::{Matrix6, SMatrix, Vector3, Vector6};
use parastiff::{Error, Method, Model, analysis, verify::held};

/// The Tripteron preset with the X leg's actuator passive (the reproducer).
fn tripteron_x_passive() -> Model {
    let text = Model::preset("tripteron").unwrap().to_toml();
    let unheld = text.replacen(", stiffness = 1000000.0", "", 1);
    assert_ne!(unheld, text, "the actuator's stiffness was found");
    Model::from_toml_str(&unheld).unwrap()
}

/// The Gough–Stewart preset's text with leg `drop` removed (0-based).
fn hexapod_without_leg(drop: usize) -> Model {
    let text = Model::preset("gough-stewart").unwrap().to_toml();
    let mut parts: Vec<&str> = text.split("[[legs]]").collect();
    assert_eq!(parts.len(), 7, "six legs");
    parts.remove(drop + 1);
    Model::from_toml_str(&parts.join("[[legs]]")).unwrap()
}

/// The Gough–Stewart preset with the actuator of leg `passive` (0-based) passive.
fn hexapod_with_passive_actuator(passive: usize) -> Model {
    let text = Model::preset("gough-stewart").unwrap().to_toml();
    let needle = ", stiffness = 20000000.0";
    let at = text.match_indices(needle).nth(passive).expect("actuator").0;
    let text = format!("{}{}", &text[..at], &text[at + needle.len()..]);
    Model::from_toml_str(&text).unwrap()
}

/// The preset's strut lines at the home pose (platform point at z = 0.8 m, no rotation):
/// `(b_i, a_i)`, the base joint and the platform joint relative to the platform point, read
/// from the preset's `base` and `attach` entries.
fn hexapod_struts() -> Vec<(Vector3<f64>, Vector3<f64>)> {
    let text = Model::preset("gough-stewart").unwrap().to_toml();
    let xyz = |s: &str, key: &str| -> Vector3<f64> {
        let at = s.find(key).unwrap() + key.len();
        let rest = &s[at..];
        let open = rest.find('[').unwrap();
        let close = rest.find(']').unwrap();
        let v: Vec<f64> = rest[open + 1..close]
            .split(',')
            .map(|x| x.trim().parse().unwrap())
            .collect();
        Vector3::new(v[0], v[1], v[2])
    };
    text.split("[[legs]]")
        .skip(1)
        .map(|leg| {
            let base = &leg[leg.find("base").unwrap()..];
            let attach = &leg[leg.find("attach").unwrap()..];
            (xyz(base, "xyz"), xyz(attach, "xyz"))
        })
        .collect()
}

/// The unit twist `[v, ω]` (at the platform point) that every strut but `missing` lets
/// free: the null space of the 5×6 matrix of rows `[uᵢ, rᵢ × uᵢ]` (the strut's elongation
/// rate `uᵢ · (v + ω × rᵢ)`), by nalgebra's SVD of the rows.
fn hexapod_free_twist(missing: usize) -> [f64; 6] {
    let p = Vector3::new(0.0, 0.0, 0.8);
    let rows: Vec<[f64; 6]> = hexapod_struts()
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != missing)
        .map(|(_, (b, a))| {
            let u = (p + a - b).normalize();
            let m = a.cross(&u);
            [u.x, u.y, u.z, m.x, m.y, m.z]
        })
        .collect();
    // A 6×6 with a zero row, so that the SVD's smallest right singular vector is the null
    // space of the five rows.
    let j = SMatrix::<f64, 6, 6>::from_fn(|r, c| if r < 5 { rows[r][c] } else { 0.0 });
    let svd = j.svd(false, true);
    let vt = svd.v_t.unwrap();
    let i = svd.singular_values.imin();
    unit(std::array::from_fn(|c| vt[(i, c)]))
}

/// `t` of norm 1 with its largest component positive (the convention of `free`).
fn unit(t: [f64; 6]) -> [f64; 6] {
    let n = t.iter().map(|x| x * x).sum::<f64>().sqrt();
    let lead = t
        .iter()
        .fold(0.0f64, |a, &x| if x.abs() > a.abs() { x } else { a });
    t.map(|x| x * lead.signum() / n)
}

fn distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// A batch quantity of one row: its values, or the row's error.
type Quantity = fn(
    &Model,
    &[[f64; 3]],
    Method,
    &mut [f64],
    &mut [u8],
    &mut dyn FnMut() -> bool,
) -> parastiff::Result<Outcome>;

fn one_row(
    robot: &Model,
    point: [f64; 3],
    method: Method,
    quantity: Quantity,
    width: usize,
) -> Result<String, Error> {
    let mut out = vec![0.0; width];
    let mut status = [0u8];
    match quantity(
        robot,
        &[point][..],
        method,
        &mut out,
        &mut status,
        &mut || false,
    )? {
        Outcome::Finished(s) => match s.first_error {
            None => Ok(format!("{out:?}")),
            Some((_, e)) => {
                assert_eq!(status[0], RowStatus::of(&e) as u8);
                Err(e)
            }
        },
        Outcome::Cancelled => unreachable!(),
    }
}

/// Every derived quantity of `robot` at `point`, by every method, is an error, and where it
/// is `Unheld` its softest free direction is `free` (to `tolerance`). Returns how many were
/// `Unheld` (the others failed earlier, with `K` itself refused).
fn assert_unheld(robot: &Model, point: [f64; 3], free: &[f64; 6], tolerance: f64) -> usize {
    let w = Vector6::new(1000.0, -300.0, 200.0, 5.0, -2.0, 1.0);
    let mut unheld = 0;
    for method in crate::common::every_method() {
        let name = method.name();
        let mut check = |what: &str, r: Result<String, Error>| match r {
            Ok(v) => panic!("{name} {what} at {point:?}: ok {v}"),
            Err(Error::Unheld {
                free: directions,
                condition,
                bound,
                limit,
                ..
            }) => {
                // The conditioning is huge, or (the LU paths) the free direction's diagonal
                // lies at the level of K's absolute error.
                let noise = held::resolution(method).relative > 0.0;
                assert!(
                    bound > limit && (condition > 1e10 || noise),
                    "{name} {what}"
                );
                let d = distance(&directions[0], free);
                assert!(d < tolerance, "{name} {what}: free {directions:?}, {d:e}");
                unheld += 1;
            }
            Err(e) => {
                // Only K itself may fail otherwise (rounding made it indefinite).
                let k = analysis::stiffness(robot, point, method);
                assert!(k.is_err(), "{name} {what}: {e} although K is ok");
            }
        };
        check(
            "deflection",
            analysis::deflection_at(robot, point, &w, method).map(|t| format!("{t:?}")),
        );
        check(
            "worst case",
            analysis::worst_case_at(robot, point, 1000.0, method).map(|t| format!("{t:?}")),
        );
        check(
            "condition number",
            analysis::condition_number_at(robot, point, method).map(|t| format!("{t:?}")),
        );
        if let Ok(k) = analysis::stiffness(robot, point, method) {
            // K itself is correct: the free twist is (to its rounding) a null vector of it.
            let t = Vector6::from(*free);
            let scale = (0..6).map(|i| k[(i, i)]).fold(0.0, f64::max);
            assert!((k * t).amax() < 1e-9 * scale, "{name}: K t = {:?}", k * t);
            // By the batch, which knows the method's resolution (the LU paths' K is accurate
            // to 1e-11 of max|K|, so its rounding-level diagonal of the free direction is
            // noise); the bare-K functions for the methods that round entry by entry.
            check(
                "compliance",
                one_row(robot, point, method, batch::compliance, 36),
            );
            check(
                "eigenvalues",
                one_row(robot, point, method, batch::eigenvalues, 6),
            );
            if held::resolution(method).relative == 0.0 {
                check(
                    "compliance",
                    analysis::compliance(&k).map(|c| format!("{c:?}")),
                );
                check(
                    "eigenvalues",
                    analysis::eigenvalues(&k).map(|l| format!("{l:?}")),
                );
                assert!(held::condition_bound(&k) > 1e10, "{name}");
            }
        }
    }
    unheld
}

#[test]
fn a_tripteron_with_a_passive_actuator_is_free_along_its_axis() {
    let robot = tripteron_x_passive();
    let x = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut unheld = 0;
    for point in [[0.5, 0.5, 0.5], [0.3, 0.7, 0.2], [0.8, 0.2, 0.6]] {
        unheld += assert_unheld(&robot, point, &x, 1e-6);
    }
    // The reproducer's vjm deflection, exactly: Unheld (not a number, not another error).
    let w = Vector6::new(1000.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let e = analysis::deflection_at(&robot, [0.5, 0.5, 0.5], &w, Method::Vjm).unwrap_err();
    assert!(
        matches!(
            e,
            Error::Unheld {
                quantity: "deflection",
                ..
            }
        ),
        "{e}"
    );
    let message = e.to_string();
    assert!(message.contains("[1, 0, 0, 0, 0, 0]"), "{message}");
    assert!(
        unheld >= 30,
        "{unheld} of 54 quantities reached the held check"
    );
}

#[test]
fn a_hexapod_missing_a_strut_is_free_along_the_others_null_space() {
    for leg in [0, 3] {
        let free = hexapod_free_twist(leg);
        for robot in [hexapod_without_leg(leg), hexapod_with_passive_actuator(leg)] {
            let unheld = assert_unheld(&robot, [0.0, 0.0, 0.8], &free, 1e-6);
            assert!(unheld >= 10, "leg {leg}: {unheld}");
        }
    }
}

/// The batch writes `singular` rows (never `ok`) with NaN values, for every quantity derived
/// from `K`, in the lanes of a block as row by row.
#[test]
fn unheld_rows_of_a_batch_are_singular() {
    let robot = tripteron_x_passive();
    let points: Vec<[f64; 3]> = (0..19)
        .map(|i| {
            let s = 0.2 + 0.03 * i as f64;
            [s, 1.0 - s, 0.5]
        })
        .collect();
    let n = points.len();
    for method in crate::common::every_method() {
        let mut status = vec![0u8; n];
        let mut out = vec![0.0; 6 * n];
        let w = Wrenches::One([1000.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let outcome = batch::deflection(
            &robot,
            &points[..],
            w,
            method,
            &mut out,
            &mut status,
            &mut || false,
        );
        let Ok(Outcome::Finished(summary)) = outcome else {
            panic!()
        };
        assert_eq!(summary.failed, n, "{}", method.name());
        assert!(out.iter().all(|v| v.is_nan()));
        for s in &status {
            assert_ne!(*s, RowStatus::Ok as u8);
        }
        let mut c = vec![0.0; 36 * n];
        batch::compliance(
            &robot,
            &points[..],
            method,
            &mut c,
            &mut status,
            &mut || false,
        )
        .unwrap();
        assert!(status.iter().all(|&s| s != RowStatus::Ok as u8));
        let mut cond = vec![0.0; n];
        batch::condition_number(
            &robot,
            &points[..],
            method,
            &mut cond,
            &mut status,
            &mut || false,
        )
        .unwrap();
        assert!(status.iter().all(|&s| s != RowStatus::Ok as u8));
    }
    // The analytic methods keep K positive definite here: their rows are `singular`.
    let mut status = vec![0u8; n];
    let mut out = vec![0.0; 6 * n];
    let w = Wrenches::One([1000.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    batch::deflection(
        &robot,
        &points[..],
        w,
        Method::Vjm,
        &mut out,
        &mut status,
        &mut || false,
    )
    .unwrap();
    assert!(
        status.iter().all(|&s| s == RowStatus::Singular as u8),
        "{status:?}"
    );
}

/// A held robot is not touched: the presets at their regular poses give every derived
/// quantity, with a bound far below the limit.
#[test]
fn held_presets_are_well_within_the_bound() {
    for (name, point) in [
        ("tripteron", [0.5, 0.5, 0.5]),
        ("tripteron-platform", [0.4, 0.6, 0.5]),
        ("gough-stewart", [0.02, -0.03, 0.8]),
    ] {
        let robot = Model::preset(name).unwrap();
        let k: Matrix6<f64> = analysis::stiffness(&robot, point, Method::Vjm).unwrap();
        let kappa = held::condition_bound(&k);
        assert!((36.0..100.0).contains(&kappa), "{name}: {kappa}");
        assert!(analysis::compliance(&k).is_ok());
        assert!(analysis::eigenvalues(&k).is_ok());
        assert!(analysis::checked_condition_number(&k).is_ok());
        assert!(analysis::worst_case_deflection(&k, 1000.0).is_ok());
    }
}
