//! The Euler–Bernoulli space-frame beam element (`docs/paper.md`, section 2) and its cantilever
//! compliance.
//!
//! Local frame: `x` along the beam from node 1 to node 2, `y` and `z` the section's principal
//! axes. Nodal displacement order at each node: `[u, v, w, θx, θy, θz]`; the element maps
//! `[Δt₁; Δt₂]` (12) to the wrenches `[w₁; w₂]` (12) applied *on* the element at its nodes.

use nalgebra::{Matrix6, Point3, Rotation3, SMatrix};

use crate::error::{Error, Result, positive};
use crate::numeric::lane::Lane;

/// The error of an input whose derived rigidities or compliances overflow or underflow.
fn out_of_range(name: &'static str, value: f64) -> Error {
    Error::InvalidParameter {
        name,
        value,
        reason: "gives beam rigidities or compliances that are not finite positive numbers",
    }
}
use crate::numeric::spatial::rotate6;
use crate::structure::material::Material;
use crate::structure::section::Section;

/// The 12×12 element stiffness matrix type.
pub type Matrix12 = SMatrix<f64, 12, 12>;

/// The four rigidities of a beam: `EA` (N), `EI_y`, `EI_z`, `GJ` (N·m²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rigidity {
    /// Axial rigidity `EA`, N.
    pub ea: f64,
    /// Bending rigidity about local `y`, `E I_y`, N·m².
    pub ei_y: f64,
    /// Bending rigidity about local `z`, `E I_z`, N·m².
    pub ei_z: f64,
    /// Torsional rigidity `G J`, N·m².
    pub gj: f64,
}

impl Rigidity {
    /// The rigidities of `section` made of `material`.
    pub fn new(section: &Section, material: &Material) -> Self {
        let p = section.properties();
        Rigidity {
            ea: material.young_modulus * p.area,
            ei_y: material.young_modulus * p.i_y,
            ei_z: material.young_modulus * p.i_z,
            gj: material.shear_modulus * p.j,
        }
    }
}

/// A straight prismatic beam of length `length` (m) with the given rigidities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Beam {
    /// Length `L`, m.
    pub length: f64,
    /// `EA, EI_y, EI_z, GJ`.
    pub rigidity: Rigidity,
}

impl Beam {
    /// A beam of `length` m with `section` and `material`; errors on non-positive inputs and
    /// on inputs whose rigidities (`EA`, `EI`, `GJ`), element stiffness (`12EI/L³`, …) or tip
    /// compliance (`L³/3EI`, …) are not finite positive numbers (overflow or underflow).
    ///
    /// # Example
    /// ```
    /// use parastiff::{Beam, Error, Material, Section};
    /// // E A = 1e307 × 314 m² overflows.
    /// let hard = Material { young_modulus: 1e307, shear_modulus: 1e307 };
    /// let e = Beam::new(0.75, &Section::SolidCircle { diameter: 20.0 }, &hard).unwrap_err();
    /// assert!(matches!(e, Error::InvalidParameter { name: "young_modulus", .. }));
    /// ```
    pub fn new(length: f64, section: &Section, material: &Material) -> Result<Self> {
        positive("length", length)?;
        section.validate()?;
        material.validate()?;
        let beam = Beam {
            length,
            rigidity: Rigidity::new(section, material),
        };
        let Rigidity { ea, ei_y, ei_z, gj } = beam.rigidity;
        // Normal (not subnormal) rigidities, so that their reciprocals stay finite.
        let normal = |v: &f64| v.is_finite() && *v >= f64::MIN_POSITIVE;
        if ![ea, ei_y, ei_z].iter().all(normal) {
            return Err(out_of_range("young_modulus", material.young_modulus));
        }
        if !normal(&gj) {
            return Err(out_of_range("shear_modulus", material.shear_modulus));
        }
        let finite_positive = |v: &f64| v.is_finite() && *v > 0.0;
        let c = beam.tip_compliance();
        let k = beam.local_blocks()[1][1];
        let diagonals = c
            .diagonal()
            .iter()
            .chain(k.diagonal().iter())
            .all(finite_positive);
        if !(diagonals && c.iter().chain(k.iter()).all(|v| v.is_finite())) {
            // `L³/3EI` or `12EI/L³` over- or underflowed: blame an extreme length, else
            // the modulus.
            return Err(if (1e-3..1e3).contains(&length) {
                out_of_range("young_modulus", material.young_modulus)
            } else {
                out_of_range("length", length)
            });
        }
        Ok(beam)
    }

