//! The Tripteron of the paper: three orthogonal P-R-R-R legs (`docs/conventions.md`, paper
//! eqs. 1–7, 9–10).
//!
//! Its one-pose methods (`stiffness`, `deflection`, `max_deflection`, `condition_number`) are
//! defined in the evaluation layer (`evaluation/mechanisms.rs`), which knows
//! [`Method`](crate::Method).

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::{Error, Result, TwoLinkDetail, finite, positive};
use crate::mechanism::kinematics::ik::IkSettings;
use crate::mechanism::kinematics::planar::{Elbow, TwoLinkChain, TwoLinkReach, TwoLinkSolution};
use crate::mechanism::kinematics::{IntoPose, Mechanism, pose_of};
use crate::mechanism::model::Model;
use crate::structure::beam::Beam;
use crate::structure::leg::PosedLeg;
use crate::structure::material::Material;
use crate::structure::section::Section;

mod model_file;
mod posing;

/// One of the Tripteron's legs, named after its actuator axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TripteronLeg {
    /// Actuator along +X on the line `y = 1, z = 0`.
    X,
    /// Actuator along +Y on the line `x = 0, z = 1`.
    Y,
    /// Actuator along +Z on the line `x = y = 0` (its base frame is the global frame).
    Z,
}

impl TripteronLeg {
    /// The legs in the order the mechanism lists them.
    pub const ALL: [TripteronLeg; 3] = [TripteronLeg::X, TripteronLeg::Y, TripteronLeg::Z];

    /// `"X"`, `"Y"` or `"Z"`.
    pub fn name(self) -> &'static str {
        match self {
            TripteronLeg::X => "X",
            TripteronLeg::Y => "Y",
            TripteronLeg::Z => "Z",
        }
    }

    /// `T_base`: from the global frame to the leg's local frame (its `z` is the actuator axis).
    ///
    /// `Z`: identity; `Y`: `T_z(1) R_x(−π/2)`; `X`: `T_y(1) R_y(π/2) R_z(π)`.
    pub fn base(self) -> Isometry3<f64> {
        match self {
            TripteronLeg::Z => Isometry3::identity(),
            TripteronLeg::Y => Isometry3::from_parts(
                Translation3::new(0.0, 0.0, 1.0),
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -FRAC_PI_2),
            ),
            TripteronLeg::X => Isometry3::from_parts(
                Translation3::new(0.0, 1.0, 0.0),
                UnitQuaternion::from_axis_angle(&Vector3::y_axis(), FRAC_PI_2)
                    * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI),
            ),
        }
    }

    /// The actuator axis in the global frame (unit).
    pub fn axis(self) -> Unit<Vector3<f64>> {
        Unit::new_normalize(self.base().rotation * Vector3::z())
    }
}

/// The joint coordinates of one leg: actuator displacement `d` (m) and passive angles
/// `q = [q₁, q₂, q₃]` (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegJoints {
    /// Actuator displacement `d`, m.
    pub d: f64,
    /// Passive joint angles `[q₁, q₂, q₃]`, rad, with `q₃ = −q₁ − q₂`.
    pub q: [f64; 3],
}

/// Every parameter of a Tripteron. [`Default`] gives the paper's robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TripteronParams {
    /// Link lengths `[l₁, l₂]`, m (paper: 0.75, 0.75).
    pub link_lengths: [f64; 2],
    /// Link cross-section (paper: solid circle, 0.15 m).
    pub section: Section,
    /// Link material (paper: aluminium, `E = 7e10`, `G = 2.55e10` Pa).
    pub material: Material,
    /// Actuator stiffness `k_a`, N/m (paper: 1e6).
    pub actuator_stiffness: f64,
    /// Elbow branch of every leg (paper: `sin q₂ > 0`).
    pub elbow: Elbow,
    /// Beam elements per flexible link in MSA (`≥ 1`; does not change the result).
    pub elements_per_link: usize,
    /// A leg is declared singular when `|sin q₂| ≤ singularity_tolerance` (default 1e-6).
    pub singularity_tolerance: f64,
}

impl Default for TripteronParams {
    fn default() -> Self {
        TripteronParams {
            link_lengths: [0.75, 0.75],
            section: Section::default(),
            material: Material::ALUMINIUM,
            actuator_stiffness: 1e6,
            elbow: Elbow::Positive,
            elements_per_link: 1,
            singularity_tolerance: 1e-6,
        }
    }
}

