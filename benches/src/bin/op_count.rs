//! Evaluates the stiffness (or only the posing) of a mechanism at the first `N` of `N_MAX`
//! bench poses, for counting instructions per pose under `valgrind --tool=callgrind`: the
//! report runs it with two values of `N` and divides the difference of the totals by the
//! difference of `N`, which cancels start-up and pose generation (always `N_MAX` poses).
//!
//! ```text
//! op_count METHOD N [N_MAX] [ELEMENTS_PER_LINK] [MECHANISM]
//! ```
//!
//! `METHOD` is a bench method name or `pose` (the legs posed, no stiffness). `MECHANISM` is
//! `closed` (default: the closed-form `Tripteron`), `model-tripteron`
//! (`Tripteron::to_model()`), `preset-tripteron` (`Model::preset("tripteron")`) or
//! `gough-stewart` (`Model::preset("gough-stewart")`, random poses with orientations around
//! its home pose).

use std::hint::black_box;

use nalgebra::{Isometry3, Translation3, Vector3};
use parastiff::{Mechanism, Model, PosedLeg};
use parastiff_benches::{
    SEED, method_by_name, random_hexapod_poses, random_points, robot_with_elements,
};

/// The mechanism and its bench poses.
fn mechanism(name: &str, elements: usize, n: usize) -> (Box<dyn Mechanism>, Vec<Isometry3<f64>>) {
    let points = || {
        random_points(n, SEED)
            .into_iter()
            .map(|p| Isometry3::from_parts(Translation3::from(p.coords), Default::default()))
            .collect()
    };
    match name {
        "closed" => (Box::new(robot_with_elements(elements)), points()),
        "model-tripteron" => (Box::new(robot_with_elements(elements).to_model()), points()),
        "preset-tripteron" => (
            Box::new(Model::preset("tripteron").expect("preset")),
            points(),
        ),
        "gough-stewart" => {
            // The preset's home is 0.2 m above the bench hexapod's (workspace z in [0.7, 0.9]).
            let lift = Translation3::from(Vector3::new(0.0, 0.0, 0.2));
            let poses = random_hexapod_poses(n, SEED)
                .into_iter()
                .map(|p| lift * p)
                .collect();
            (
                Box::new(Model::preset("gough-stewart").expect("preset")),
                poses,
            )
        }
        _ => panic!("unknown mechanism {name:?}"),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("vjm", String::as_str);
    let n: usize = args.get(2).map_or(Ok(100), |s| s.parse()).expect("N");
    let n_max: usize = args.get(3).map_or(Ok(2000), |s| s.parse()).expect("N_MAX");
    let elements: usize = args
        .get(4)
        .map_or(Ok(1), |s| s.parse())
        .expect("ELEMENTS_PER_LINK");
    let mech_name = args.get(5).map_or("closed", String::as_str);
    let (mech, poses) = mechanism(mech_name, elements, n_max.max(n));
    let mut acc = 0.0;
    if name == "pose" {
        let mut legs: Vec<PosedLeg> = Vec::new();
        for p in &poses[..n] {
            mech.pose_legs_into(black_box(p), &mut legs).unwrap();
            acc += legs.len() as f64;
        }
    } else if mech_name == "closed" {
        // The closed form's own entry point (what the report has always counted).
        let method = method_by_name(name).unwrap_or_else(|| panic!("unknown method {name:?}"));
        let robot = robot_with_elements(elements);
        for p in &poses[..n] {
            let point = nalgebra::Point3::from(p.translation.vector);
            acc += robot
                .stiffness(black_box(point), black_box(method))
                .unwrap()[(0, 0)];
        }
    } else {
        let method = method_by_name(name).unwrap_or_else(|| panic!("unknown method {name:?}"));
        for p in &poses[..n] {
            acc += parastiff::analysis::stiffness(&*mech, *black_box(p), black_box(method))
                .unwrap()[(0, 0)];
        }
    }
    println!("{}", black_box(acc));
}