    /// The same beam cut to a new length (for splitting a link into sub-elements).
    pub fn with_length(&self, length: f64) -> Self {
        Beam { length, ..*self }
    }

    /// The blocks `[[K₁₁, K₁₂], [K₂₁, K₂₂]]` of the local 12×12 stiffness (`K₂₁ = K₁₂ᵀ`).
    ///
    /// ```text
    /// K₁₁ = [EA/L; 12EI_z/L³ ⋯ 6EI_z/L²; 12EI_y/L³ ⋯ −6EI_y/L²; GJ/L; 4EI_y/L; 4EI_z/L]
    /// K₁₂ = [−EA/L; −12EI_z/L³ ⋯ 6EI_z/L²; −12EI_y/L³ ⋯ −6EI_y/L²; −GJ/L;
    ///        6EI_y/L² ⋯ 2EI_y/L; −6EI_z/L² ⋯ 2EI_z/L]
    /// K₂₂ = K₁₁ with the signs of the 6EI/L² terms flipped
    /// ```
    /// (The paper's printed `K₁₂` carries the `K₂₁` signs; `docs/paper.md`, section 2.)
    pub fn local_blocks(&self) -> [[Matrix6<f64>; 2]; 2] {
        let Rigidity { ea, ei_y, ei_z, gj } = self.rigidity;
        let l = self.length;
        let (l2, l3) = (l * l, l * l * l);
        let mut k11 = Matrix6::zeros();
        let mut k12 = Matrix6::zeros();
        let mut k22 = Matrix6::zeros();
        for (k, s) in [(&mut k11, 1.0), (&mut k22, -1.0)] {
            k[(0, 0)] = ea / l;
            k[(1, 1)] = 12.0 * ei_z / l3;
            k[(2, 2)] = 12.0 * ei_y / l3;
            k[(3, 3)] = gj / l;
            k[(4, 4)] = 4.0 * ei_y / l;
            k[(5, 5)] = 4.0 * ei_z / l;
            k[(1, 5)] = s * 6.0 * ei_z / l2;
            k[(5, 1)] = s * 6.0 * ei_z / l2;
            k[(2, 4)] = -s * 6.0 * ei_y / l2;
            k[(4, 2)] = -s * 6.0 * ei_y / l2;
        }
        k12[(0, 0)] = -ea / l;
        k12[(1, 1)] = -12.0 * ei_z / l3;
        k12[(2, 2)] = -12.0 * ei_y / l3;
        k12[(3, 3)] = -gj / l;
        k12[(4, 4)] = 2.0 * ei_y / l;
        k12[(5, 5)] = 2.0 * ei_z / l;
        k12[(1, 5)] = 6.0 * ei_z / l2;
        k12[(5, 1)] = -6.0 * ei_z / l2;
        k12[(2, 4)] = -6.0 * ei_y / l2;
        k12[(4, 2)] = 6.0 * ei_y / l2;
        [[k11, k12], [k12.transpose(), k22]]
    }

    /// The local 12×12 element stiffness matrix (symmetric, rank 6).
    ///
    /// # Example
    /// ```
    /// use parastiff::{Beam, Material, Section};
    /// let beam = Beam::new(0.75, &Section::default(), &Material::ALUMINIUM).unwrap();
    /// let k = beam.local_stiffness();
    /// assert!((k - k.transpose()).norm() == 0.0);
    /// ```
    pub fn local_stiffness(&self) -> Matrix12 {
        let blocks = self.local_blocks();
        let mut k = Matrix12::zeros();
        for (i, row) in blocks.iter().enumerate() {
            for (j, b) in row.iter().enumerate() {
                k.fixed_view_mut::<6, 6>(6 * i, 6 * j).copy_from(b);
            }
        }
        k
    }

