//! Legs compiled for the numerical IK with their seeds evaluated: pose-independent model
//! data, built once with a [`Model`](crate::Model) (see [`LegKernels`]).

use nalgebra::{Isometry3, Rotation3};

use super::closure::{Axis, CompiledLeg, Frame};
use super::gram::Factor;
use super::sincos::sin_cos;
use super::start::Start;
use super::{LegSolution, MAX_DOF, Point, Solver, Turns, rank_measure, solve_leg};
use crate::error::{Error, Result};
use crate::mechanism::kinematics::ik::IkSettings;
use crate::mechanism::kinematics::leg_model::{ChainItem, LegModel};

/// A leg compiled for `N` joints, with its seed evaluated (pose-independent model data).
#[derive(Debug, Clone)]
pub(super) struct Kernel<const N: usize> {
    compiled: CompiledLeg<N>,
    seed: Point<N>,
    /// The Gauss–Newton factor of the seed's twists (`None`: not positive definite).
    seed_factor: Option<Factor<N>>,
    /// The closed-form start of a leg of a recognised shape.
    start: Option<Start>,
    /// The rank measure of the seed's twists (NaN for a padded leg: no branch test).
    seed_measure: f64,
}

impl<const N: usize> Kernel<N> {
    /// `leg` (at most `N` joints, one seed value per joint) with length scale `size`; with
    /// its closed-form start if `closed_form` and the leg has one.
    fn new(leg: &LegModel, size: f64, closed_form: bool) -> Self {
        let compiled = CompiledLeg::new(leg, size);
        let mut q = [0.0; N];
        q[..leg.seed.len()].copy_from_slice(&leg.seed);
        let at = compiled.evaluate(&q);
        let seed_measure = if N <= 6 && leg.seed.len() == N {
            rank_measure(&at.jac)
        } else {
            f64::NAN
        };
        Kernel {
            seed_factor: Factor::new(&at.jac, 0.0),
            seed_measure,
            start: Start::recognise(leg).filter(|_| closed_form),
            compiled,
            seed: Point { q, at },
        }
    }

    fn solve(
        &self,
        leg: &LegModel,
        target: &Isometry3<f64>,
        settings: &IkSettings,
        turns: &mut Turns,
    ) -> Result<LegSolution> {
        let solver = Solver {
            leg,
            compiled: &self.compiled,
            seed: &self.seed,
            seed_factor: self.seed_factor.as_ref(),
            start: self.start.as_ref(),
            seed_measure: self.seed_measure,
            dof: leg.seed.len(),
        };
        solver.solve(target, settings, turns)
    }
}

/// One leg compiled for the IK, for its joint count as a constant (so that the kernels
/// unroll; larger legs are padded to [`MAX_DOF`]).
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // one per leg, built with the model: size is irrelevant
pub(super) enum LegKernel {
    D0(Kernel<0>),
    D1(Kernel<1>),
    D2(Kernel<2>),
    D3(Kernel<3>),
    D4(Kernel<4>),
    D5(Kernel<5>),
    D6(Kernel<6>),
    Padded(Box<Kernel<MAX_DOF>>),
}

impl LegKernel {
    /// `leg` compiled with length scale `size`.
    ///
    /// # Errors
    /// [`Error::InvalidModel`] for a leg with more than [`MAX_DOF`] joints or a seed of the
    /// wrong length.
    pub(super) fn new(leg: &LegModel, size: f64) -> Result<Self> {
        Self::build(leg, size, true)
    }

    /// [`new`](Self::new) without the closed-form start (the continuation from the seed
    /// only, which the start must agree with).
    #[cfg(test)]
    pub(super) fn from_seed_only(leg: &LegModel, size: f64) -> Result<Self> {
        Self::build(leg, size, false)
    }

    /// Whether the leg has a closed-form start.
    #[cfg(test)]
    pub(super) fn has_start(&self) -> bool {
        match self {
            LegKernel::D3(k) => k.start.is_some(),
            LegKernel::D4(k) => k.start.is_some(),
            LegKernel::D6(k) => k.start.is_some(),
            _ => false,
        }
    }

    /// The closed-form start's joint values for platform pose `target`, if any.
    #[cfg(test)]
    pub(super) fn guess(&self, leg: &LegModel, target: &Isometry3<f64>) -> Option<Vec<f64>> {
        let goal = target * leg.attach;
        match self {
            LegKernel::D3(k) => k.start?.guess::<3>(&goal).map(|q| q.to_vec()),
            LegKernel::D4(k) => k.start?.guess::<4>(&goal).map(|q| q.to_vec()),
            LegKernel::D6(k) => k.start?.guess::<6>(&goal).map(|q| q.to_vec()),
            _ => None,
        }
    }

