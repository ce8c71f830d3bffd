//! Kinematics and dynamics algorithms, one per file, named as in the literature. Every function
//! takes the immutable [`Model`](crate::Model), a reusable [`Data`](crate::Data) and slices of
//! length `dof` (checked by the caller; see [`Model::check_vector`](crate::Model::check_vector)).

pub mod aba;
pub mod coriolis;
pub mod crba;
#[cfg(target_arch = "x86_64")]
mod crba_avx2;
pub mod energy;
pub mod frame_acceleration;
pub mod gravity;
pub mod ik;
pub mod jacobian;
pub mod kinematics;
#[cfg(target_arch = "x86_64")]
mod kinematics_avx2;
pub mod ltdl;
pub mod manipulability;
pub mod minverse;
pub mod rnea;

/// Whether the kernels that have a 4-wide AVX2/FMA form use it: the CPU has both features and
/// the environment variable `FTARM_PORTABLE` is not set (for tools such as valgrind 3.19 that
/// do not decode every AVX2 instruction). Decided once per process.
#[cfg(target_arch = "x86_64")]
pub fn vector_kernels() -> bool {
    use std::sync::atomic::{AtomicU8, Ordering};
    // 0: not decided yet; 1: yes; 2: no.
    static CHOICE: AtomicU8 = AtomicU8::new(0);
    match CHOICE.load(Ordering::Relaxed) {
        1 => true,
        2 => false,
        _ => {
            let yes = std::is_x86_feature_detected!("avx2")
                && std::is_x86_feature_detected!("fma")
                && std::env::var_os("FTARM_PORTABLE").is_none();
            CHOICE.store(if yes { 1 } else { 2 }, Ordering::Relaxed);
            yes
        }
    }
}
