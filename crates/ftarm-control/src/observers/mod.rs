//! Observers that estimate the lumped fault torque per joint from the measured motion.

pub mod momentum;

pub use momentum::MomentumObserver;
