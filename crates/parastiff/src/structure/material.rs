//! Isotropic linear-elastic materials.

use crate::error::{Result, positive};

/// An isotropic linear-elastic material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus `E`, Pa.
    pub young_modulus: f64,
    /// Shear (Coulomb) modulus `G`, Pa.
    pub shear_modulus: f64,
}

impl Material {
    /// The paper's aluminium: `E = 7.0e10` Pa, `G = 2.55e10` Pa.
    pub const ALUMINIUM: Material = Material {
        young_modulus: 7.0e10,
        shear_modulus: 2.55e10,
    };

    /// Structural steel: `E = 2.1e11` Pa, `G = 8.1e10` Pa.
    pub const STEEL: Material = Material {
        young_modulus: 2.1e11,
        shear_modulus: 8.1e10,
    };

    /// Checks that both moduli are finite and positive.
    pub fn validate(&self) -> Result<()> {
        positive("young_modulus", self.young_modulus)?;
        positive("shear_modulus", self.shear_modulus).map(|_| ())
    }
}

impl Default for Material {
    /// [`Material::ALUMINIUM`], the paper's.
    fn default() -> Self {
        Material::ALUMINIUM
    }
}
