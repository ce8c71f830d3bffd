//! Poses and spatial inertias laid out as 4-wide columns (the fourth lane zero), the workspace of
//! the AVX2 kernels: one aligned load per column.

/// A rigid transform: the rotation's columns, then the translation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub struct PaddedSe3 {
    pub r: [[f64; 4]; 3],
    pub t: [f64; 4],
}

impl PaddedSe3 {
    pub fn identity() -> PaddedSe3 {
        PaddedSe3 {
            r: [
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, 1.0, 0.0],
            ],
            t: [0.0; 4],
        }
    }
}

/// A spatial inertia about its frame's origin: mass m, first moment h = m c, and the
/// rotational inertia about the origin, Ibar = Ic - m [c]x^2 (its columns). Inertias in this
/// form add by adding their entries.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub struct PaddedInertia {
    pub h: [f64; 4],
    pub i: [[f64; 4]; 3],
    pub m: f64,
}
