//! Mechanism models: any parallel manipulator described as a rigid platform held by serial legs.
//!
//! A [`Model`] is the immutable, validated description of a mechanism (pinocchio's "model"):
//! legs as chains of 1-DOF joints, flexible links and rigid offsets, each written in the
//! current frame of its chain (URDF-style), a base frame per leg in the world and an
//! attachment frame per leg in the platform frame. It is read from a TOML model file
//! (`docs/model-format.md`) or a shipped preset, and it implements
//! [`Mechanism`](crate::mechanism::kinematics::Mechanism): numerical inverse kinematics places
//! every leg for a platform pose, and the stiffness methods see only the resulting posed legs.
//!
//! Solver state (the sparse symbolic analyses, per-thread scratch) lives in the solvers, never
//! here: a `Model` is plain data, `Send + Sync`, cheap to share.
//!
//! Layout of this module (one concept per file):
//! - `format`: the serde schema of the model file, parse errors with key paths and lines,
//!   writing a file back (`to_toml`);
//! - `build`: validation and compilation of a parsed file into a [`Model`] (`chain_spec`:
//!   one chain item);
//! - `describe`: the file describing a model built from parts;
//! - `file_joints`: the joints as the file writes them (universal, spherical, …), for drawing;
//! - `presets`: the shipped model files (`include_str!`);
//! - `pose` (with `kinematics::chain` and `kinematics::ik`): posing a leg by numerical IK.
//!
//! The chain types of the legs ([`ChainItem`], [`ChainJoint`], [`LegModel`]) and the
//! [`IkSettings`] belong to the kinematics below (`kinematics::leg_model`, `kinematics::ik`),
//! which poses them without knowing a `Model`; they are re-exported here.

mod build;
mod chain_spec;
mod describe;
mod file_joints;
pub(crate) mod format;
#[cfg(test)]
mod placement_tests;
mod pose;
mod presets;
mod soundness;
mod source_file;

pub use build::{AXIS_NORM_TOLERANCE, MAX_ELEMENTS_PER_LINK, MIN_LINK_LENGTH, QUATERNION_ROUNDING};
pub use file_joints::FileJoint;

use std::path::Path;
use std::sync::Arc;

use nalgebra::Isometry3;

// The chain types a model's legs are made of, defined by the kinematics that poses them
// (re-exported here, their path before the layers).
pub use crate::mechanism::kinematics::ik::IkSettings;
pub use crate::mechanism::kinematics::leg_model::{ChainItem, ChainJoint, LegModel};

/// The default region and orientation of workspace maps (`[workspace]` in the model file).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceBox {
    /// Lower corner of the box of platform points, m.
    pub min: [f64; 3],
    /// Upper corner, m.
    pub max: [f64; 3],
    /// Platform orientation of the maps, URDF roll–pitch–yaw, rad.
    pub rpy: [f64; 3],
}

/// A parallel mechanism described by legs and a rigid platform: immutable, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Optional display name.
    pub(crate) name: Option<String>,
    /// The legs, in file order.
    pub(crate) legs: Vec<LegModel>,
    /// Optional default map region and orientation.
    pub(crate) workspace: Option<WorkspaceBox>,
    /// IK settings.
    pub(crate) ik: IkSettings,
    /// A length scale of the model (m), for relative tolerances: over the legs, the largest
    /// sum of |base origin|, |attachment origin|, link lengths and rigid offsets.
    pub(crate) size: f64,
    /// The parsed file this model was compiled from, for [`Model::to_toml`]; `None` for a
    /// model built from parts. Not part of equality (see [`Description`]).
    pub(crate) description: Description,
    /// The legs compiled for the IK, seeds evaluated (a function of `legs` and `size`).
    pub(crate) kernels: crate::mechanism::kinematics::ik::LegKernels,
    /// Per leg: valid when posed by construction (a function of `legs`; see `soundness`).
    pub(crate) sound: Vec<bool>,
}

