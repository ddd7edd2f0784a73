//! The deflection map and batch solve each row's `K t = w` with the factor its verification
//! formed (four rows in lanes): every row must still be bit for bit `analysis::deflection_at`,
//! or its error, in the same order of checks — for stiffnesses of ordinary, subnormal-prone
//! and near-overflowing scale (where `deflection` equilibrates `K` and the map must not use
//! the unscaled factor), non-finite and overflowing wrenches, one wrench or one per row, and
//! mechanisms of three and six legs.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};
use parastiff::batch::{self, Outcome, RowStatus, Wrenches};
use parastiff::{
    Error, Material, Mechanism, Method, Model, MsaSolver, Tripteron, TripteronParams, analysis,
    workspace,
};

/// Interior Tripteron poses with a singular, an invalid or an unreachable row now and then.
fn tripteron_rows(n: usize) -> Vec<Isometry3<f64>> {
    (0..n)
        .map(|i| {
            let t = i as f64 + 0.5;
            let mut p = [
                0.05 + 0.9 * (t * 0.618_034).fract(),
                0.05 + 0.9 * (t * 0.414_214).fract(),
                0.05 + 0.9 * (t * 0.732_051).fract(),
            ];
            match i % 13 {
                4 => p = [0.0, 0.0, 0.3],
                8 => p[2] = f64::NAN,
                11 => p = [3.0, 3.0, 3.0],
                _ => {}
            }
            Isometry3::translation(p[0], p[1], p[2])
        })
        .collect()
}

/// Hexapod poses around its home.
fn hexapod_rows(n: usize) -> Vec<Isometry3<f64>> {
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64;
            Isometry3::from_parts(
                Translation3::from(Vector3::new(0.03 * t, -0.02 * t, 0.8 + 0.05 * t)),
                UnitQuaternion::from_euler_angles(0.04 * t, -0.03 * t, 0.1 * t),
            )
        })
        .collect()
}

/// Tripterons whose stiffness is of scale ~1e7, below 2⁻⁵⁰⁰ and above 2⁵⁰⁰.
fn tripterons() -> Vec<Tripteron> {
    let scaled = |ka: f64, e: f64| TripteronParams {
        actuator_stiffness: ka,
        material: Material {
            young_modulus: e,
            shear_modulus: 0.4 * e,
        },
        ..Default::default()
    };
    [
        TripteronParams::default(),
        scaled(1e-151, 1e-149),
        scaled(1e153, 1e152),
    ]
    .into_iter()
    .map(|p| Tripteron::new(p).expect("valid parameters"))
    .collect()
}

/// Wrenches: ordinary, with a NaN, overflowing the twist, tiny.
fn wrenches() -> Vec<[f64; 6]> {
    vec![
        [1000.0, -200.0, 50.0, 3.0, -1.0, 0.5],
        [0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0],
        [1e307; 6],
        [0.0, 0.0, 1e-300, 0.0, 0.0, 0.0],
    ]
}

/// The bits of a twist or the Debug form of its error (an error may hold a NaN).
fn key(r: &Result<Vector6<f64>, Error>) -> String {
    match r {
        Ok(t) => format!("{:?}", t.iter().map(|v| v.to_bits()).collect::<Vec<_>>()),
        Err(e) => format!("{e:?}"),
    }
}

/// Every row of the map and of the batch (one wrench, and one per row) against the per-pose
/// API; returns how many rows were solved and how many failed.
fn check<M: Mechanism>(mechanism: &M, rows: &[Isometry3<f64>], method: Method) -> [usize; 2] {
    let ws = wrenches();
    let mut counts = [0, 0];
    for w in &ws {
        let w = Vector6::from(*w);
        let reference: Vec<_> = rows
            .iter()
            .map(|p| analysis::deflection_at(mechanism, *p, &w, method))
            .collect();
        let map = workspace::deflection_map(mechanism, rows, &w, method);
        for (i, (m, r)) in map.iter().zip(&reference).enumerate() {
            assert_eq!(key(m), key(r), "{} map row {i}", method.name());
            counts[r.is_err() as usize] += 1;
        }
        batch_agrees(
            mechanism,
            rows,
            Wrenches::One(w.data.0[0]),
            &reference,
            method,
        );
    }
    // One wrench per row, cycling through the kinds (each lane of a group its own).
    let per_row: Vec<[f64; 6]> = (0..rows.len()).map(|i| ws[i % ws.len()]).collect();
    let reference: Vec<_> = rows
        .iter()
        .zip(&per_row)
        .map(|(p, w)| analysis::deflection_at(mechanism, *p, &Vector6::from(*w), method))
        .collect();
    batch_agrees(
        mechanism,
        rows,
        Wrenches::PerRow(&per_row),
        &reference,
        method,
    );
    counts
}

/// `batch::deflection` against `reference` row by row: the twist's bits, or NaN and the status.
fn batch_agrees<M: Mechanism>(
    mechanism: &M,
    rows: &[Isometry3<f64>],
    wrenches: Wrenches<'_>,
    reference: &[Result<Vector6<f64>, Error>],
    method: Method,
) {
    let n = rows.len();
    let (mut out, mut status) = (vec![0.0; 6 * n], vec![9u8; n]);
    let outcome = batch::deflection(
        mechanism,
        rows,
        wrenches,
        method,
        &mut out,
        &mut status,
        &mut || false,
    )
    .expect("buffers fit");
    let Outcome::Finished(summary) = outcome else {
        panic!("not cancelled")
    };
    for (i, r) in reference.iter().enumerate() {
        let row = &out[6 * i..6 * (i + 1)];
        match r {
            Ok(t) => {
                assert_eq!(status[i], RowStatus::Ok as u8, "batch row {i}");
                assert_eq!(key(&Ok(Vector6::from_column_slice(row))), key(&Ok(*t)));
            }
            Err(e) => {
                assert_eq!(status[i], RowStatus::of(e) as u8, "batch row {i}: {e}");
                assert!(row.iter().all(|v| v.is_nan()));
            }
        }
    }
    let first = reference.iter().position(Result::is_err);
    assert_eq!(
        format!("{:?}", summary.first_error),
        format!(
            "{:?}",
            first.map(|i| (i, reference[i].clone().unwrap_err()))
        )
    );
}

#[test]
fn tripteron_deflections_in_blocks_equal_rows_one_by_one() {
    for (t, robot) in tripterons().iter().enumerate() {
        for n in [1, 5, 8, 30, 67] {
            let rows = tripteron_rows(n);
            for method in [Method::Vjm, Method::Msa(MsaSolver::Chain)] {
                let [solved, failed] = check(robot, &rows, method);
                if n == 67 {
                    // Every kind of row occurs: solved ones, and failures of every cause.
                    assert!(solved > 100 && failed > 100, "robot {t}: {solved} {failed}");
                }
            }
        }
    }
}

#[test]
fn hexapod_deflections_in_blocks_equal_rows_one_by_one() {
    let hexapod = Model::preset("gough-stewart").expect("preset");
    let rows = hexapod_rows(23);
    let [solved, _] = check(&hexapod, &rows, Method::Vjm);
    assert!(solved > 40, "{solved}");
}
