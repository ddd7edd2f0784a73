//! The batch machinery against the per-pose core API and closed properties.

use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::{Isometry3, Matrix6, UnitQuaternion, Vector6};
use parastiff::batch::{self, Outcome, RowStatus, Summary, Wrenches};
use parastiff::{
    Error, Mechanism, Method, MsaSolver, PosedLeg, Tripteron, TripteronParams, analysis, workspace,
};

fn points(n: usize) -> Vec<[f64; 3]> {
    // A deterministic spread over the interior of the cube, plus the failing kinds of rows.
    let mut p: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let t = i as f64 + 0.5;
            [
                0.05 + 0.9 * (t * 0.618_034).fract(),
                0.05 + 0.9 * (t * 0.414_214).fract(),
                0.05 + 0.9 * (t * 0.732_051).fract(),
            ]
        })
        .collect();
    p.extend([[0.0, 0.0, 0.3], [f64::NAN, 0.5, 0.5], [3.0, 3.0, 3.0]]);
    p
}

fn finished(o: Outcome) -> Summary {
    match o {
        Outcome::Finished(s) => s,
        Outcome::Cancelled => panic!("not cancelled"),
    }
}

fn matrix(row: &[f64]) -> Matrix6<f64> {
    Matrix6::from_row_slice(row)
}

#[test]
fn stiffness_rows_equal_the_per_pose_api_and_status_names_the_failure() {
    let robot = Tripteron::default();
    let pts = points(300);
    for method in [Method::Vjm, Method::Msa(MsaSolver::Chain)] {
        let mut out = vec![0.0; 36 * pts.len()];
        let mut status = vec![9; pts.len()];
        let s = finished(
            batch::stiffness(&robot, &pts, method, &mut out, &mut status, &mut || false).unwrap(),
        );
        for (i, p) in pts.iter().enumerate() {
            let row = &out[36 * i..36 * (i + 1)];
            match robot.stiffness(*p, method) {
                Ok(k) => {
                    assert_eq!(status[i], RowStatus::Ok as u8);
                    assert_eq!(matrix(row), k, "row {i}");
                }
                Err(e) => {
                    assert_eq!(RowStatus::from_code(status[i]), Some(RowStatus::of(&e)));
                    assert!(row.iter().all(|v| v.is_nan()));
                }
            }
        }
        let n = pts.len();
        assert_eq!(
            &status[n - 3..],
            &[2, 3, 1],
            "singular, invalid, unreachable"
        );
        assert_eq!(s.failed, 3);
        assert!(matches!(s.first_error, Some((i, Error::Singular { .. })) if i == n - 3));
    }
}

#[test]
fn compliance_inverts_and_eigenvalues_are_the_spectrum() {
    let robot = Tripteron::default();
    let pts = points(40);
    let n = pts.len();
    let (mut k, mut c, mut l) = (vec![0.0; 36 * n], vec![0.0; 36 * n], vec![0.0; 6 * n]);
    let mut st = vec![0; n];
    let m = Method::Vjm;
    finished(batch::stiffness(&robot, &pts, m, &mut k, &mut st, &mut || false).unwrap());
    finished(batch::compliance(&robot, &pts, m, &mut c, &mut st, &mut || false).unwrap());
    finished(batch::eigenvalues(&robot, &pts, m, &mut l, &mut st, &mut || false).unwrap());
    for i in 0..n - 3 {
        let (k, c) = (matrix(&k[36 * i..][..36]), matrix(&c[36 * i..][..36]));
        assert!((c * k - Matrix6::identity()).amax() < 1e-9, "row {i}");
        let lam = &l[6 * i..6 * (i + 1)];
        assert!(lam.windows(2).all(|w| w[0] <= w[1]));
        // Trace and determinant are independent of the eigen-solver.
        let trace: f64 = lam.iter().sum();
        assert!((trace - k.trace()).abs() < 1e-12 * trace);
        let det: f64 = lam.iter().product();
        assert!((det / k.determinant() - 1.0).abs() < 1e-8);
    }
}