/// The parsed model file behind a [`Model`]. Two models are equal when their compiled
/// content is equal, whatever names their files gave to materials and sections, so this
/// wrapper always compares equal.
#[derive(Debug, Clone, Default)]
pub(crate) struct Description(pub(crate) Option<Arc<format::ModelFile>>);

impl PartialEq for Description {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Model {
    /// The model's name, if the file gave one.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// The legs, in file order.
    pub fn legs(&self) -> &[LegModel] {
        &self.legs
    }

    /// The default map region and orientation, if the file gave one.
    pub fn workspace(&self) -> Option<&WorkspaceBox> {
        self.workspace.as_ref()
    }

    /// The IK settings.
    pub fn ik_settings(&self) -> &IkSettings {
        &self.ik
    }

    /// The model's length scale, m.
    pub fn size(&self) -> f64 {
        self.size
    }
}

impl Model {
    /// A model from already compiled legs (used by `Tripteron::to_model` and by the file
    /// reader after it has checked the file): checks what holds for every model — at least one
    /// leg, unique non-empty leg names, at most
    /// [`MAX_DOF`](crate::mechanism::kinematics::ik::MAX_DOF) joint DOF per leg
    /// ([`Error::TooManyJoints`](crate::Error::TooManyJoints)), one seed value per joint DOF,
    /// finite frames and seeds — and computes the length scale.
    pub fn from_parts(
        name: Option<String>,
        legs: Vec<LegModel>,
        workspace: Option<WorkspaceBox>,
        ik: IkSettings,
    ) -> crate::error::Result<Model> {
        use crate::error::Error;
        let invalid = |reason: String| Error::InvalidModel {
            source_name: name.clone().unwrap_or_default(),
            path: String::new(),
            line: None,
            column: None,
            snippet: None,
            reason,
        };
        if legs.is_empty() {
            return Err(invalid("a model needs at least one leg".into()));
        }
        for (i, leg) in legs.iter().enumerate() {
            if leg.name.is_empty() || legs[..i].iter().any(|l| l.name == leg.name) {
                return Err(invalid(format!(
                    "legs[{i}]: leg names must be non-empty and unique"
                )));
            }
            // The IK kernels go to `MAX_DOF` joints: a larger leg could never be posed.
            if leg.dof() > crate::mechanism::kinematics::ik::MAX_DOF {
                return Err(Error::TooManyJoints {
                    leg: leg.name.clone(),
                    dof: leg.dof(),
                    limit: crate::mechanism::kinematics::ik::MAX_DOF,
                });
            }
            if leg.seed.len() != leg.dof() || leg.seed.iter().any(|v| !v.is_finite()) {
                return Err(invalid(format!(
                    "legs[{i}].seed: {} finite values expected (one per joint DOF)",
                    leg.dof()
                )));
            }
        }
        // Checked here, not only when a file is read: a NaN tolerance would make every IK
        // acceptance and singularity test compare false, i.e. pass unchecked joints.
        let t = ik.tolerance;
        if !(t.is_finite() && t > 0.0 && t < 1.0) {
            return Err(invalid(format!("ik.tolerance: {t} must be in (0, 1)")));
        }
        let t = ik.singularity_tolerance;
        if !(t.is_finite() && (0.0..1.0).contains(&t)) {
            return Err(invalid(format!(
                "ik.singularity_tolerance: {t} must be in [0, 1)"
            )));
        }
        let size = legs.iter().map(reach).fold(0.0, f64::max).max(1e-3);
        Ok(Model {
            name,
            kernels: crate::mechanism::kinematics::ik::LegKernels::new(&legs, size),
            sound: legs.iter().map(soundness::sound_by_construction).collect(),
            legs,
            workspace,
            ik,
            size,
            description: Description(None),
        })
    }

