//! Deflection, worst-case deflection and batch maps.

use crate::common;

use common::{Lcg, rel};
use nalgebra::{Point3, Vector3, Vector6};
use parastiff::{Method, MsaSolver, Tripteron, analysis, batch, workspace};

#[test]
fn deflection_solves_hookes_law() {
    let robot = Tripteron::default();
    let w = Vector6::new(1000.0, -200.0, 300.0, 5.0, -7.0, 2.0);
    for method in [Method::Vjm, Method::Msa(MsaSolver::Chain)] {
        let k = robot.stiffness([0.3, 0.4, 0.8], method).unwrap();
        let t = robot.deflection([0.3, 0.4, 0.8], w, method).unwrap();
        assert!((k * t - w).amax() < 1e-9 * w.amax());
    }
}

#[test]
fn worst_case_is_the_maximum_over_force_directions() {
    let robot = Tripteron::default();
    let p = [0.8, 0.2, 0.3];
    let worst = robot.max_deflection(p, 1000.0, Method::Vjm).unwrap();
    let k = robot.stiffness(p, Method::Vjm).unwrap();
    let mut rng = Lcg(2);
    let mut best: f64 = 0.0;
    for _ in 0..2000 {
        let f = Vector3::new(
            rng.next_f64() - 0.5,
            rng.next_f64() - 0.5,
            rng.next_f64() - 0.5,
        )
        .normalize()
            * 1000.0;
        let t = analysis::deflection(&k, &Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0)).unwrap();
        best = best.max(t.fixed_rows::<3>(0).norm());
    }
    assert!(best <= worst.deflection * (1.0 + 1e-12));
    assert!(best > 0.99 * worst.deflection);
    let f = worst.direction * 1000.0;
    let t = analysis::deflection(&k, &Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0)).unwrap();
    assert!((t.fixed_rows::<3>(0).norm() - worst.deflection).abs() < 1e-12 * worst.deflection);
}

#[test]
fn batch_maps_equal_per_point_results() {
    let robot = Tripteron::default();
    let mut rng = Lcg(8);
    let points: Vec<Point3<f64>> = (0..64).map(|_| rng.point(0.05, 0.95)).collect();
    let w = Vector6::new(0.0, 0.0, 1000.0, 0.0, 0.0, 0.0);
    for method in [Method::Vjm, Method::Msa(MsaSolver::Sparse)] {
        let ks = workspace::stiffness_map(&robot, &points, method);
        let ts = workspace::deflection_map(&robot, &points, &w, method);
        let ms = workspace::worst_case_map(&robot, &points, 1000.0, method);
        for (i, p) in points.iter().enumerate() {
            assert_eq!(
                ks[i].as_ref().unwrap(),
                &robot.stiffness(*p, method).unwrap()
            );
            assert_eq!(
                ts[i].as_ref().unwrap(),
                &robot.deflection(*p, w, method).unwrap()
            );
            assert_eq!(
                ms[i].as_ref().unwrap().deflection,
                robot.max_deflection(*p, 1000.0, method).unwrap().deflection
            );
        }
    }
}

#[test]
fn parameters_change_the_result() {
    let base = Tripteron::default();
    let stiffer = Tripteron::new(parastiff::TripteronParams {
        actuator_stiffness: 2e6,
        ..Default::default()
    })
    .unwrap();
    let k0 = base.stiffness([0.5; 3], Method::Vjm).unwrap();
    let k1 = stiffer.stiffness([0.5; 3], Method::Vjm).unwrap();
    assert!(rel(&k0, &k1) > 1e-2);
    let c0 = analysis::translational_compliance(&k0).unwrap();
    let c1 = analysis::translational_compliance(&k1).unwrap();
    assert!(c1[(0, 0)] < c0[(0, 0)]);
}

#[test]
fn per_row_wrenches_keep_order() {
    let robot = Tripteron::default();
    let mut rng = Lcg(12);
    let points: Vec<[f64; 3]> = (0..40).map(|_| rng.point(0.05, 0.95).into()).collect();
    let wrenches: Vec<[f64; 6]> = (0..40)
        .map(|i| [i as f64, 1000.0, -3.0 * i as f64, 0.0, 1.0, 0.0])
        .collect();
    let mut rows = vec![0.0; 6 * points.len()];
    let mut status = vec![9; points.len()];
    let outcome = batch::deflection(
        &robot,
        &points,
        batch::Wrenches::PerRow(&wrenches),
        Method::Vjm,
        &mut rows,
        &mut status,
        &mut || false,
    )
    .unwrap();
    assert!(matches!(outcome, batch::Outcome::Finished(s) if s.failed == 0));
    for i in 0..points.len() {
        let t = robot
            .deflection(points[i], Vector6::from(wrenches[i]), Method::Vjm)
            .unwrap();
        assert_eq!(&rows[6 * i..6 * (i + 1)], t.as_slice(), "row {i}");
    }
}
