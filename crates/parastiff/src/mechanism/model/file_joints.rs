//! The joints of a model's legs as its file writes them: a universal joint compiles to two
//! 1-DOF revolutes and a spherical joint to three ([`ChainJoint`](super::ChainJoint)), so the
//! compiled chain no longer says which revolutes form one joint. Drawings (`parastiff show`)
//! need that, to draw and name each joint as what it is.

use super::format::JointType;
use super::{ChainItem, Model};

/// One joint of a leg as the model file writes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FileJoint {
    /// `"prismatic"`, `"revolute"`, `"universal"` or `"spherical"`.
    pub kind: &'static str,
    /// Its joint DOFs: 1, 2 (universal) or 3 (spherical), consecutive in the leg's chain.
    pub dof: usize,
}

impl Model {
    /// Per leg (model order), its joints as the model file writes them, in chain order; their
    /// DOFs, in order, are the leg's chain joints (the values of
    /// [`inverse_kinematics`](Model::inverse_kinematics), the joint elements of
    /// [`posed_legs`](Model::posed_legs)). A model built from parts, with no file behind it,
    /// has one 1-DOF joint per chain joint.
    ///
    /// # Example
    /// ```
    /// use parastiff::Model;
    /// let gs = Model::preset("gough-stewart")?;
    /// let kinds: Vec<_> = gs.file_joints()[0].iter().map(|j| (j.kind, j.dof)).collect();
    /// assert_eq!(kinds, [("universal", 2), ("prismatic", 1), ("spherical", 3)]);
    /// # Ok::<(), parastiff::Error>(())
    /// ```
    pub fn file_joints(&self) -> Vec<Vec<FileJoint>> {
        self.legs
            .iter()
            .enumerate()
            .map(|(i, leg)| {
                let from_file = self.description.0.as_ref().and_then(|f| f.legs.get(i));
                let written: Option<Vec<FileJoint>> = from_file.map(|spec| {
                    spec.chain
                        .iter()
                        .filter_map(|item| item.joint)
                        .map(|t| FileJoint {
                            kind: t.keyword(),
                            dof: match t {
                                JointType::Universal => 2,
                                JointType::Spherical => 3,
                                JointType::Prismatic | JointType::Revolute => 1,
                            },
                        })
                        .collect()
                });
                // The file's joints, when they account for the compiled chain's DOFs (always,
                // for a model compiled from its file).
                match written {
                    Some(j) if j.iter().map(|j| j.dof).sum::<usize>() == leg.dof() => j,
                    _ => leg
                        .chain
                        .iter()
                        .filter_map(|item| match item {
                            ChainItem::Joint(j) => Some(FileJoint {
                                kind: j.kind.name(),
                                dof: 1,
                            }),
                            _ => None,
                        })
                        .collect(),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_joints_account_for_every_chain_joint() {
        for name in Model::presets() {
            let m = Model::preset(name).unwrap();
            for (joints, leg) in m.file_joints().iter().zip(m.legs()) {
                assert_eq!(
                    joints.iter().map(|j| j.dof).sum::<usize>(),
                    leg.dof(),
                    "{name}"
                );
            }
        }
    }

    #[test]
    fn a_model_from_parts_has_one_dof_joints() {
        let gs = Model::preset("gough-stewart").unwrap();
        let parts = Model::from_parts(None, gs.legs().to_vec(), None, *gs.ik_settings()).unwrap();
        let joints = &parts.file_joints()[0];
        assert_eq!(joints.len(), gs.legs()[0].dof());
        assert!(joints.iter().all(|j| j.dof == 1));
        assert_eq!(joints[2].kind, "prismatic");
    }
}
