//! Path smoothing with Bezier curves (Eqs. 2-4).

pub mod bezier;
pub mod blend;

pub use bezier::{Bezier, bernstein, curvature};
pub use blend::{PathSample, Piece, SmoothOptions, SmoothPath, smooth};