    /// The cantilever tip compliance `K₂₂⁻¹` (6×6, local frame, at node 2, node 1 clamped),
    /// in closed form:
    ///
    /// ```text
    /// u/f_x = L/EA,  θx/m_x = L/GJ,  v/f_y = L³/3EI_z,  w/f_z = L³/3EI_y,
    /// v/m_z = θz/f_y = L²/2EI_z,  w/m_y = θy/f_z = −L²/2EI_y,  θy/m_y = L/EI_y,  θz/m_z = L/EI_z
    /// ```
    ///
    /// This is the 6-DOF virtual spring of VJM (paper §IV).
    ///
    /// # Example
    /// ```
    /// use parastiff::{Beam, Material, Section};
    /// let beam = Beam::new(0.75, &Section::default(), &Material::ALUMINIUM).unwrap();
    /// let c = beam.tip_compliance();
    /// let k22 = beam.local_blocks()[1][1];
    /// assert!((c * k22 - nalgebra::Matrix6::identity()).norm() < 1e-9);
    /// ```
    pub fn tip_compliance(&self) -> Matrix6<f64> {
        self.tip_compliance_terms().matrix()
    }

    /// The entries of [`tip_compliance`](Self::tip_compliance) that are not structurally
    /// zero, for kernels that apply it without a dense 6×6 product. The one place its closed
    /// form is written.
    ///
    /// # Example
    /// ```
    /// use parastiff::{Beam, Material, Section};
    /// let beam = Beam::new(0.75, &Section::default(), &Material::ALUMINIUM).unwrap();
    /// let t = beam.tip_compliance_terms();
    /// let x = [1.0, -2.0, 0.5, 0.3, -0.7, 2.0];
    /// let dense = beam.tip_compliance() * nalgebra::Vector6::from(x);
    /// let applied = t.apply(&x);
    /// assert!((0..6).all(|i| (applied[i] - dense[i]).abs() <= 1e-15 * dense.amax()));
    /// assert!(t.is_positive_definite());
    /// ```
    pub fn tip_compliance_terms(&self) -> TipCompliance {
        let Rigidity { ea, ei_y, ei_z, gj } = self.rigidity;
        let [axial, torsion, z0, z1, z2, y0, y1, y2] =
            tip_compliance_terms(self.length, ea, ei_y, ei_z, gj);
        TipCompliance {
            axial,
            torsion,
            bend_z: [z0, z1, z2],
            bend_y: [y0, y1, y2],
        }
    }
}

/// The terms [`TipCompliance::terms`] of the cantilever tip compliance of a beam of length
/// `l` and rigidities `EA, EI_y, EI_z, GJ`, in every lane: the one place its closed form
/// ([`Beam::tip_compliance`]) is written, for one beam and for the lanes of the condensation
/// kernel (which evaluates four legs' beams at once).
#[inline(always)]
pub(crate) fn tip_compliance_terms<L: Lane>(l: L, ea: L, ei_y: L, ei_z: L, gj: L) -> [L; 8] {
    let t = l.token();
    let (two, three) = (L::splat(t, 2.0), L::splat(t, 3.0));
    let (fy, fz) = (l / ei_y, l / ei_z); // θ/m of bending about y and z
    [
        l / ea,
        l / gj,
        fz * l * l / three,
        fz * l / two,
        fz,
        fy * l * l / three,
        -fy * l / two,
        fy,
    ]
}

