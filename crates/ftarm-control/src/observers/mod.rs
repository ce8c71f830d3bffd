//! Observers that estimate the lumped fault torque per joint from the measured motion.

pub mod kalman;
pub mod momentum;

pub use kalman::JointKalman;
pub use momentum::MomentumObserver;
