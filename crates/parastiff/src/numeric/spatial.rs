//! Small-displacement spatial algebra: twists, wrenches and their transport between points.
//!
//! A twist `t = [δ; φ]` (translation δ of a point, small rotation φ) and a wrench
//! `w = [f; m]` (force f, moment m about a point) are 6-vectors in the global frame. Moving the
//! reference point from `a` to `b` (with `r = b − a`):
//!
//! ```text
//! twist:  δ_b = δ_a + φ × r          t_b = D(r) t_a,   D(r) = [[I, [r×]ᵀ], [0, I]]
//! wrench: m_a = m_b + r × f          w_a = D(r)ᵀ w_b
//! ```
//!
//! `D(r)` is the paper's eq. (19) matrix.

use nalgebra::{Matrix3, Matrix6, Rotation3, Vector3, Vector6};

/// The skew-symmetric matrix `[v×]` with `[v×] u = v × u`.
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// `D(r)` (6×6): transports a twist from a point `a` to the point `a + r` (paper eq. 19).
pub fn twist_transport(r: &Vector3<f64>) -> Matrix6<f64> {
    let mut d = Matrix6::identity();
    d.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&skew(r).transpose());
    d
}

/// `blockdiag(R, R)` (6×6): rotates both halves of a twist or wrench from a local frame to the
/// global frame.
pub fn rotate6(r: &Rotation3<f64>) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(r.matrix());
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(r.matrix());
    m
}

/// The twist at point `p` of a unit rotation about the unit `axis` through `q`:
/// `[axis × (p − q); axis]`.
pub fn revolute_twist(axis: &Vector3<f64>, q: &Vector3<f64>, p: &Vector3<f64>) -> Vector6<f64> {
    let v = axis.cross(&(p - q));
    Vector6::new(v.x, v.y, v.z, axis.x, axis.y, axis.z)
}

/// The twist of a unit translation along the unit `axis`: `[axis; 0]`.
pub fn prismatic_twist(axis: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(axis.x, axis.y, axis.z, 0.0, 0.0, 0.0)
}

/// The small-rotation vector of a rotation matrix that is close to the identity,
/// `vee((R − Rᵀ) / 2)`. Exact to first order, which is all finite differences need.
pub fn small_rotation(r: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5
}

/// `G C Gᵀ` with `G = D(r) blockdiag(R, R)`: a 6×6 compliance `c` given in a local frame
/// `R` at a point `a`, expressed in the global frame at the point `a + r`.
///
/// Computed with 3×3 blocks (`C = [[C_tt, C_tr], [C_trᵀ, C_rr]]`, `S = [r×]`):
///
/// ```text
/// C'_rr = R C_rr Rᵀ,   C'_tr = R C_tr Rᵀ − S C'_rr,
/// C'_tt = R C_tt Rᵀ − S C'_trᵀ − C'_tr S  ... (symmetrised)
/// ```
///
/// about a third of the work of three 6×6 products.
///
/// # Example
/// ```
/// use nalgebra::{Matrix6, Rotation3, Vector3};
/// use parastiff::spatial::{rotate6, transport_compliance, twist_transport};
/// let c = Matrix6::from_fn(|i, j| 1.0 / (1.0 + i as f64 + j as f64)); // symmetric
/// let (r, off) = (Rotation3::from_euler_angles(0.1, 0.2, 0.3), Vector3::new(0.4, -0.5, 0.6));
/// let g = twist_transport(&off) * rotate6(&r);
/// assert!((transport_compliance(&c, &r, &off) - g * c * g.transpose()).amax() < 1e-14);
/// ```
pub fn transport_compliance(
    c: &Matrix6<f64>,
    r: &Rotation3<f64>,
    offset: &Vector3<f64>,
) -> Matrix6<f64> {
    let rm = r.matrix();
    let rt = rm.transpose();
    let block = |i: usize, j: usize| -> Matrix3<f64> { c.fixed_view::<3, 3>(i, j).into_owned() };
    let rr = rm * block(3, 3) * rt;
    let tr0 = rm * block(0, 3) * rt;
    let tt0 = rm * block(0, 0) * rt;
    let s = skew(offset);
    // Twist at a + r: δ' = δ − S φ, φ' = φ, so C' = [[I, −S], [0, I]] C [[I, 0], [Sᵀ... ]]ᵀ.
    let tr = tr0 - s * rr;
    let tt = tt0 - s * tr0.transpose() - tr0 * s.transpose() + s * rr * s.transpose();
    let tt = (tt + tt.transpose()) * 0.5;
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&tt);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&tr);
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&tr.transpose());
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&rr);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twist_transport_moves_rotation_lever_arm() {
        let r = Vector3::new(0.3, -0.2, 0.5);
        let axis = Vector3::new(0.0, 0.6, 0.8);
        let q = Vector3::new(1.0, 2.0, 3.0);
        let t_at_q = revolute_twist(&axis, &q, &q);
        let t_at_p = revolute_twist(&axis, &q, &(q + r));
        assert!((twist_transport(&r) * t_at_q - t_at_p).norm() < 1e-15);
    }

    #[test]
    fn skew_is_cross_product() {
        let a = Vector3::new(1.0, -2.0, 0.5);
        let b = Vector3::new(0.1, 0.7, -3.0);
        assert!((skew(&a) * b - a.cross(&b)).norm() < 1e-15);
    }
}
