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

/// The largest file ftarm reads whole (a URDF, a scene, a mesh): 256 MiB.
pub const MAX_FILE_BYTES: u64 = 256 * 1024 * 1024;

/// The deepest element nesting of an XML document ftarm parses (a URDF's is 4 or 5): the
/// parser recurses, so a deeper one would overflow the stack.
pub const MAX_XML_DEPTH: usize = 256;

/// A file's bytes, refusing one over [`MAX_FILE_BYTES`] before reading it (and a stream such
/// as /dev/zero after that many bytes).
pub fn read_bounded(path: &std::path::Path) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let too_big = |n: u64| {
        std::io::Error::other(format!(
            "{n} bytes or more, beyond the {} MiB ftarm reads",
            MAX_FILE_BYTES / (1024 * 1024)
        ))
    };
    let file = std::fs::File::open(path)?;
    let len = file.metadata()?.len();
    if len > MAX_FILE_BYTES {
        return Err(too_big(len));
    }
    let mut bytes = Vec::with_capacity(len as usize);
    file.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(too_big(bytes.len() as u64));
    }
    Ok(bytes)
}

/// The deepest element nesting of an XML text, by a scan of its tags (comments, processing
/// instructions, declarations and CDATA sections skipped); stops counting past `limit`.
pub fn xml_depth(xml: &str, limit: usize) -> usize {
    let b = xml.as_bytes();
    let (mut depth, mut deepest, mut i) = (0usize, 0usize, 0usize);
    let skip_to = |from: usize, end: &[u8]| {
        b[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(b.len(), |p| from + p + end.len())
    };
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        if rest.starts_with(b"<!--") {
            i = skip_to(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") || rest.starts_with(b"<!") {
            i = skip_to(i + 2, b">");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i + 2, b">");
        } else {
            let end = skip_to(i + 1, b">");
            let self_closing = end >= 2 && b[end - 2] == b'/';
            if !self_closing {
                depth += 1;
                deepest = deepest.max(depth);
                if deepest > limit {
                    return deepest;
                }
            }
            i = end;
        }
    }
    deepest
}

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
    fn xml_depth_counts_elements_not_comments_or_self_closing_tags() {
        let xml = r#"<?xml version="1.0"?><!-- <a><b> --><robot name="x"><link name="a"/>
            <joint><origin xyz="0 0 0"/><![CDATA[<c><d><e>]]></joint></robot>"#;
        assert_eq!(xml_depth(xml, 100), 2);
        let deep = "<a>".repeat(1000) + &"</a>".repeat(1000);
        assert_eq!(xml_depth(&deep, 300), 301);
    }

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
