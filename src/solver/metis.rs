//! Nested dissection by METIS (`METIS_NodeND`: multilevel vertex separators
//! with refinement; Karypis & Kumar, *SIAM J. Sci. Comput.* 20(1):359–392,
//! 1998), the fill-reducing ordering CHOLMOD tries after AMD. One of the
//! orderings [`super::cholesky`] analyses for large systems; it keeps the
//! one with the smallest factor. Deterministic on one platform: METIS's
//! random numbers come from the C library's `rand`, seeded with [`SEED`] at
//! each call, so the same graph gives the same ordering on every run with
//! the same C library (another C library may give another ordering, and so
//! another rounding of the factor). That generator and the signal handlers
//! METIS installs during a call are process-wide, so calls are serialised
//! by a lock.
//!
//! The one place of the crate that calls C: the graph is copied into
//! METIS's 32-bit index arrays (a graph too large for them is `None`, the
//! caller keeps its other orderings) and METIS writes only into the two
//! permutation arrays of the given length.
#![allow(
    unsafe_code,
    reason = "the FFI call to METIS_NodeND and METIS_SetDefaultOptions; the buffers are sized as their documentation requires"
)]

use super::ordering::Graph;
use metis_sys::{
    METIS_NOPTIONS, METIS_NodeND, METIS_SetDefaultOptions, idx_t,
    moptions_et_METIS_OPTION_NUMBERING, moptions_et_METIS_OPTION_SEED, rstatus_et_METIS_OK,
};

/// Seed of METIS's random number generator.
pub const SEED: idx_t = 1;

/// Serialises the calls into METIS (its random state and signal handlers
/// are process-wide).
static METIS: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// The elimination order (position → vertex) METIS's nested dissection gives
/// `g`; `None` when the graph does not fit METIS's 32-bit indices or METIS
/// reports an error.
pub fn node_nd(g: &Graph) -> Option<Vec<usize>> {
    let n = g.start.len().checked_sub(1)?;
    let mut nv = idx_t::try_from(n).ok()?;
    let mut xadj: Vec<idx_t> = g
        .start
        .iter()
        .map(|&s| idx_t::try_from(s).ok())
        .collect::<Option<_>>()?;
    let mut adjncy: Vec<idx_t> = g
        .adj
        .iter()
        .map(|&v| idx_t::try_from(v).ok())
        .collect::<Option<_>>()?;
    if n == 0 {
        return Some(Vec::new());
    }
    let mut options: [idx_t; METIS_NOPTIONS as usize] = [0; METIS_NOPTIONS as usize];
    let mut perm: Vec<idx_t> = vec![0; n];
    let mut iperm: Vec<idx_t> = vec![0; n];
    let _only = METIS
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    // SAFETY: `options` has the METIS_NOPTIONS entries METIS fills; xadj has
    // n + 1 entries and adjncy xadj[n] (a symmetric CSR graph without self
    // loops or repeats, as `Graph` is; METIS only reads them), vwgt may be
    // null, perm and iperm have n entries each. The lock above keeps other
    // threads of this crate out of METIS while it holds the process's
    // SIGABRT/SIGTERM handlers.
    let status = unsafe {
        METIS_SetDefaultOptions(options.as_mut_ptr());
        options[moptions_et_METIS_OPTION_NUMBERING as usize] = 0;
        options[moptions_et_METIS_OPTION_SEED as usize] = SEED;
        METIS_NodeND(
            &raw mut nv,
            xadj.as_mut_ptr(),
            adjncy.as_mut_ptr(),
            std::ptr::null_mut(),
            options.as_mut_ptr(),
            perm.as_mut_ptr(),
            iperm.as_mut_ptr(),
        )
    };
    if status != rstatus_et_METIS_OK {
        return None;
    }
    // perm[i] is the vertex eliminated i-th (METIS manual, METIS_NodeND).
    let order: Vec<usize> = perm
        .iter()
        .map(|&v| usize::try_from(v).ok().filter(|&v| v < n))
        .collect::<Option<_>>()?;
    let mut seen = vec![false; n];
    for &v in &order {
        if std::mem::replace(&mut seen[v], true) {
            return None;
        }
    }
    Some(order)
}
