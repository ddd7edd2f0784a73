//! Structure, layer 2: the elastic parts of a leg and the posed leg itself. Materials and
//! sections make a [`beam::Beam`]; a mechanism places beams and joints in the global frame as a
//! [`leg::PosedLeg`], the boundary between kinematics and the stiffness methods.

pub mod beam;
pub mod leg;
pub mod material;
pub mod section;
