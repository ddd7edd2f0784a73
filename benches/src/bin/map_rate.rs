//! The rate of the VJM map under each way the benches and the bindings call it, timed in
//! one process, interleaved, on a pool of 1 and of 2 threads, so that the host's drift hits
//! every variant alike (medians of many rounds).
//!
//! ```text
//! map_rate [--rounds R] [--poses N]
//! ```
//!
//! Variants, each `N` poses per call (default 10⁵) unless said:
//! - `map-same`: `workspace::deflection_map` over the same points every call (criterion's
//!   `workspace_map/vjm/parallel`);
//! - `map-fresh`: the same over other points each call (`big_map`'s chunks);
//! - `stiff-pre`: `batch::stiffness` into buffers allocated once (`big_map --quantity stiffness`);
//! - `stiff-alloc`: the same into a freshly allocated output each call (a Python call's
//!   `numpy.empty`, its first touch of the pages timed);
//! - `defl-pre`: `batch::deflection` into buffers allocated once (the map without its
//!   `Vec<Result>`);
//! - `map-small`: `deflection_map` over 10⁴ fresh points, ten calls;
//! - `map-outside`, `stiff-outside`: `map-fresh` and `stiff-pre`, on 2 threads called from
//!   outside the pool (the global pool, as `big_map` and the Python bindings call it), not
//!   from inside `install`.
//!
//! Prints one line per variant: the median rate on 1 and on 2 threads (M poses/s) and the
//! parallel efficiency `t₁ / (2 t₂)` of the medians.

use std::hint::black_box;
use std::time::Instant;

use nalgebra::Point3;
use parastiff::{Method, batch, workspace};
use parastiff_benches::{Lcg, SEED, count_arg, next_points, wrench};

/// The point sets `map-fresh` and the others cycle through (more than any cache holds).
const SETS: usize = 8;

/// `sets` consecutive sets of `n` points of the bench LCG (what `big_map` draws chunk by chunk).
fn point_sets(sets: usize, n: usize) -> Vec<Vec<Point3<f64>>> {
    let mut rng = Lcg::new(SEED);
    (0..sets)
        .map(|_| next_points(&mut rng, n).collect())
        .collect()
}

/// The median of `v` (sorted in place).
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let rounds = count_arg(&args, "--rounds").unwrap_or(21).max(1);
    let n = count_arg(&args, "--poses").unwrap_or(100_000).max(1);
    let small = (n / 10).max(1);
    let robot = parastiff::Tripteron::default();
    let w = wrench();
    let one = batch::Wrenches::One(w.data.0[0]);
    let sets = point_sets(SETS, n);
    let small_sets = point_sets(SETS * 10, small);
    rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build_global()
        .expect("the global pool");
    let pools: Vec<rayon::ThreadPool> = [1, 2]
        .iter()
        .map(|&t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .expect("a thread pool")
        })
        .collect();
    let (mut k, mut d, mut status) = (vec![0.0; 36 * n], vec![0.0; 6 * n], vec![0u8; n]);
    let names = [
        "map-same",
        "map-fresh",
        "stiff-pre",
        "stiff-alloc",
        "defl-pre",
        "map-small",
        "map-outside",
        "stiff-outside",
    ];
    // seconds[variant][pool][round]
    let mut seconds = vec![vec![Vec::with_capacity(rounds); pools.len()]; names.len()];
    let mut fresh = 0;
    // The groups of chunks of the last `stiff-*` batch on each pool (`cancel` is asked once
    // before each).
    let mut groups = [0usize; 2];
    for round in 0..=rounds {
        for (v, per_pool) in seconds.iter_mut().enumerate() {
            for (p, pool) in pools.iter().enumerate() {
                fresh += 1;
                let pts = &sets[fresh % SETS];
                let mut alloc = (v == 3).then(|| vec![0.0; 36 * n]);
                let t0 = Instant::now();
                let mut body = || match v {
                    0 => drop(black_box(workspace::deflection_map(
                        &robot,
                        &sets[0],
                        &w,
                        Method::Vjm,
                    ))),
                    1 => drop(black_box(workspace::deflection_map(
                        &robot,
                        pts,
                        &w,
                        Method::Vjm,
                    ))),
                    2 | 3 => {
                        let out = alloc.as_deref_mut().unwrap_or(&mut k);
                        let mut asked = 0;
                        let o = batch::stiffness(
                            &robot,
                            pts,
                            Method::Vjm,
                            out,
                            &mut status,
                            &mut || {
                                asked += 1;
                                false
                            },
                        );
                        groups[p] = asked;
                        black_box(o.expect("buffers fit"));
                    }
                    4 => {
                        let o = batch::deflection(
                            &robot,
                            pts,
                            one,
                            Method::Vjm,
                            &mut d,
                            &mut status,
                            &mut || false,
                        );
                        black_box(o.expect("buffers fit"));
                    }
                    6 => drop(black_box(workspace::deflection_map(
                        &robot,
                        pts,
                        &w,
                        Method::Vjm,
                    ))),
                    7 => {
                        let o = batch::stiffness(
                            &robot,
                            pts,
                            Method::Vjm,
                            &mut k,
                            &mut status,
                            &mut || false,
                        );
                        black_box(o.expect("buffers fit"));
                    }
                    _ => {
                        for c in 0..10 {
                            let pts = &small_sets[(fresh * 10 + c) % small_sets.len()];
                            drop(black_box(workspace::deflection_map(
                                &robot,
                                pts,
                                &w,
                                Method::Vjm,
                            )));
                        }
                    }
                };
                if v >= 6 && p == 1 {
                    body();
                } else {
                    pool.install(body);
                }
                let t = t0.elapsed().as_secs_f64();
                drop(black_box(alloc));
                // Round 0 warms up (first touches, the pools' threads).
                if round > 0 {
                    per_pool[p].push(t);
                }
            }
        }
    }
    let poses = |v: usize| if v == 5 { 10 * small } else { n } as f64;
    println!(
        "{n} poses per call, {rounds} rounds; median M poses/s on 1 | 2 threads, t1/(2 t2); \
         groups of a batch {} | {}",
        groups[0], groups[1]
    );
    for (v, per_pool) in seconds.iter_mut().enumerate() {
        let t1 = median(&mut per_pool[0]);
        let t2 = median(&mut per_pool[1]);
        println!(
            "{:12} {:6.3} | {:6.3}   eff {:5.1} %",
            names[v],
            poses(v) / t1 / 1e6,
            poses(v) / t2 / 1e6,
            100.0 * t1 / (2.0 * t2)
        );
    }
}