/// The cantilever tip compliance `K₂₂⁻¹` of a beam by its non-zero entries (local frame,
/// order `[u, v, w, θx, θy, θz]`): `u` and `θx` are uncoupled, bending in the `xy` plane
/// couples `(v, θz)` and bending in the `xz` plane couples `(w, θy)`:
///
/// ```text
/// C = [[a, 0,   0,   0, 0,   0  ],
///      [0, z₀,  0,   0, 0,   z₁ ],
///      [0, 0,   y₀,  0, y₁,  0  ],
///      [0, 0,   0,   t, 0,   0  ],
///      [0, 0,   y₁,  0, y₂,  0  ],
///      [0, z₁,  0,   0, 0,   z₂ ]]
/// ```
///
/// Applying it costs 10 multiplications instead of 36.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipCompliance {
    /// `a = u/f_x = L/EA`, m/N.
    pub axial: f64,
    /// `t = θx/m_x = L/GJ`, rad/(N·m).
    pub torsion: f64,
    /// `[z₀, z₁, z₂] = [L³/3EI_z, L²/2EI_z, L/EI_z]`: the `(v, θz)` block.
    pub bend_z: [f64; 3],
    /// `[y₀, y₁, y₂] = [L³/3EI_y, −L²/2EI_y, L/EI_y]`: the `(w, θy)` block.
    pub bend_y: [f64; 3],
}

impl TipCompliance {
    /// `C x` for a local wrench `x = [f; m]`.
    pub fn apply(&self, x: &[f64; 6]) -> [f64; 6] {
        apply_terms(&self.terms(), x)
    }

    /// `[a, t, z₀, z₁, z₂, y₀, y₁, y₂]`, the order [`apply_terms`] reads.
    pub(crate) fn terms(&self) -> [f64; 8] {
        let ([z0, z1, z2], [y0, y1, y2]) = (self.bend_z, self.bend_y);
        [self.axial, self.torsion, z0, z1, z2, y0, y1, y2]
    }

    /// The dense 6×6 matrix.
    pub fn matrix(&self) -> Matrix6<f64> {
        let ([z0, z1, z2], [y0, y1, y2]) = (self.bend_z, self.bend_y);
        let mut c = Matrix6::zeros();
        c[(0, 0)] = self.axial;
        c[(1, 1)] = z0;
        c[(2, 2)] = y0;
        c[(3, 3)] = self.torsion;
        c[(4, 4)] = y2;
        c[(5, 5)] = z2;
        c[(1, 5)] = z1;
        c[(5, 1)] = z1;
        c[(2, 4)] = y1;
        c[(4, 2)] = y1;
        c
    }

    /// Whether `C` is finite and positive definite (its 1×1 and 2×2 diagonal blocks are);
    /// false for a beam built with a zero, negative or non-finite rigidity or length.
    pub fn is_positive_definite(&self) -> bool {
        terms_positive_definite(&self.terms())
    }
}

/// [`TipCompliance::is_positive_definite`] of the terms [`TipCompliance::terms`], in every
/// lane: `a, t > 0` and the 2×2 blocks `[[d₀, d₁], [d₁, d₂]]` have `d₀, d₂ > 0` and
/// `d₀d₂ − d₁² > 0`, all finite (`d < ∞`, false for a NaN). One place for the test, for one
/// leg and for the lanes of the condensation kernel (comparisons per lane, no branches).
#[inline(always)]
pub(crate) fn terms_positive_definite<L: Lane>(c: &[L; 8]) -> bool {
    let [a, t, z0, z1, z2, y0, y1, y2] = *c;
    let zero = L::splat(a.token(), 0.0);
    // Written out, not with closures: closures do not inherit the kernel's CPU features.
    let mut all = L::and(positive_finite(a), positive_finite(t));
    for d in [z0, z2, y0, y2] {
        all = L::and(all, positive_finite(d));
    }
    all = L::and(all, (z0 * z2 - z1 * z1).gt(zero));
    all = L::and(all, (y0 * y2 - y1 * y1).gt(zero));
    L::all(all)
}

/// `0 < d < ∞` per lane (false for a NaN).
#[inline(always)]
fn positive_finite<L: Lane>(d: L) -> L::Mask {
    let t = d.token();
    L::and(d.gt(L::splat(t, 0.0)), L::splat(t, f64::INFINITY).gt(d))
}