impl TripteronParams {
    /// Checks every parameter: finite and positive lengths, section, moduli and stiffness,
    /// and finite positive rigidities and beam compliances derived from them;
    /// `1 ≤ elements_per_link ≤`
    /// [`MAX_ELEMENTS_PER_LINK`](crate::stiffness::msa::MAX_ELEMENTS_PER_LINK); `0 ≤
    /// singularity_tolerance < 1`.
    pub fn validate(&self) -> Result<()> {
        positive("link_length_1", self.link_lengths[0])?;
        positive("link_length_2", self.link_lengths[1])?;
        self.section.validate()?;
        self.material.validate()?;
        positive("actuator_stiffness", self.actuator_stiffness)?;
        if self.elements_per_link == 0 {
            return Err(Error::InvalidParameter {
                name: "elements_per_link",
                value: 0.0,
                reason: "must be >= 1",
            });
        }
        if self.elements_per_link > crate::stiffness::msa::MAX_ELEMENTS_PER_LINK {
            return Err(Error::InvalidParameter {
                name: "elements_per_link",
                value: self.elements_per_link as f64,
                reason: crate::stiffness::msa::SUBDIVISION_REASON,
            });
        }
        for l in self.link_lengths {
            // The link and each of its MSA elements must have finite positive rigidities,
            // stiffnesses and compliances.
            Beam::new(l, &self.section, &self.material)?;
            Beam::new(
                l / self.elements_per_link as f64,
                &self.section,
                &self.material,
            )?;
        }
        let tol = finite("singularity_tolerance", self.singularity_tolerance)?;
        if !(0.0..1.0).contains(&tol) {
            return Err(Error::InvalidParameter {
                name: "singularity_tolerance",
                value: tol,
                reason: "must be in [0, 1)",
            });
        }
        Ok(())
    }
}

/// The Tripteron parallel manipulator (`docs/conventions.md`, "The legs"): legs X, Y, Z,
/// workspace the cube `[0, 1]³` m.
///
/// # Example
/// ```
/// use parastiff::{Method, MsaSolver, Tripteron};
/// let robot = Tripteron::default();
/// let k_vjm = robot.stiffness([0.5, 0.5, 0.5], Method::Vjm)?;
/// let k_msa = robot.stiffness([0.5, 0.5, 0.5], Method::Msa(MsaSolver::Sparse))?;
/// assert!((k_vjm - k_msa).amax() <= 1e-11 * k_vjm.amax());
/// // At the cube centre the three translational compliances are equal (≈ 1.203e-6 m/N).
/// let c = k_vjm.cholesky().unwrap().inverse();
/// assert!((c[(0, 0)] - 1.203e-6).abs() < 1e-9 && (c[(0, 0)] - c[(2, 2)]).abs() < 1e-18);
/// # Ok::<(), parastiff::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Tripteron {
    params: TripteronParams,
    /// Links 1 and 2 (lengths and rigidities), computed once from the parameters.
    links: [Beam; 2],
    /// [`TripteronLeg::base`] and [`TripteronLeg::axis`] of legs X, Y, Z, computed once
    /// (posing reads them per pose).
    frames: [(Isometry3<f64>, Unit<Vector3<f64>>); 3],
    /// The legs' planar 2R chain, formed once from the link lengths and the elbow branch.
    chain: TwoLinkChain,
    /// The base frames again, one leg per lane (posing rotates the three legs at once).
    frame_lanes: posing::FrameLanes,
}

impl Default for Tripteron {
    /// The paper's robot.
    fn default() -> Self {
        Tripteron::new(TripteronParams::default()).expect("the default parameters are valid")
    }
}

impl PartialEq for Tripteron {
    fn eq(&self, other: &Self) -> bool {
        self.params == other.params
    }
}

