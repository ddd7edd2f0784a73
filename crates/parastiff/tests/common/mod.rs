//! Shared helpers of the integration tests: deterministic random poses and parameter sets.
#![allow(dead_code)]

use nalgebra::{Matrix6, Point3};
use parastiff::{Elbow, Material, Section, TripteronParams};

/// A tiny deterministic generator (64-bit LCG, Knuth's MMIX constants), so tests need no extra
/// dependency. The suite's one copy: the core's unit tests have the same generator
/// (`numeric::test_rng`, crate-private, which an integration test cannot reach).
pub struct Lcg(pub u64);

impl Lcg {
    /// Advances the state and returns it.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0
    }

    /// Uniform in `[0, 1)`: the top 53 bits over 2⁵³.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[-1, 1)`: the top 53 bits over 2⁵², minus 1 (`deflection_solve`'s matrices).
    pub fn next_signed(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// A point in `[lo, hi]³`.
    pub fn point(&mut self, lo: f64, hi: f64) -> Point3<f64> {
        Point3::new(
            lo + (hi - lo) * self.next_f64(),
            lo + (hi - lo) * self.next_f64(),
            lo + (hi - lo) * self.next_f64(),
        )
    }
}

/// Max-norm relative difference `‖a − b‖_max / ‖a‖_max`.
pub fn rel(a: &Matrix6<f64>, b: &Matrix6<f64>) -> f64 {
    (a - b).amax() / a.amax()
}

/// Parameter sets covering other lengths, sections, materials, actuators, branches and
/// link subdivisions.
pub fn parameter_sets() -> Vec<(&'static str, TripteronParams)> {
    let d = TripteronParams::default();
    vec![
        ("paper", d),
        (
            "long-unequal-links",
            TripteronParams {
                link_lengths: [0.9, 0.7],
                ..d
            },
        ),
        (
            "steel-thin",
            TripteronParams {
                section: Section::SolidCircle { diameter: 0.05 },
                material: Material::STEEL,
                ..d
            },
        ),
        (
            "hollow-soft-actuator",
            TripteronParams {
                section: Section::HollowCircle {
                    outer: 0.12,
                    inner: 0.09,
                },
                actuator_stiffness: 3e5,
                ..d
            },
        ),
        (
            "rectangle-negative-elbow",
            TripteronParams {
                section: Section::Rectangle {
                    width: 0.08,
                    height: 0.12,
                },
                elbow: Elbow::Negative,
                ..d
            },
        ),
        (
            "split-links",
            TripteronParams {
                elements_per_link: 3,
                actuator_stiffness: 5e7,
                ..d
            },
        ),
    ]
}

/// Every method and MSA solver a caller can ask for, in the order of `ps.METHODS` and the
/// solvers.
pub fn every_method() -> [parastiff::Method; 6] {
    use parastiff::{Method, MsaSolver};
    [
        Method::Vjm,
        Method::VjmFiniteDifference,
        Method::Msa(MsaSolver::Auto),
        Method::Msa(MsaSolver::Chain),
        Method::Msa(MsaSolver::Dense),
        Method::Msa(MsaSolver::Sparse),
    ]
}
