//! The few conversions between nalgebra (small fixed-size geometry) and faer (solves).

use faer::MatRef;
use nalgebra::Matrix6;

/// Copies a 6×6 faer matrix into nalgebra.
pub(crate) fn to_matrix6(m: MatRef<'_, f64>) -> Matrix6<f64> {
    debug_assert_eq!((m.nrows(), m.ncols()), (6, 6));
    Matrix6::from_fn(|r, c| m[(r, c)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    /// Copies a nalgebra 6×6 matrix into faer (only the round-trip test needs this direction).
    fn to_faer(m: &Matrix6<f64>) -> Mat<f64> {
        Mat::from_fn(6, 6, |r, c| m[(r, c)])
    }

    #[test]
    fn round_trip_keeps_row_column_order() {
        let m = Matrix6::from_fn(|r, c| (10 * r + c) as f64);
        let f = to_faer(&m);
        assert_eq!(f[(2, 5)], 25.0);
        assert_eq!(to_matrix6(f.as_ref()), m);
    }
}