#[test]
fn deflection_one_pose_many_wrenches_solves_k() {
    let robot = Tripteron::default();
    let p = [[0.4, 0.6, 0.5]];
    let ws: Vec<[f64; 6]> = (0..100)
        .map(|i| std::array::from_fn(|j| ((i * 6 + j) as f64).sin() * 1e3))
        .collect();
    let mut t = vec![0.0; 6 * ws.len()];
    let mut st = vec![0; ws.len()];
    let s = finished(
        batch::deflection(
            &robot,
            &p,
            Wrenches::PerRow(&ws),
            Method::Vjm,
            &mut t,
            &mut st,
            &mut || false,
        )
        .unwrap(),
    );
    assert_eq!(s.failed, 0);
    let k = robot.stiffness(p[0], Method::Vjm).unwrap();
    for (w, t) in ws.iter().zip(t.chunks(6)) {
        let r = k * Vector6::from_column_slice(t) - Vector6::from(*w);
        assert!(r.amax() < 1e-9 * Vector6::from(*w).amax());
    }
    // Mismatched row counts are an error, not a panic.
    let two = [[0.5; 3], [0.4; 3]];
    let r = batch::deflection(
        &robot,
        &two,
        Wrenches::PerRow(&ws),
        Method::Vjm,
        &mut t,
        &mut st,
        &mut || false,
    );
    assert!(matches!(r, Err(Error::InvalidParameter { .. })));
}

#[test]
fn worst_case_matches_the_analysis_of_each_k() {
    let robot = Tripteron::default();
    let pts = points(50);
    let n = pts.len();
    let (mut d, mut dir, mut st) = (vec![0.0; n], vec![0.0; 3 * n], vec![0; n]);
    let mut twist = vec![0.0; 6 * n];
    finished(
        batch::worst_case(
            &robot,
            &pts,
            1000.0,
            Method::Vjm,
            batch::WorstCaseOut {
                deflection: &mut d,
                direction: Some(&mut dir),
                twist: Some(&mut twist),
            },
            &mut st,
            &mut || false,
        )
        .unwrap(),
    );
    for i in 0..n - 3 {
        let k = robot.stiffness(pts[i], Method::Vjm).unwrap();
        let c = analysis::compliance(&k).unwrap();
        let ctt = c.fixed_view::<3, 3>(0, 0);
        let u = nalgebra::Vector3::from_column_slice(&dir[3 * i..3 * i + 3]);
        // The direction is a unit eigenvector of C_tt for the deflection / force.
        assert!((u.norm() - 1.0).abs() < 1e-12);
        assert!((ctt * u * 1000.0 - u * d[i]).amax() < 1e-9 * d[i]);
        // Signed: its largest component is positive.
        assert!(u.iter().all(|v| v.abs() <= u.amax()) && u.amax() == u.max());
        // The twist is the deflection under that force, to the bit, and the force's own
        // displacement along it is the worst deflection.
        let w = nalgebra::Vector6::new(1000.0 * u.x, 1000.0 * u.y, 1000.0 * u.z, 0.0, 0.0, 0.0);
        let t = analysis::deflection(&k, &w).unwrap();
        assert_eq!(&twist[6 * i..6 * i + 6], t.as_slice());
        let along = u.dot(&nalgebra::Vector3::new(t[0], t[1], t[2]));
        assert!((along - d[i]).abs() < 1e-9 * d[i]);
    }
    // The singular rows (the last three) are NaN in every output.
    assert!(twist[6 * (n - 1)..].iter().all(|v| v.is_nan()));
}

#[test]
fn cancel_stops_between_groups_and_is_asked() {
    let robot = Tripteron::default();
    let pts = points(20_000);
    let n = pts.len();
    let (mut out, mut st) = (vec![0.0; 36 * n], vec![0; n]);
    let mut asked = 0;
    let o = batch::stiffness(&robot, &pts, Method::Vjm, &mut out, &mut st, &mut || {
        asked += 1;
        asked > 1
    })
    .unwrap();
    assert_eq!(o, Outcome::Cancelled);
    assert_eq!(asked, 2);
}

#[test]
fn status_poses_only_and_wrong_buffers_are_errors() {
    let robot = Tripteron::new(TripteronParams::default()).unwrap();
    let pts = points(10);
    let mut st = vec![0; pts.len()];
    finished(batch::status(&robot, &pts, &mut st, &mut || false).unwrap());
    assert_eq!(&st[..10], &[0; 10]);
    assert_eq!(&st[10..], &[2, 3, 1]);
    let mut short = vec![0.0; 35];
    let r = batch::stiffness(
        &robot,
        &pts[..1],
        Method::Vjm,
        &mut short,
        &mut st[..1],
        &mut || false,
    );
    assert!(matches!(
        r,
        Err(Error::InvalidParameter { name: "output", .. })
    ));
    assert_eq!(
        RowStatus::ALL.map(RowStatus::name),
        ["ok", "unreachable", "singular", "invalid", "failed"]
    );
}

