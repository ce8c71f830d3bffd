//! The bounds ftarm puts on what one call may compute or allocate, and on the sizes its
//! geometry code handles, set here once for every crate.
//!
//! A step, resolution or rate is checked against these bounds before anything is allocated,
//! so that a tiny but valid-looking value (`dt=1e-9`) is refused with the figure it would
//! take instead of exhausting memory or running for hours.

/// The most samples, ticks or configurations one call may produce or evaluate.
pub const MAX_SAMPLES: f64 = 1e8;

/// The most bytes one result buffer (a path's samples, a run's series) may take: 2 GiB.
pub const MAX_BYTES: f64 = 2.0 * 1024.0 * 1024.0 * 1024.0;

/// The largest length (m) of any geometry ftarm checks for collision (a half extent, a radius,
/// a mesh vertex's or an obstacle's distance from the base): a kilometre. Beyond it parry's
/// queries lose the precision a millimetre clearance needs (and its EPA can fail outright).
pub const MAX_LENGTH: f64 = 1e3;

/// The finest joint-space step (rad or m) of a sampled edge check or a planning lattice:
/// finer steps make a single edge take millions of checks.
pub const MIN_RESOLUTION: f64 = 1e-6;

/// What a call would need beyond the bounds: `count` items of `bytes_each` bytes.
#[derive(Clone, Debug, PartialEq)]
pub struct TooLarge {
    /// How many samples, ticks or configurations.
    pub count: f64,
    /// How many bytes in all.
    pub bytes: f64,
}

impl std::fmt::Display for TooLarge {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "would need {:.3e} samples ({:.3e} bytes); ftarm's bounds are {MAX_SAMPLES:.0e} \
             samples and {:.0} GiB per call",
            self.count,
            self.bytes,
            MAX_BYTES / (1024.0 * 1024.0 * 1024.0)
        )
    }
}

/// Check that `count` items (computed in floating point, so that 1e300 or infinity is caught
/// before any cast) of `bytes_each` bytes fit the bounds; the count as an integer when they do.
pub fn check_samples(count: f64, bytes_each: usize) -> Result<usize, TooLarge> {
    let bytes = count * bytes_each as f64;
    if !(count.is_finite() && count <= MAX_SAMPLES && bytes <= MAX_BYTES) {
        return Err(TooLarge { count, bytes });
    }
    Ok(count.max(0.0).ceil() as usize)
}

/// Whether a length (m) is within the geometry code's range (finite, |x| <= [`MAX_LENGTH`]).
pub fn length_in_range(x: f64) -> bool {
    x.is_finite() && x.abs() <= MAX_LENGTH
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_beyond_either_bound_are_refused() {
        assert_eq!(check_samples(10.2, 8), Ok(11));
        assert!(check_samples(2e8, 8).is_err());
        // Fewer samples than the bound but too many bytes.
        assert!(check_samples(1e7, 1000).is_err());
        assert!(check_samples(f64::INFINITY, 8).is_err());
        assert!(check_samples(f64::NAN, 8).is_err());
        let e = check_samples(1e12, 48).unwrap_err().to_string();
        assert!(e.contains("1.000e12 samples"), "{e}");
    }
}
