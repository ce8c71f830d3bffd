//! Path smoothing with Bezier curves (Eqs. 2-4): in joint space (`blend`) and in the tool
//! point's 3-D workspace (`tool`).

pub mod bezier;
pub mod blend;
pub mod tool;

pub use bezier::{Bezier, bernstein, curvature};
pub use blend::{PathSample, Piece, SmoothOptions, SmoothPath, smooth};
pub use tool::{ToolPath, ToolSmoothOptions, smooth_tool_path};
