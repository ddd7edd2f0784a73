//! Batch rows are posed and condensed in blocks (the legs of several rows share the SIMD
//! lanes): every row must still be bit for bit the per-pose API's result, or its error, with
//! failing rows anywhere inside a block, block sizes that do not divide the row count, and
//! mechanisms of three and six legs.

use nalgebra::{Isometry3, Matrix6, Translation3, UnitQuaternion, Vector3};
use parastiff::batch::{self, Outcome, RowStatus};
use parastiff::{Error, Mechanism, Method, Model, MsaSolver, Tripteron, analysis, workspace};

const METHODS: [Method; 4] = [
    Method::Vjm,
    Method::Msa(MsaSolver::Chain),
    Method::Msa(MsaSolver::Auto),
    Method::VjmFiniteDifference,
];

/// Interior poses of a Tripteron with a singular, a non-finite or an unreachable row at every
/// few rows (at varying offsets inside the blocks).
fn tripteron_rows(n: usize) -> Vec<Isometry3<f64>> {
    (0..n)
        .map(|i| {
            let t = i as f64 + 0.5;
            let mut p = [
                0.05 + 0.9 * (t * 0.618_034).fract(),
                0.05 + 0.9 * (t * 0.414_214).fract(),
                0.05 + 0.9 * (t * 0.732_051).fract(),
            ];
            match i % 11 {
                3 => p = [0.0, 0.0, 0.3],           // singular (Z leg folded)
                7 if i % 2 == 0 => p[1] = f64::NAN, // invalid
                9 => p = [3.0, 3.0, 3.0],           // unreachable
                _ => {}
            }
            Isometry3::translation(p[0], p[1], p[2])
        })
        .collect()
}

/// Hexapod poses around its home, some with a non-finite height.
fn hexapod_rows(n: usize) -> Vec<Isometry3<f64>> {
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64;
            let z = if i % 7 == 5 { f64::NAN } else { 1.0 + 0.05 * t };
            Isometry3::from_parts(
                Translation3::from(Vector3::new(0.03 * t, -0.02 * t, z)),
                UnitQuaternion::from_euler_angles(0.04 * t, -0.03 * t, 0.1 * t),
            )
        })
        .collect()
}

/// `batch::stiffness` and `workspace::stiffness_map` against `analysis::stiffness` row by row.
fn check_rows<M: Mechanism>(mechanism: &M, rows: &[Isometry3<f64>], method: Method) -> usize {
    let reference: Vec<Result<Matrix6<f64>, Error>> = rows
        .iter()
        .map(|p| analysis::stiffness(mechanism, *p, method))
        .collect();
    let n = rows.len();
    let (mut out, mut status) = (vec![0.0; 36 * n], vec![9u8; n]);
    let outcome = batch::stiffness(mechanism, rows, method, &mut out, &mut status, &mut || {
        false
    })
    .unwrap();
    let Outcome::Finished(summary) = outcome else {
        panic!("not cancelled")
    };
    let mut failed = 0;
    for (i, r) in reference.iter().enumerate() {
        let row = &out[36 * i..36 * (i + 1)];
        match r {
            Ok(k) => {
                assert_eq!(status[i], RowStatus::Ok as u8, "{} row {i}", method.name());
                let bits = |m: &[f64]| m.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(row), bits(k.transpose().as_slice()), "row {i}");
            }
            Err(e) => {
                assert_eq!(status[i], RowStatus::of(e) as u8, "row {i}: {e}");
                assert!(row.iter().all(|v| v.is_nan()));
                failed += 1;
            }
        }
    }
    let first = reference.iter().position(Result::is_err);
    assert_eq!(summary.failed, failed);
    assert_eq!(
        format!("{:?}", summary.first_error),
        format!(
            "{:?}",
            first.map(|i| (i, reference[i].clone().unwrap_err()))
        )
    );
    // The Rust maps keep each row's own error.
    let map = workspace::stiffness_map(mechanism, rows, method);
    assert_eq!(map.len(), n);
    for (i, (m, r)) in map.iter().zip(&reference).enumerate() {
        // Debug forms: an error may carry a NaN field (NaN != NaN).
        assert_eq!(format!("{m:?}"), format!("{r:?}"), "map row {i} of {n}");
    }
    failed
}

#[test]
fn tripteron_rows_in_blocks_equal_rows_one_by_one() {
    let robot = Tripteron::default();
    let model = robot.to_model();
    for n in [1, 7, 8, 9, 61, 64, 133] {
        let rows = tripteron_rows(n);
        for method in METHODS {
            if method == Method::VjmFiniteDifference && n > 9 {
                continue; // slow, and it does not use the lanes: a smoke check suffices
            }
            let failed = check_rows(&robot, &rows, method);
            let bad = (0..n)
                .filter(|i| matches!(i % 11, 3 | 9) || (i % 11 == 7 && i % 2 == 0))
                .count();
            assert_eq!(failed, bad, "n = {n}");
            if n <= 64 {
                check_rows(&model, &rows, method);
            }
        }
    }
}

#[test]
fn hexapod_rows_in_blocks_equal_rows_one_by_one() {
    let hexapod = Model::preset("gough-stewart").expect("preset");
    let rows = hexapod_rows(45);
    for method in [Method::Vjm, Method::Msa(MsaSolver::Chain)] {
        let failed = check_rows(&hexapod, &rows, method);
        assert_eq!(failed, (0..45).filter(|i| i % 7 == 5).count());
    }
}
