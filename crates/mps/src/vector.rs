//! The dimension-generic vector type: one code path for 2D and 3D.

/// A point or vector in `D` dimensions (SI units).
pub type Vect<const D: usize> = nalgebra::SVector<f64, D>;

/// Index of the vertical axis: y (1) in 2D, z (2) in 3D.
pub const fn vertical_axis(dim: usize) -> usize {
    dim - 1
}

/// Pads a `D`-vector to three components (z = 0 in 2D), for output.
pub fn to3<const D: usize>(v: &Vect<D>) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (o, x) in out.iter_mut().zip(v.iter()) {
        *o = *x;
    }
    out
}