/// `C x` for the terms [`TipCompliance::terms`] of `C`, in every lane (10 multiplications
/// instead of 36): the one place the product is written, for one leg and for the lanes of
/// the condensation kernel.
#[inline(always)]
pub(crate) fn apply_terms<L: Lane>(c: &[L; 8], x: &[L; 6]) -> [L; 6] {
    let [a, t, z0, z1, z2, y0, y1, y2] = *c;
    [
        a * x[0],
        z0 * x[1] + z1 * x[5],
        y0 * x[2] + y1 * x[4],
        t * x[3],
        y1 * x[2] + y2 * x[4],
        z1 * x[1] + z2 * x[5],
    ]
}

/// A beam placed in the global frame: from `start` to `end`, with `rotation` taking local
/// coordinates to global (its first column is the unit vector from `start` to `end`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PosedBeam {
    /// Node 1 (proximal end), global frame, m.
    pub start: Point3<f64>,
    /// Node 2 (distal end), global frame, m.
    pub end: Point3<f64>,
    /// Local → global rotation; column 0 = `(end − start)/L`.
    pub rotation: Rotation3<f64>,
    /// Length and rigidities (`beam.length = |end − start|`).
    pub beam: Beam,
    /// Number of equal beam elements MSA splits this link into (`≥ 1`).
    pub elements: usize,
}

impl PosedBeam {
    /// The blocks of the element stiffness in the global frame,
    /// `K_ab,global = R₆ K_ab R₆ᵀ` with `R₆ = blockdiag(R, R)`.
    pub fn global_blocks(&self) -> [[Matrix6<f64>; 2]; 2] {
        let r6 = rotate6(&self.rotation);
        self.beam
            .local_blocks()
            .map(|row| row.map(|k| r6 * k * r6.transpose()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::test_rng::Lcg;

    /// The closed form `K₂₂⁻¹` the chain condensation uses against the Cholesky inverse of the
    /// element block it replaced, at random lengths and rigidities spanning several decades.
    #[test]
    fn tip_compliance_equals_cholesky_inverse_of_k22() {
        let mut s = Lcg(7);
        for _ in 0..500 {
            let mut decade = |lo: f64, hi: f64| 10f64.powf(s.next_in(lo, hi));
            let beam = Beam {
                length: decade(-3.0, 1.0),
                rigidity: Rigidity {
                    ea: decade(3.0, 9.0),
                    ei_y: decade(-1.0, 5.0),
                    ei_z: decade(-1.0, 5.0),
                    gj: decade(-1.0, 5.0),
                },
            };
            let reference = beam.local_blocks()[1][1]
                .cholesky()
                .expect("K22 is positive definite")
                .inverse();
            let closed = beam.tip_compliance_terms();
            assert!(closed.is_positive_definite());
            let c = closed.matrix();
            for i in 0..6 {
                for j in 0..6 {
                    // Relative to the entry's row/column scale (the matrix mixes units).
                    let scale = (reference[(i, i)] * reference[(j, j)]).sqrt();
                    let err = (c[(i, j)] - reference[(i, j)]).abs() / scale;
                    assert!(err <= 1e-13, "entry ({i},{j}): {err:e} for {beam:?}");
                }
            }
            assert_eq!(c, beam.tip_compliance());
        }
    }

    #[test]
    fn non_positive_rigidity_is_not_positive_definite() {
        let mut beam = Beam {
            length: 0.5,
            rigidity: Rigidity {
                ea: 1e6,
                ei_y: 10.0,
                ei_z: 10.0,
                gj: 5.0,
            },
        };
        assert!(beam.tip_compliance_terms().is_positive_definite());
        beam.rigidity.ei_y = 0.0;
        assert!(!beam.tip_compliance_terms().is_positive_definite());
        beam.rigidity.ei_y = -1.0;
        assert!(!beam.tip_compliance_terms().is_positive_definite());
    }
}