    fn build(leg: &LegModel, size: f64, closed_form: bool) -> Result<Self> {
        let dof = leg.dof();
        if dof > MAX_DOF || leg.seed.len() != dof {
            return Err(Error::InvalidModel {
                source_name: String::new(),
                path: format!("leg {}", leg.name),
                line: None,
                column: None,
                snippet: None,
                reason: format!(
                    "the IK needs one seed value per joint and at most {MAX_DOF} joints"
                ),
            });
        }
        Ok(match dof {
            0 => LegKernel::D0(Kernel::new(leg, size, closed_form)),
            1 => LegKernel::D1(Kernel::new(leg, size, closed_form)),
            2 => LegKernel::D2(Kernel::new(leg, size, closed_form)),
            3 => LegKernel::D3(Kernel::new(leg, size, closed_form)),
            4 => LegKernel::D4(Kernel::new(leg, size, closed_form)),
            5 => LegKernel::D5(Kernel::new(leg, size, closed_form)),
            6 => LegKernel::D6(Kernel::new(leg, size, closed_form)),
            _ => LegKernel::Padded(Box::new(Kernel::new(leg, size, closed_form))),
        })
    }

    pub(super) fn solve(
        &self,
        leg: &LegModel,
        target: &Isometry3<f64>,
        settings: &IkSettings,
    ) -> Result<LegSolution> {
        self.solve_into(leg, target, settings, &mut [[0.0; 2]; MAX_DOF])
    }

    /// [`solve`](Self::solve), with the solution's [`Turns`].
    fn solve_into(
        &self,
        leg: &LegModel,
        target: &Isometry3<f64>,
        settings: &IkSettings,
        turns: &mut Turns,
    ) -> Result<LegSolution> {
        match self {
            LegKernel::D0(k) => k.solve(leg, target, settings, turns),
            LegKernel::D1(k) => k.solve(leg, target, settings, turns),
            LegKernel::D2(k) => k.solve(leg, target, settings, turns),
            LegKernel::D3(k) => k.solve(leg, target, settings, turns),
            LegKernel::D4(k) => k.solve(leg, target, settings, turns),
            LegKernel::D5(k) => k.solve(leg, target, settings, turns),
            LegKernel::D6(k) => k.solve(leg, target, settings, turns),
            LegKernel::Padded(k) => k.solve(leg, target, settings, turns),
        }
    }
}

/// What placing a leg needs of its fixed data, decoded once with the model: the base frame
/// ([`Frame::of`]) and each joint's axis ([`Axis::of`]), chain order.
#[derive(Debug, Clone)]
pub(crate) struct Placement {
    /// `Frame::of(&leg.base)`.
    pub base: Frame,
    /// `Axis::of` of every joint's axis.
    pub axes: Vec<Axis>,
    /// Whether each link's beam frame is its current frame (`local` the identity), chain
    /// order: decided once, not by comparing nine numbers per link and pose.
    pub plain_links: Vec<bool>,
}

impl Placement {
    /// The placement data of `leg`.
    pub(crate) fn of(leg: &LegModel) -> Self {
        let axes = leg.chain.iter().filter_map(|item| match item {
            ChainItem::Joint(j) => Some(Axis::of(&j.axis)),
            _ => None,
        });
        let plain_links = leg.chain.iter().filter_map(|item| match item {
            ChainItem::Link { local, .. } => Some(*local == Rotation3::identity()),
            _ => None,
        });
        Placement {
            base: Frame::of(&leg.base),
            axes: axes.collect(),
            plain_links: plain_links.collect(),
        }
    }
}

/// Every leg of a model compiled for the IK with its seed evaluated, built once with the
/// model (the model is immutable, so this is model data, not state across poses: a pose's
/// result is the same bits as [`solve_leg`]'s), with each leg's [`Placement`]. Compares
/// equal always: it is a function of the legs and the size, which the model compares.
#[derive(Debug, Clone, Default)]
pub(crate) struct LegKernels {
    kernels: Vec<Option<LegKernel>>,
    placements: Vec<Placement>,
}

impl PartialEq for LegKernels {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl LegKernels {
    /// The kernels of `legs` with length scale `size` (`None` for a leg the IK rejects;
    /// solving it gives [`solve_leg`]'s error).
    pub(crate) fn new(legs: &[LegModel], size: f64) -> Self {
        LegKernels {
            kernels: legs.iter().map(|l| LegKernel::new(l, size).ok()).collect(),
            placements: legs.iter().map(Placement::of).collect(),
        }
    }

    /// The [`Placement`] of the model's leg number `i`, if built.
    pub(crate) fn placement(&self, i: usize) -> Option<&Placement> {
        self.placements.get(i)
    }

    /// [`solve_leg`] for `leg`, the model's leg number `i`, with the solution's [`Turns`].
    ///
    /// # Errors
    /// As [`solve_leg`].
    pub(crate) fn solve(
        &self,
        i: usize,
        leg: &LegModel,
        target: &Isometry3<f64>,
        size: f64,
        settings: &IkSettings,
        turns: &mut Turns,
    ) -> Result<LegSolution> {
        match self.kernels.get(i) {
            Some(Some(kernel)) => kernel.solve_into(leg, target, settings, turns),
            _ => {
                let solution = solve_leg(leg, target, size, settings)?;
                // As the evaluation would have them (the same function of the same values).
                for (turn, &q) in turns.iter_mut().zip(solution.joints()) {
                    let (s, c) = sin_cos(q);
                    *turn = [s, c];
                }
                Ok(solution)
            }
        }
    }
}
