//! MSA cost as the model grows: each flexible link split into n = 1, 2, 4, …, 256 beam
//! elements, one stiffness at the cube centre, for every MSA solver.
//!
//! Dense LU is `O(m³)`: it is benched only while one call takes at most `DENSE_CAP` (1 s);
//! the probe that stopped it is written to `target/criterion/msa_scaling/dense_cap.json`.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use nalgebra::Point3;
use parastiff::{Method, MsaSolver};
use parastiff_benches::{msa_solvers, robot_with_elements};

const DENSE_CAP: Duration = Duration::from_secs(1);
const ELEMENTS: [usize; 9] = [1, 2, 4, 8, 16, 32, 64, 128, 256];

fn criterion_dir() -> std::path::PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"));
    std::env::var_os("CRITERION_HOME")
        .map(Into::into)
        .unwrap_or(target.join("criterion"))
}

fn msa_scaling(c: &mut Criterion) {
    let p = Point3::new(0.5, 0.5, 0.5);
    let mut group = c.benchmark_group("msa_scaling");
    let mut dense_stopped: Option<(usize, f64)> = None;
    // Subdivisions beyond the core's cap are refused at construction.
    for n in ELEMENTS
        .into_iter()
        .filter(|n| *n <= parastiff::msa::MAX_ELEMENTS_PER_LINK)
    {
        let robot = robot_with_elements(n);
        let system = parastiff::msa::system_size(&robot.posed_legs(p).unwrap()[0]);
        eprintln!("msa_scaling: n = {n}, per-leg system size m = {system}");
        for (name, solver) in msa_solvers() {
            let method = Method::Msa(solver);
            // One timed probe call (also the warm-up of the sparse symbolic cache).
            let t0 = Instant::now();
            robot.stiffness(p, method).unwrap();
            let probe = t0.elapsed();
            if solver == MsaSolver::Dense {
                if dense_stopped.is_some() {
                    continue;
                }
                if probe > DENSE_CAP {
                    eprintln!(
                        "msa_scaling: dense stopped at n = {n} (one call {probe:?} > {DENSE_CAP:?})"
                    );
                    dense_stopped = Some((n, probe.as_secs_f64()));
                    continue;
                }
            }
            // Slow calls: 10 flat samples of one call each (the probe was the warm-up).
            let slow = probe > Duration::from_millis(5);
            group
                .sample_size(10)
                .sampling_mode(if slow {
                    SamplingMode::Flat
                } else {
                    SamplingMode::Auto
                })
                .warm_up_time(Duration::from_millis(if slow { 1 } else { 200 }))
                .measurement_time(if slow {
                    probe.mul_f64(11.0)
                } else {
                    Duration::from_millis(700)
                });
            group.bench_function(format!("{name}/{n}"), |b| {
                b.iter(|| robot.stiffness(black_box(p), black_box(method)).unwrap())
            });
        }
    }
    group.finish();
    let dir = criterion_dir().join("msa_scaling");
    let _ = std::fs::create_dir_all(&dir);
    let json = match dense_stopped {
        Some((n, s)) => format!(
            "{{\"cap_s\": {}, \"stopped_at_n\": {n}, \"probe_s\": {s}}}\n",
            DENSE_CAP.as_secs_f64()
        ),
        None => format!(
            "{{\"cap_s\": {}, \"stopped_at_n\": null, \"probe_s\": null}}\n",
            DENSE_CAP.as_secs_f64()
        ),
    };
    let _ = std::fs::write(dir.join("dense_cap.json"), json);
}

criterion_group!(benches, msa_scaling);
criterion_main!(benches);