#[test]
fn empty_batch_is_finished() {
    let robot = Tripteron::default();
    let s = finished(
        batch::stiffness(
            &robot,
            &[] as &[[f64; 3]],
            Method::Vjm,
            &mut [],
            &mut [],
            &mut || true,
        )
        .unwrap(),
    );
    assert_eq!(s.failed, 0);
}

#[test]
fn status_of_each_error_kind() {
    let e = Error::SingularSystem {
        method: Some(Method::Msa(parastiff::MsaSolver::Dense)),
        detail: "x",
    };
    assert_eq!(RowStatus::of(&e), RowStatus::Failed);
    let e = Error::InvalidParameter {
        name: "x",
        value: f64::NAN,
        reason: "must be finite",
    };
    assert_eq!(RowStatus::of(&e), RowStatus::Invalid);
    // A bug of parastiff is `failed`, never the user's `invalid`.
    let e = Error::Internal { detail: "x" };
    assert_eq!(RowStatus::of(&e), RowStatus::Failed);
    assert!(e.to_string().contains("please report it"));
    for s in RowStatus::ALL {
        assert_eq!(RowStatus::from_code(s as u8), Some(s));
    }
    assert_eq!(RowStatus::from_code(5), None);
}

/// The paper's Tripteron, counting how often its default orientation is asked.
struct Counting {
    robot: Tripteron,
    asked: AtomicUsize,
}

impl Mechanism for Counting {
    fn pose_legs_into(
        &self,
        pose: &Isometry3<f64>,
        legs: &mut Vec<PosedLeg>,
    ) -> parastiff::Result<()> {
        self.robot.pose_legs_into(pose, legs)
    }

    fn default_orientation(&self) -> UnitQuaternion<f64> {
        self.asked.fetch_add(1, Ordering::Relaxed);
        UnitQuaternion::identity()
    }
}

impl Counting {
    /// How many times `run` asked for the default orientation.
    fn asked_by(&self, run: impl FnOnce()) -> usize {
        self.asked.store(0, Ordering::Relaxed);
        run();
        self.asked.load(Ordering::Relaxed)
    }
}

#[test]
fn the_default_orientation_is_asked_once_per_batch() {
    let robot = Counting {
        robot: Tripteron::default(),
        asked: AtomicUsize::new(0),
    };
    let pts = points(500);
    let n = pts.len();
    let (m, no) = (Method::Vjm, &mut || false);
    let (mut k, mut d, mut st) = (vec![0.0; 36 * n], vec![0.0; n], vec![0; n]);
    let asked = robot.asked_by(|| {
        finished(batch::stiffness(&robot, &pts, m, &mut k, &mut st, no).unwrap());
    });
    assert_eq!(asked, 1, "stiffness");
    // The rows were evaluated, with the orientation given: as the closed form's own batch.
    let mut direct = vec![0.0; 36 * n];
    finished(batch::stiffness(&robot.robot, &pts, m, &mut direct, &mut st, no).unwrap());
    assert!(
        k.iter()
            .zip(&direct)
            .all(|(a, b)| a == b || (a.is_nan() && b.is_nan()))
    );
    let asked = robot.asked_by(|| {
        finished(batch::condition_number(&robot, &pts, m, &mut d, &mut st, no).unwrap());
    });
    assert_eq!(asked, 1, "condition number");
    let asked = robot.asked_by(|| {
        finished(batch::status(&robot, &pts, &mut st, no).unwrap());
    });
    assert_eq!(asked, 1, "status");
    let ws = vec![[1000.0, 0.0, 0.0, 0.0, 0.0, 0.0]; n];
    let mut t = vec![0.0; 6 * n];
    let asked = robot.asked_by(|| {
        let w = Wrenches::PerRow(&ws);
        finished(batch::deflection(&robot, &pts, w, m, &mut t, &mut st, no).unwrap());
    });
    assert_eq!(asked, 1, "deflection");
    let asked = robot.asked_by(|| {
        let out = batch::WorstCaseOut {
            deflection: &mut d,
            direction: None,
            twist: None,
        };
        finished(batch::worst_case(&robot, &pts, 1e3, m, out, &mut st, no).unwrap());
    });
    assert_eq!(asked, 1, "worst case");
    let asked = robot.asked_by(|| {
        assert_eq!(workspace::stiffness_map(&robot, &pts, m).len(), n);
    });
    assert_eq!(asked, 1, "stiffness map");
}

