//! Beam cross-sections and their properties `A, I_y, I_z, J`.

use crate::error::{Error, Result, positive};

/// The cross-section of a beam, in the beam's local `y`–`z` plane (local `x` runs along the
/// beam). All dimensions in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Section {
    /// A solid circle of the given diameter (the paper's links, `d = 0.15` m).
    SolidCircle {
        /// Diameter, m.
        diameter: f64,
    },
    /// A tube: circle of `outer` diameter with a concentric hole of `inner` diameter.
    HollowCircle {
        /// Outer diameter, m.
        outer: f64,
        /// Inner diameter, m (`0 ≤ inner < outer`).
        inner: f64,
    },
    /// A solid rectangle: `width` along the local `y` axis, `height` along the local `z` axis.
    Rectangle {
        /// Extent along local `y`, m.
        width: f64,
        /// Extent along local `z`, m.
        height: f64,
    },
}

/// The stiffness-relevant properties of a [`Section`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionProperties {
    /// Area `A`, m².
    pub area: f64,
    /// Second moment about the local `y` axis, `I_y = ∫ z² dA`, m⁴ (bending in the `x`–`z` plane).
    pub i_y: f64,
    /// Second moment about the local `z` axis, `I_z = ∫ y² dA`, m⁴ (bending in the `x`–`y` plane).
    pub i_z: f64,
    /// Torsion constant `J`, m⁴ (`= I_y + I_z` for circles).
    pub j: f64,
}

impl Default for Section {
    /// The paper's link: a solid circle of diameter 0.15 m.
    fn default() -> Self {
        Section::SolidCircle { diameter: 0.15 }
    }
}

impl Section {
    /// Checks the dimensions: finite, positive, and `inner < outer` for a tube; and that the
    /// derived `A, I_y, I_z, J` are finite and positive (no overflow or underflow, e.g. for a
    /// diameter of 1e308 or 1e-308), naming the dimension responsible.
    ///
    /// # Example
    /// ```
    /// use parastiff::{Error, Section};
    /// let Err(Error::InvalidParameter { name, .. }) = Section::SolidCircle { diameter: 1e-308 }.validate() else {
    ///     panic!()
    /// };
    /// assert_eq!(name, "diameter");
    /// ```
    pub fn validate(&self) -> Result<()> {
        self.validate_dimensions()?;
        let p = self.properties();
        // Normal (not subnormal) values, so that rigidities and compliances stay finite.
        if [p.area, p.i_y, p.i_z, p.j]
            .iter()
            .all(|v| v.is_finite() && *v >= f64::MIN_POSITIVE)
        {
            return Ok(());
        }
        let (name, value) = self.extreme_dimension();
        Err(Error::InvalidParameter {
            name,
            value,
            reason: "gives a section area or second moment that is not a finite positive number",
        })
    }

    /// The dimension farthest from 1 m on a log scale, (for a tube whose wall is too thin,
    /// the inner diameter): the one to blame for an overflow or underflow.
    fn extreme_dimension(&self) -> (&'static str, f64) {
        let far = |v: f64| v.ln().abs();
        match *self {
            Section::SolidCircle { diameter } => ("diameter", diameter),
            Section::HollowCircle { outer, inner } => {
                if far(outer) > 300.0 {
                    ("outer_diameter", outer)
                } else {
                    ("inner_diameter", inner)
                }
            }
            Section::Rectangle { width, height } => {
                if far(width) >= far(height) {
                    ("width", width)
                } else {
                    ("height", height)
                }
            }
        }
    }

    fn validate_dimensions(&self) -> Result<()> {
        match *self {
            Section::SolidCircle { diameter } => positive("diameter", diameter).map(|_| ()),
            Section::HollowCircle { outer, inner } => {
                positive("outer_diameter", outer)?;
                if !(inner.is_finite() && (0.0..outer).contains(&inner)) {
                    return Err(Error::InvalidParameter {
                        name: "inner_diameter",
                        value: inner,
                        reason: "must be finite with 0 <= inner < outer",
                    });
                }
                Ok(())
            }
            Section::Rectangle { width, height } => {
                positive("width", width)?;
                positive("height", height).map(|_| ())
            }
        }
    }

    /// `A, I_y, I_z, J` of the section.
    ///
    /// Circles: `A = π(D² − d²)/4`, `I_y = I_z = π(D⁴ − d⁴)/64`, `J = I_y + I_z`.
    /// Rectangle `b × h` (long side `a`, short side `c`): `I_y = b h³/12`, `I_z = h b³/12`, and
    /// Saint-Venant's torsion constant in Roark's form
    /// `J = a c³ [1/3 − 0.21 (c/a)(1 − (c/a)⁴/12)]` (within 0.5 % of the exact series).
    ///
    /// # Example
    /// ```
    /// use parastiff::Section;
    /// let p = Section::SolidCircle { diameter: 0.15 }.properties();
    /// let i = std::f64::consts::PI * 0.15_f64.powi(4) / 64.0;
    /// assert!((p.i_y - i).abs() < 1e-18 && (p.j - 2.0 * i).abs() < 1e-18);
    /// ```
    pub fn properties(&self) -> SectionProperties {
        match *self {
            Section::SolidCircle { diameter } => Self::tube(diameter, 0.0),
            Section::HollowCircle { outer, inner } => Self::tube(outer, inner),
            Section::Rectangle { width, height } => {
                let (a, c) = if width >= height {
                    (width, height)
                } else {
                    (height, width)
                };
                let ratio = c / a;
                SectionProperties {
                    area: width * height,
                    i_y: width * height.powi(3) / 12.0,
                    i_z: height * width.powi(3) / 12.0,
                    j: a * c.powi(3) * (1.0 / 3.0 - 0.21 * ratio * (1.0 - ratio.powi(4) / 12.0)),
                }
            }
        }
    }

    fn tube(outer: f64, inner: f64) -> SectionProperties {
        use std::f64::consts::PI;
        let i = PI * (outer.powi(4) - inner.powi(4)) / 64.0;
        SectionProperties {
            area: PI * (outer * outer - inner * inner) / 4.0,
            i_y: i,
            i_z: i,
            j: 2.0 * i,
        }
    }
}
