//! The agreement of VJM and every MSA solver on each shipped preset: the largest relative
//! difference `max |K_msa − K_vjm| / max |K_vjm|` over random regular poses of the preset's
//! `[workspace]` box (orientation: its `rpy`), one line of JSON per preset and solver, with
//! the number of poses where the verification refused an LU result as ill-conditioned.
//!
//! ```text
//! cargo run --release -p parastiff-benches --bin preset_agreement [POSES]
//! ```

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
use parastiff::{Method, Model, MsaSolver};
use parastiff_benches::{Lcg, SEED};

fn main() {
    let poses: usize = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("POSES must be a whole number"))
        .unwrap_or(200);
    for &name in Model::presets() {
        let model = Model::preset(name).expect("presets parse");
        let ws = *model.workspace().expect("every preset has a [workspace]");
        let [r, p, y] = ws.rpy;
        let rotation = UnitQuaternion::from_euler_angles(r, p, y);
        let mut rng = Lcg::new(SEED);
        let mut worst = [0.0f64; 3];
        let mut refused = [0usize; 3];
        let mut regular = 0;
        for _ in 0..poses {
            let c: [f64; 3] =
                std::array::from_fn(|k| ws.min[k] + (ws.max[k] - ws.min[k]) * rng.next_f64());
            let pose = Isometry3::from_parts(Translation3::from(Point3::from(c).coords), rotation);
            let Ok(k_vjm) = model.stiffness(pose, Method::Vjm) else {
                continue;
            };
            regular += 1;
            let solvers = [MsaSolver::Dense, MsaSolver::Sparse, MsaSolver::Chain];
            for ((w, n), solver) in worst.iter_mut().zip(&mut refused).zip(solvers) {
                match model.stiffness(pose, Method::Msa(solver)) {
                    Ok(k) => *w = w.max((k - k_vjm).amax() / k_vjm.amax()),
                    // The verification refused an inaccurate LU result (near a fold).
                    Err(parastiff::Error::IllConditioned { .. }) => *n += 1,
                    Err(e) => panic!("{name} {solver:?} at {pose:?}: {e}"),
                }
            }
        }
        for ((solver, w), n) in ["dense", "sparse", "chain"].iter().zip(worst).zip(refused) {
            println!(
                "{{\"preset\": \"{name}\", \"solver\": \"{solver}\", \"poses\": {regular}, \"refused_ill_conditioned\": {n}, \"max_relative_difference\": {w:e}}}"
            );
        }
    }
}