/// Regression: the maps took `&[P]` and now take any rows `&R`; a reference to a `Vec`
/// reference (what `&points` is inside a function given `points: &Vec<_>`) is rows too.
#[test]
fn maps_accept_a_reference_to_rows() {
    fn map(robot: &parastiff::Tripteron, points: &Vec<[f64; 3]>) -> usize {
        parastiff::workspace::stiffness_map(robot, &points, parastiff::Method::Vjm)
            .iter()
            .filter(|k| k.is_ok())
            .count()
    }
    let robot = parastiff::Tripteron::default();
    assert_eq!(map(&robot, &vec![[0.5, 0.5, 0.5], [0.3, 0.4, 0.5]]), 2);
}

/// A non-finite value in a per-row wrench makes that row `Invalid` (NaN, its index the first
/// error), as `RowStatus::Invalid` says, in both row layouts (one wrench per point; one point
/// with many wrenches); the other rows solve `K t = w`.
#[test]
fn a_non_finite_row_wrench_is_that_rows_invalid_status() {
    let robot = Tripteron::default();
    let many: Vec<[f64; 3]> = points(6).into_iter().take(6).collect();
    let one = [[0.4, 0.6, 0.5]];
    let mut ws: Vec<[f64; 6]> = (0..6)
        .map(|i| std::array::from_fn(|j| ((i * 6 + j) as f64).cos() * 1e3))
        .collect();
    ws[2][4] = f64::NAN;
    ws[4][0] = f64::NEG_INFINITY;
    for pts in [&many[..], &one[..]] {
        let mut t = vec![0.0; 6 * ws.len()];
        let mut st = vec![0; ws.len()];
        let s = finished(
            batch::deflection(
                &robot,
                pts,
                Wrenches::PerRow(&ws),
                Method::Vjm,
                &mut t,
                &mut st,
                &mut || false,
            )
            .unwrap(),
        );
        assert_eq!(s.failed, 2);
        match s.first_error {
            Some((
                2,
                Error::InvalidParameter {
                    name: "wrench",
                    value,
                    ..
                },
            )) => {
                assert!(value.is_nan())
            }
            other => panic!("{other:?}"),
        }
        for (i, (w, t)) in ws.iter().zip(t.chunks(6)).enumerate() {
            if i == 2 || i == 4 {
                assert_eq!(st[i], RowStatus::Invalid as u8, "row {i}");
                assert!(t.iter().all(|v| v.is_nan()), "row {i}: {t:?}");
                continue;
            }
            assert_eq!(st[i], RowStatus::Ok as u8, "row {i}");
            let p = pts[if pts.len() == 1 { 0 } else { i }];
            let k = robot.stiffness(p, Method::Vjm).unwrap();
            let r = k * Vector6::from_column_slice(t) - Vector6::from(*w);
            assert!(r.amax() < 1e-9 * Vector6::from(*w).amax(), "row {i}");
        }
    }
}

/// The one engine of the per-row quantities: each quantity's rows are its own function of
/// the same `K` (the per-pose API's bits), at its width.
#[test]
fn evaluate_is_every_per_row_quantity() {
    let robot = Tripteron::default();
    let pts = points(40);
    let n = pts.len();
    let mut k = vec![0.0; 36 * n];
    let mut st = vec![0; n];
    let no = &mut || false;
    finished(
        batch::evaluate(
            &robot,
            &pts,
            Method::Vjm,
            batch::Quantity::Stiffness,
            &mut k,
            &mut st,
            no,
        )
        .unwrap(),
    );
    for q in batch::Quantity::ALL {
        let mut out = vec![0.0; q.width() * n];
        let mut st_q = vec![0; n];
        finished(batch::evaluate(&robot, &pts, Method::Vjm, q, &mut out, &mut st_q, no).unwrap());
        assert_eq!(st_q, st, "{q:?}");
        for i in (0..n).filter(|&i| st[i] == 0) {
            let ki = Matrix6::from_row_slice(&k[36 * i..36 * i + 36]);
            let row = &out[q.width() * i..q.width() * (i + 1)];
            let want: Vec<f64> = match q {
                batch::Quantity::Stiffness => ki.transpose().as_slice().to_vec(),
                batch::Quantity::Compliance => analysis::compliance(&ki)
                    .unwrap()
                    .transpose()
                    .as_slice()
                    .to_vec(),
                batch::Quantity::Eigenvalues => {
                    analysis::eigenvalues(&ki).unwrap().as_slice().to_vec()
                }
                _ => vec![analysis::checked_condition_number(&ki).unwrap()],
            };
            assert_eq!(row, want.as_slice(), "{q:?} row {i}");
        }
    }
}
