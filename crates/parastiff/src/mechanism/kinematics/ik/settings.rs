//! The numerical settings of the inverse kinematics.

/// Numerical settings of the inverse kinematics (`[ik]` in the model file; all optional).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSettings {
    /// Closure residual accepted as zero, relative to the model's size (translation / size,
    /// rotation in rad). Default `1e-12`.
    pub tolerance: f64,
    /// A closed leg is singular when the scale-free measure of its joint twists' rank
    /// (smallest over largest singular value) is at most this. Default `1e-6`.
    pub singularity_tolerance: f64,
}

impl Default for IkSettings {
    fn default() -> Self {
        IkSettings {
            tolerance: 1e-12,
            singularity_tolerance: 1e-6,
        }
    }
}