    /// This model, remembering the file it was compiled from.
    pub(crate) fn with_description(mut self, file: format::ModelFile) -> Model {
        self.description = Description(Some(Arc::new(file)));
        self
    }

    /// The model that `file` compiles to, remembering `file` (so that [`Model::to_toml`]
    /// writes exactly these inputs back): for models built in code from their parameters
    /// (`Tripteron::to_model`). A problem is an
    /// [`Error::InvalidModel`](crate::Error::InvalidModel) with its key path (no line).
    pub(crate) fn from_description(file: format::ModelFile) -> crate::error::Result<Model> {
        build::compile(&file).map_err(|p| crate::error::Error::InvalidModel {
            source_name: file.name.clone().unwrap_or_default(),
            path: p.path.to_string(),
            line: None,
            column: None,
            snippet: None,
            reason: p.reason,
        })
    }
}

/// Reading and writing model files (`docs/model-format.md`).
impl Model {
    /// Reads a model from the text of a model file.
    ///
    /// Every problem is an [`Error::InvalidModel`](crate::Error::InvalidModel) with the key
    /// path and the line of the offending entry (`source_name` is empty; [`Model::from_file`]
    /// and [`Model::preset`] fill it in).
    ///
    /// # Example
    /// ```
    /// use parastiff::{Error, Model};
    /// let text = r#"
    /// [materials.steel]
    /// young_modulus = 2.1e11
    /// shear_modulus = 8.1e10
    /// [sections.rod]
    /// shape = "circle"
    /// diameter = 0.02
    /// [[legs]]
    /// name = "A"
    /// base = { xyz = [0, 0, 0] }
    /// attach = { xyz = [0, 0, 0] }
    /// chain = [
    ///   { joint = "prismatic", axis = [0, 0, 1], stiffness = 1e6 },
    ///   { link = [0, 0, 0.5], material = "steel", section = "rod" },
    /// ]
    /// "#;
    /// let model = Model::from_toml_str(text)?;
    /// assert_eq!(model.legs()[0].dof(), 1);
    /// // A typo is an error naming its key path and line.
    /// let bad = text.replace("section = \"rod\"", "sectoin = \"rod\"");
    /// match Model::from_toml_str(&bad) {
    ///     Err(Error::InvalidModel { path, line, .. }) => {
    ///         assert_eq!(path, "legs[0].chain[1]");
    ///         assert_eq!(line, Some(14)); // the link's line
    ///     }
    ///     other => panic!("{other:?}"),
    /// }
    /// # Ok::<(), parastiff::Error>(())
    /// ```
    pub fn from_toml_str(text: &str) -> crate::error::Result<Model> {
        Model::from_source(text, "")
    }

    /// Reads a model file. I/O and encoding errors are
    /// [`Error::InvalidModel`](crate::Error::InvalidModel) too, with the file path as
    /// `source_name` and the operating system's message; so is a path that is not a regular
    /// file (a folder, a FIFO, a device), which is never opened: reading it could block or
    /// never end.
    ///
    /// # Example
    /// ```
    /// use parastiff::{Error, Model};
    /// let err = Model::from_file("/no/such/model.toml").unwrap_err();
    /// assert!(matches!(err, Error::InvalidModel { ref source_name, .. }
    ///     if source_name == "/no/such/model.toml"));
    /// ```
    pub fn from_file(path: impl AsRef<Path>) -> crate::error::Result<Model> {
        let path = path.as_ref();
        let text = source_file::read_model_file(path)?;
        Model::from_source(&text, &path.display().to_string())
    }

