//! Memory a run will need, estimated before any work starts and compared with
//! the memory this machine has available (`MemAvailable` of /proc/meminfo),
//! so a size-like key that cannot fit (a 40 m specimen, 10^9 load steps) is
//! an input error naming the key, not an out-of-memory abort halfway.
//!
//! The estimates are deliberate *lower* bounds built from the data structures
//! (and, for the sparse Cholesky factor of the network, from the smallest
//! per-node memory measured in docs/performance.md, scaled like n^(4/3), the
//! fill of a nested-dissection factor of a 3D network), so a run that fits is
//! never refused: only inputs that certainly do not fit are. There is no
//! fixed cap: a 10^6-particle run passes wherever its estimate fits.

use crate::numfmt::fmt_num;

/// One contribution to a run's memory.
#[derive(Debug, Clone, PartialEq)]
pub struct Need {
    /// The scenario key (or option) that sets its size.
    pub key: String,
    /// That key's value, as given.
    pub value: String,
    /// Bytes, at least.
    pub bytes: f64,
    /// What the memory holds.
    pub what: &'static str,
    /// How to make it smaller, in words.
    pub advice: &'static str,
}

/// A run that cannot fit in the available memory.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "{key} = {value}: the run would need at least {} ({what}), more than the {} this machine has available; allowed range: values whose run fits in memory ({advice})",
    human_bytes(*need_bytes),
    human_bytes(*available_bytes)
)]
pub struct BudgetError {
    /// The key of the largest contribution.
    pub key: String,
    /// Its value.
    pub value: String,
    /// Total estimated need, bytes.
    pub need_bytes: f64,
    /// Available, bytes.
    pub available_bytes: f64,
    /// What the largest contribution holds.
    pub what: &'static str,
    /// How to make it smaller.
    pub advice: &'static str,
}

/// Bytes as "12.9 GB" (decimal units).
pub fn human_bytes(b: f64) -> String {
    if !b.is_finite() {
        return "more bytes than f64 counts".into();
    }
    let units = ["B", "kB", "MB", "GB", "TB", "PB", "EB"];
    let mut x = b;
    let mut u = 0;
    while x >= 1000.0 && u + 1 < units.len() {
        x /= 1000.0;
        u += 1;
    }
    if u + 1 == units.len() && x >= 1000.0 {
        return format!("{} B", fmt_num(b));
    }
    format!("{x:.1} {}", units[u])
}

/// Memory available to this run, bytes: `ASPHALT_DEM_MEMORY_BYTES` when set
/// (tests use it to stand for a smaller or larger machine), else
/// `MemAvailable` of /proc/meminfo; `None` where neither can be read (then no
/// check is made).
pub fn available() -> Option<f64> {
    if let Ok(v) = std::env::var("ASPHALT_DEM_MEMORY_BYTES") {
        return v.trim().parse::<f64>().ok();
    }
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// Compare the sum of `needs` with `available` (`None`: no check); the
/// error names the largest contribution's key.
///
/// # Errors
///
/// `BudgetError` naming the key of the largest need when the run cannot fit in the available memory.
pub fn check(needs: &[Need], available: Option<f64>) -> Result<(), BudgetError> {
    let Some(avail) = available else {
        return Ok(());
    };
    let total: f64 = needs.iter().map(|n| n.bytes).sum();
    if total.is_nan() || total > avail {
        let big = needs
            .iter()
            .max_by(|a, b| a.bytes.total_cmp(&b.bytes))
            .cloned()
            .unwrap_or(Need {
                key: "scenario".into(),
                value: String::new(),
                bytes: total,
                what: "the run",
                advice: "a smaller run",
            });
        return Err(BudgetError {
            key: big.key,
            value: big.value,
            need_bytes: total,
            available_bytes: avail,
            what: big.what,
            advice: big.advice,
        });
    }
    Ok(())
}

/// Lower bound of the sparse Cholesky factor (and its workspace) of the
/// stiffness of a network of `nodes` nodes, bytes: 5.4 GB at 157 114 nodes
/// (the graded specimen, the smallest per-node figure measured), × n^(4/3).
pub fn network_factor_bytes(nodes: f64) -> f64 {
    5.4e9 * (nodes / 157_114.0).powf(4.0 / 3.0)
}

/// Lower bound of the iterative solver's matrices for a network of `nodes`
/// nodes, bytes: the stiffness in CSR (3 unknowns a node, 31 stored entries
/// a row as measured on the scaled specimens, 12 bytes each) times the
/// hierarchy's operator complexity (at least 1.8 measured), ≈ 2 kB a node.
pub fn network_multigrid_bytes(nodes: f64) -> f64 {
    nodes * 3.0 * 31.0 * 12.0 * 1.8
}

/// Bytes of the deflation of the iterative solves of a curve with failure
/// (`crate::solver::deflation`) for a network of `nodes` nodes, `k` vectors
/// and `keep` kept directions: at most 6k + 4·keep vectors of 3 unknowns a
/// node are alive at once (the basis, its copy and images in the solve's
/// deflation, the kept directions and their images, the Rayleigh–Ritz basis
/// and images, the new basis), ≈ 3.8 kB a node for 20 and 10.
pub fn deflation_bytes(nodes: f64, k: usize, keep: usize) -> f64 {
    nodes * 3.0 * 8.0 * (6 * k + 4 * keep) as f64
}

/// Lower bound of one network build beyond its factor: Delaunay
/// tetrahedra (~6.5 per node, 4 ids + flags), edges and elements, bytes.
pub fn network_build_bytes(nodes: f64) -> f64 {
    nodes * (6.5 * 24.0 + 7.0 * 16.0 + 5.0 * 96.0)
}

/// Bytes per load step of a Marshall curve held in memory and written out
/// (5 numbers a step in memory, a CSV row, a plot point).
pub const BYTES_PER_STEP: f64 = 5.0 * 8.0 + 16.0 + 120.0 + 40.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_largest_need_and_passes_what_fits() {
        let needs = [
            Need {
                key: "a".into(),
                value: "1".into(),
                bytes: 1e9,
                what: "x",
                advice: "less",
            },
            Need {
                key: "b".into(),
                value: "2".into(),
                bytes: 2e10,
                what: "y",
                advice: "less",
            },
        ];
        let e = check(&needs, Some(8e9)).unwrap_err();
        assert_eq!(e.key, "b");
        assert!(
            e.to_string().contains("21.0 GB") && e.to_string().contains("8.0 GB"),
            "{e}"
        );
        assert!(check(&needs, Some(3e10)).is_ok());
        assert!(check(&needs, None).is_ok());
    }

    #[test]
    fn a_million_particle_network_is_an_estimate_not_a_cap() {
        // 10^6 nodes: ~63 GB of factor; it passes on a machine that has it.
        let b = network_factor_bytes(1e6);
        assert!(b > 5e10 && b < 1e11, "{b}");
        let need = [Need {
            key: "specimen.particles".into(),
            value: "1000000".into(),
            bytes: b,
            what: "factor",
            advice: "less",
        }];
        assert!(check(&need, Some(1e11)).is_ok());
        assert!(check(&need, Some(2.4e10)).is_err());
    }
}