impl Tripteron {
    /// A Tripteron with the given parameters, validated.
    ///
    /// # Example
    /// ```
    /// use parastiff::{Error, Tripteron, TripteronParams};
    /// let bad = TripteronParams { actuator_stiffness: -1.0, ..Default::default() };
    /// assert!(matches!(Tripteron::new(bad), Err(Error::InvalidParameter { .. })));
    /// ```
    pub fn new(params: TripteronParams) -> Result<Self> {
        params.validate()?;
        let link = |l| Beam::new(l, &params.section, &params.material);
        let frames = TripteronLeg::ALL.map(|leg| (leg.base(), leg.axis()));
        Ok(Tripteron {
            links: [link(params.link_lengths[0])?, link(params.link_lengths[1])?],
            frame_lanes: posing::FrameLanes::new([&frames[0].0, &frames[1].0, &frames[2].0]),
            frames,
            chain: TwoLinkChain::new(params.link_lengths[0], params.link_lengths[1], params.elbow),
            params,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &TripteronParams {
        &self.params
    }

    /// Robot inverse kinematics (eq. 2) plus each leg's (eqs. 3–7), legs in order X, Y, Z.
    pub fn inverse_kinematics(&self, p: impl Into<Point3<f64>>) -> Result<[LegJoints; 3]> {
        let p = checked_point(p.into())?;
        let mut out = [LegJoints {
            d: 0.0,
            q: [0.0; 3],
        }; 3];
        for (o, leg) in out.iter_mut().zip(TripteronLeg::ALL) {
            *o = self.leg_inverse_kinematics(leg, &p)?;
        }
        Ok(out)
    }

    /// One leg's inverse kinematics: `d` is the platform coordinate along the actuator
    /// (eq. 2), the passive angles solve the planar 2R problem in the leg frame (eqs. 3–7).
    pub fn leg_inverse_kinematics(&self, leg: TripteronLeg, p: &Point3<f64>) -> Result<LegJoints> {
        let (d, s) = self.leg_solution(leg, p)?;
        let (q1, q2) = (s.q1(), s.q2());
        Ok(LegJoints {
            d,
            q: [q1, q2, -q1 - q2],
        })
    }

    /// The actuator displacement and the planar solution of one leg, checked for reach and
    /// singularity.
    fn leg_solution(&self, leg: TripteronLeg, p: &Point3<f64>) -> Result<(f64, TwoLinkSolution)> {
        let local = self.local(leg, p);
        let [reach] = self.chain.solve_each([(local.x, local.y)]);
        self.checked_solution(leg, &local, reach)
    }

    /// The platform point `p` in the base frame of `leg` (`Isometry3::inverse_transform_point`
    /// of [`TripteronLeg::base`], bit for bit; written once, over lanes, for posing).
    #[inline]
    fn local(&self, leg: TripteronLeg, p: &Point3<f64>) -> Point3<f64> {
        let (q, t) = (
            self.frame_lanes.quaternion(leg as usize),
            self.frame_lanes.origin(leg as usize),
        );
        Point3::from(posing::to_local(q, t, &[p.x, p.y, p.z]))
    }

    /// The actuator displacement and the planar solution `reach` of `leg` at the platform
    /// point `local` (leg frame), checked for reach and singularity.
    #[inline(always)]
    fn checked_solution(
        &self,
        leg: TripteronLeg,
        local: &Point3<f64>,
        reach: TwoLinkReach,
    ) -> Result<(f64, TwoLinkSolution)> {
        let solution = match reach {
            TwoLinkReach::Reached(s) => s,
            TwoLinkReach::OutOfReach => return Err(self.out_of_reach(leg, local)),
        };
        if solution.sin_q2.abs() <= self.params.singularity_tolerance {
            return Err(self.singular(leg, local, solution.sin_q2));
        }
        Ok((local.z, solution))
    }

    /// The error of a leg whose platform point, `local` in its base frame, is out of the
    /// planar chain's reach.
    #[cold]
    fn out_of_reach(&self, leg: TripteronLeg, local: &Point3<f64>) -> Error {
        let detail = self.two_link_detail(local, f64::NAN);
        let [l1, l2] = self.params.link_lengths;
        // The least-squares residual of the closure: how far outside the annulus, over the
        // length scale of the equivalent model.
        let excess = (detail.distance - (l1 + l2)).max((l1 - l2).abs() - detail.distance);
        Error::Unreachable {
            leg: leg.name().to_owned(),
            residual: excess / self.size(),
            tolerance: IkSettings::default().tolerance,
            detail: Some(detail),
        }
    }

    /// The error of a leg whose planar chain is singular (`|sin q₂|` within the tolerance).
    #[cold]
    fn singular(&self, leg: TripteronLeg, local: &Point3<f64>, sin_q2: f64) -> Error {
        Error::Singular {
            leg: leg.name().to_owned(),
            measure: sin_q2.abs(),
            tolerance: self.params.singularity_tolerance,
            detail: Some(self.two_link_detail(local, sin_q2)),
        }
    }

    /// The planar chain's diagnosis for an error, at the platform point `local` (leg frame).
    fn two_link_detail(&self, local: &Point3<f64>, sin_q2: f64) -> TwoLinkDetail {
        let [l1, l2] = self.params.link_lengths;
        TwoLinkDetail {
            distance: (local.x * local.x + local.y * local.y).sqrt(),
            inner_reach: (l1 - l2).abs(),
            reach: l1 + l2,
            sin_q2,
        }
    }

    /// Leg forward kinematics (eq. 1):
    /// `T = T_base T_z(d) R_z(q₁) T_x(l₁) R_z(q₂) T_x(l₂) R_z(q₃) T_tool`, global frame.
    pub fn leg_forward(&self, leg: TripteronLeg, joints: &LegJoints) -> Isometry3<f64> {
        self.leg_forward_virtual(leg, joints, &[0.0; 13])
    }

    /// Leg forward kinematics with the 13 virtual joints of VJM (eqs. 9–10):
    /// `T = T_base T_z(d) T_z(θ₁) R_z(q₁) T_x(l₁) T₃D(θ₂…₇) R_z(q₂) T_x(l₂) T₃D(θ₈…₁₃) R_z(q₃) T_tool`
    /// with `T₃D(θ) = T_x T_y T_z R_x R_y R_z`.
    pub fn leg_forward_virtual(
        &self,
        leg: TripteronLeg,
        joints: &LegJoints,
        theta: &[f64; 13],
    ) -> Isometry3<f64> {
        let [l1, l2] = self.params.link_lengths;
        let tz = |v: f64| Isometry3::translation(0.0, 0.0, v);
        let tx = |v: f64| Isometry3::translation(v, 0.0, 0.0);
        let rz = |v: f64| rotation(Vector3::z_axis(), v);
        let t3d = |t: &[f64]| {
            Isometry3::translation(t[0], t[1], t[2])
                * rotation(Vector3::x_axis(), t[3])
                * rotation(Vector3::y_axis(), t[4])
                * rotation(Vector3::z_axis(), t[5])
        };
        let base = leg.base();
        let tool = Isometry3::from_parts(Translation3::identity(), base.rotation.inverse());
        base * tz(joints.d)
            * tz(theta[0])
            * rz(joints.q[0])
            * tx(l1)
            * t3d(&theta[1..7])
            * rz(joints.q[1])
            * tx(l2)
            * t3d(&theta[7..13])
            * rz(joints.q[2])
            * tool
    }

    /// The three legs placed in the global frame at platform pose `pose` (order X, Y, Z).
    pub fn posed_legs(&self, pose: impl IntoPose) -> Result<Vec<PosedLeg>> {
        self.pose_legs(&pose_of(self, pose))
    }

    /// The length scale of the equivalent [`Model`] (`1 + l₁ + l₂`, m: the largest base
    /// offset plus the links), for relative residuals.
    fn size(&self) -> f64 {
        1.0 + self.params.link_lengths[0] + self.params.link_lengths[1]
    }

    /// The equivalent [`Model`]: legs X, Y, Z with [`TripteronLeg::base`], each the chain
    /// `P(z, elastic k_a) R(z) link[l₁,0,0] R(z) link[l₂,0,0] R(z)` with the attachment
    /// rotation equal to the base rotation at the platform point, seeds on the elbow branch of
    /// `params.elbow` (the closed-form solution at the cube centre when it is reachable), the
    /// section, material and elements of the parameters, and the singularity tolerance
    /// carried over. It is compiled from a model file of these parameters (frames as exact
    /// quaternions), which its [`Model::to_toml`] writes: `Model::from_toml_str(&m.to_toml())`
    /// is `m` again, with the same stiffness bit for bit.
    ///
    /// # Example
    /// ```
    /// use parastiff::{Method, Tripteron};
    /// let robot = Tripteron::default();
    /// let model = robot.to_model();
    /// let (a, b) = (robot.stiffness([0.3, 0.6, 0.4], Method::Vjm)?, model.stiffness([0.3, 0.6, 0.4], Method::Vjm)?);
    /// assert!((a - b).amax() <= 1e-10 * a.amax());
    /// # Ok::<(), parastiff::Error>(())
    /// ```
    pub fn to_model(&self) -> Model {
        // Compiled from a model file of the parameters, which the model keeps: its `to_toml`
        // writes those inputs, and reading them back gives this model bit for bit.
        Model::from_description(model_file::model_file(self))
            .expect("a validated Tripteron gives a valid model")
    }

    /// The seed of one leg of [`to_model`](Self::to_model): its closed-form joints at the
    /// cube centre, or a bent elbow (`q₂ = ±π/2`) on the chosen branch when the centre is out
    /// of reach or singular.
    fn seed(&self, leg: TripteronLeg) -> Vec<f64> {
        match self.leg_inverse_kinematics(leg, &Point3::new(0.5, 0.5, 0.5)) {
            Ok(j) => vec![j.d, j.q[0], j.q[1], j.q[2]],
            Err(_) => {
                let q2 = self.params.elbow.sign() * FRAC_PI_2;
                vec![0.5, -q2 / 2.0, q2, -q2 / 2.0]
            }
        }
    }
}

fn rotation(axis: Unit<Vector3<f64>>, angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&axis, angle),
    )
}

fn checked_point(p: Point3<f64>) -> Result<Point3<f64>> {
    for (name, v) in ["x", "y", "z"].into_iter().zip(p.iter()) {
        finite(name, *v)?;
    }
    Ok(p)
}
