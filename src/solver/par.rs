//! Deterministic data parallelism for the iterative solver's matrix
//! operations: the rows are cut into a **fixed** number of chunks that
//! depends on the matrix only (its row pointer, [`chunks_of`]), never on the
//! number of threads. Every
//! chunk is computed by the same sequential loop whichever thread runs it
//! (a row's product is the same in any chunk; the chunked Gauss–Seidel of
//! `amg` reads other chunks' values from before the sweep), so the results
//! are bit-identical for any thread count (`ASPHALT_DEM_THREADS`, default:
//! the machine's cores; `tests/solver_iterative_agrees.rs` compares 1 and 2
//! threads). Reductions (dot products) stay sequential.

use std::ops::Range;
use std::sync::OnceLock;

/// Most chunks.
pub const MAX_CHUNKS: usize = 16;

/// Worker threads: `ASPHALT_DEM_THREADS` if set (≥ 1), else the available
/// parallelism; read once.
pub fn threads() -> usize {
    static T: OnceLock<usize> = OnceLock::new();
    *T.get_or_init(|| {
        std::env::var("ASPHALT_DEM_THREADS")
            .ok()
            .and_then(|v| v.trim().parse::<usize>().ok())
            .filter(|&t| t >= 1)
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
            .min(MAX_CHUNKS)
    })
}

/// Chunks of about equal work for rows whose work ends at `ptr[r + 1]`
/// (a CSR row pointer): `min(MAX_CHUNKS, max(1, work / CHUNK_WORK))` ranges.
pub fn chunks_by_work(ptr: &[usize]) -> Vec<Range<usize>> {
    chunks_of(ptr, CHUNK_WORK, MAX_CHUNKS)
}

/// Chunks of at least `per` work each, at most `most` of them.
pub fn chunks_of(ptr: &[usize], per: usize, most: usize) -> Vec<Range<usize>> {
    let rows = ptr.len() - 1;
    let work = ptr[rows];
    let c = (work / per).clamp(1, most).min(rows.max(1));
    let mut out = Vec::with_capacity(c);
    let mut start = 0;
    for k in 1..=c {
        let target = k * work / c;
        let end = if k == c {
            rows
        } else {
            ptr.partition_point(|&p| p < target)
                .saturating_sub(1)
                .clamp(start, rows)
        };
        out.push(start..end);
        start = end;
    }
    out
}

/// Work (stored entries) per chunk at least, for [`chunks_by_work`].
pub const CHUNK_WORK: usize = 300_000;

/// Run `f` on every item, the items dealt round-robin to the threads (the
/// calling thread takes the first share); sequential with one thread.
fn each<T, F>(items: Vec<T>, f: F)
where
    T: Send,
    F: Fn(T) + Sync,
{
    let t = threads().min(items.len());
    if t <= 1 {
        items.into_iter().for_each(f);
        return;
    }
    let mut groups: Vec<Vec<T>> = (0..t).map(|_| Vec::new()).collect();
    for (k, item) in items.into_iter().enumerate() {
        groups[k % t].push(item);
    }
    let f = &f;
    std::thread::scope(|s| {
        let mut iter = groups.into_iter();
        let mine = iter.next();
        for g in iter {
            s.spawn(move || g.into_iter().for_each(f));
        }
        if let Some(g) = mine {
            g.into_iter().for_each(f);
        }
    });
}

/// Fill `out` part by part, `f(rows, out[rows])`, the parts in parallel
/// (`parts`: consecutive ranges covering `out`'s rows).
pub fn for_parts<F>(out: &mut [f64], parts: Vec<Range<usize>>, f: F)
where
    F: Fn(Range<usize>, &mut [f64]) + Sync,
{
    let mut items = Vec::with_capacity(parts.len());
    let mut rest = out;
    let mut start = 0;
    for r in parts {
        let (head, tail) = rest.split_at_mut(r.end - start);
        start = r.end;
        rest = tail;
        items.push((r, head));
    }
    each(items, |(r, slice)| f(r, slice));
}

/// `f(part)` for each part, in parallel; the results in part order.
pub fn map_parts<T, F>(parts: &[Range<usize>], f: F) -> Vec<T>
where
    T: Send,
    F: Fn(Range<usize>) -> T + Sync,
{
    let mut slots: Vec<Option<T>> = (0..parts.len()).map(|_| None).collect();
    let items: Vec<(Range<usize>, &mut Option<T>)> =
        parts.iter().cloned().zip(slots.iter_mut()).collect();
    each(items, |(r, slot)| *slot = Some(f(r)));
    slots.into_iter().flatten().collect()
}