    /// A shipped preset by name (see [`Model::presets`]); an unknown name is an
    /// [`Error::InvalidModel`](crate::Error::InvalidModel) listing the presets.
    ///
    /// # Example
    /// ```
    /// use parastiff::Model;
    /// let hexapod = Model::preset("gough-stewart")?;
    /// assert_eq!(hexapod.legs().len(), 6);
    /// assert!(hexapod.legs().iter().all(|leg| leg.dof() == 6));
    /// assert!(Model::preset("delta").is_err());
    /// # Ok::<(), parastiff::Error>(())
    /// ```
    pub fn preset(name: &str) -> crate::error::Result<Model> {
        let source_name = format!("preset {name}");
        match presets::text(name) {
            Some(text) => Model::from_source(text, &source_name),
            None => Err(crate::error::Error::InvalidModel {
                source_name,
                path: String::new(),
                line: None,
                column: None,
                snippet: None,
                reason: format!("unknown preset; the presets are {:?}", presets::NAMES),
            }),
        }
    }

    /// The names of the shipped presets, sorted.
    ///
    /// # Example
    /// ```
    /// assert_eq!(parastiff::Model::presets(), ["gough-stewart", "tripteron", "tripteron-platform"]);
    /// ```
    pub fn presets() -> &'static [&'static str] {
        &presets::NAMES
    }

    /// The model as a model file: `Model::from_toml_str(&m.to_toml()) == Ok(m)`.
    ///
    /// A model read from a file (a preset too) writes that file back (without its comments,
    /// floats in their shortest exact form), and so does `Tripteron::to_model()` (compiled
    /// from a file of its parameters): reading it back compiles the same model bit for bit.
    /// A model built from parts ([`Model::from_parts`]) is described from its compiled
    /// content: frames exactly (`xyz` + `quaternion`), each link's rigidities as a material
    /// and section that reproduce them; that round trip is exact up to the rounding of those
    /// conversions (about 1e-15 relative). A link is written by its end point, so its local
    /// frame comes back as the format's rule (see [`ChainItem::Link`]).
    ///
    /// Model equality compares the compiled content only (not material or section names).
    ///
    /// # Example
    /// ```
    /// use parastiff::Model;
    /// let m = Model::preset("tripteron")?;
    /// assert_eq!(Model::from_toml_str(&m.to_toml())?, m);
    /// # Ok::<(), parastiff::Error>(())
    /// ```
    pub fn to_toml(&self) -> String {
        match &self.description.0 {
            Some(file) => format::write(file),
            None => format::write(&describe::describe(self)),
        }
    }

    fn from_source(text: &str, source_name: &str) -> crate::error::Result<Model> {
        let file = format::parse(text).map_err(|f| crate::error::Error::InvalidModel {
            source_name: source_name.to_owned(),
            path: f.path.to_string(),
            line: f.line,
            column: f.column,
            snippet: f.snippet.map(String::into_boxed_str),
            reason: f.reason,
        })?;
        build::compile(&file).map_err(|p| crate::error::Error::InvalidModel {
            source_name: source_name.to_owned(),
            path: p.path.to_string(),
            line: format::line_of(text, &p.path),
            column: None,
            snippet: None,
            reason: p.reason,
        })
    }
}

/// The length scale of `leg` (m): its links' lengths and the distances its rigid offsets
/// span, plus its base's and attachment's offsets. The model's size (the largest) divides
/// translations in the IK's residual and singularity measure. Consecutive rigid offsets count
/// by the distance they span together: `+1e6 m` then `−1e6 m` changes no geometry, and made
/// every other leg's measure 10⁶ times too small (every pose singular, another leg blamed).
fn reach(leg: &LegModel) -> f64 {
    let mut chain = 0.0;
    let mut offset: Option<Isometry3<f64>> = None;
    for item in &leg.chain {
        match item {
            ChainItem::Rigid(iso) => offset = Some(offset.map_or(*iso, |o| o * iso)),
            other => {
                if let Some(o) = offset.take() {
                    chain += o.translation.vector.norm();
                }
                if let ChainItem::Link { beam, .. } = other {
                    chain += beam.length;
                }
            }
        }
    }
    if let Some(o) = offset {
        chain += o.translation.vector.norm();
    }
    chain + leg.base.translation.vector.norm() + leg.attach.translation.vector.norm()
}
