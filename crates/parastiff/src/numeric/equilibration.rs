//! The equilibration of a 6×6 stiffness before its `L D Lᵀ` factorisation: an exact power of
//! two `σ`, so that a `K` of subnormal or near-overflowing scale is factorised as well as any
//! other. One function for the deflection's solve (`evaluation::analysis`) and the
//! verification in lanes (`stiffness::verify`): they must scale alike to factorise alike.

/// The `σ` of a `K` whose largest diagonal entry (in magnitude) is `largest` (`K⁻¹ = σ (σK)⁻¹`):
/// 1 inside `[2⁻⁵⁰⁰, 2⁵⁰⁰]` or for a non-finite `largest`, else the power of two that brings
/// it near 1.
#[inline(always)]
pub(crate) fn equilibration(largest: f64) -> f64 {
    if (SCALED_BELOW..=SCALED_ABOVE).contains(&largest) || !largest.is_finite() {
        1.0
    } else {
        power_of_two_inverse(largest)
    }
}

/// The diagonal scale below which a factorisation equilibrates (`2⁻⁵⁰⁰ ≈ 3e-151`).
const SCALED_BELOW: f64 = 3.054936363499605e-151;
/// The diagonal scale above which a factorisation equilibrates (`2⁵⁰⁰ ≈ 3e150`).
const SCALED_ABOVE: f64 = 3.273390607896142e150;

/// `2⁻ᵉ` for `x` in `[2ᵉ, 2ᵉ⁺¹)` (`e` clamped to `±1000`, so that the result is a normal
/// number), `x` positive and finite.
fn power_of_two_inverse(x: f64) -> f64 {
    let e = ((x.to_bits() >> 52) & 0x7ff) as i64 - 1023;
    let e = e.clamp(-1000, 1000);
    f64::from_bits(((1023 - e) as u64) << 52)
}
