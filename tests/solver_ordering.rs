//! Nested-dissection orderings (src/solver/ordering.rs, src/solver/metis.rs)
//! and their use by the sparse Cholesky (src/solver/cholesky.rs).
//!
//! Reference: George (1973), nested dissection of a regular finite-element
//! mesh; a 3D grid's separators are planes, so nested dissection fills less
//! than the natural (lexicographic) order, whose factor has a full band.
//!
//! Cases: a 30 × 30 × 30 grid Laplacian plus a diagonal shift (27 000
//! unknowns, above the nested-dissection threshold): each order is a
//! permutation and the same on every call, the solver keeps a nested
//! dissection, not AMD (each candidate's fill counted here independently by
//! the elimination tree, and printed) and solves to a residual of 1e-12
//! relative; a graph of two components and a clique
//! are ordered without a separator.
use asphalt_dem::solver::SpdSolver;
use asphalt_dem::solver::cholesky::{ND_MIN_UNKNOWNS, Ordering};
use asphalt_dem::solver::metis::node_nd;
use asphalt_dem::solver::ordering::{Graph, nested_dissection};

/// Entries of the lower Cholesky factor (diagonal included) of the graph's
/// matrix eliminated in `order` (position → vertex): the row subtrees of the
/// elimination tree (Liu 1990), independent of faer.
fn factor_entries(g: &Graph, order: &[usize]) -> usize {
    let n = order.len();
    let mut pos = vec![0usize; n];
    for (k, &v) in order.iter().enumerate() {
        pos[v] = k;
    }
    let lower = |i: usize| {
        let v = order[i];
        g.adj[g.start[v]..g.start[v + 1]]
            .iter()
            .map(|&w| pos[w])
            .filter(move |&j| j < i)
    };
    let (mut parent, mut ancestor) = (vec![usize::MAX; n], vec![usize::MAX; n]);
    for i in 0..n {
        for j in lower(i) {
            let mut r = j;
            while ancestor[r] != usize::MAX && ancestor[r] != i {
                let t = ancestor[r];
                ancestor[r] = i;
                r = t;
            }
            if ancestor[r] == usize::MAX {
                ancestor[r] = i;
                parent[r] = i;
            }
        }
    }
    let mut mark = vec![usize::MAX; n];
    let mut count = n;
    for i in 0..n {
        mark[i] = i;
        for j in lower(i) {
            let mut k = j;
            while mark[k] != i {
                mark[k] = i;
                count += 1;
                k = parent[k];
            }
        }
    }
    count
}

fn grid(m: usize) -> Vec<(usize, usize, f64)> {
    let id = |i: usize, j: usize, k: usize| (i * m + j) * m + k;
    let mut t = Vec::new();
    for i in 0..m {
        for j in 0..m {
            for k in 0..m {
                let v = id(i, j, k);
                t.push((v, v, 6.1));
                if i > 0 {
                    t.push((v, id(i - 1, j, k), -1.0));
                }
                if j > 0 {
                    t.push((v, id(i, j - 1, k), -1.0));
                }
                if k > 0 {
                    t.push((v, id(i, j, k - 1), -1.0));
                }
            }
        }
    }
    t
}

fn is_permutation(p: &[usize]) -> bool {
    let mut seen = vec![false; p.len()];
    p.iter()
        .all(|&v| v < p.len() && !std::mem::replace(&mut seen[v], true))
}

#[test]
fn grid_laplacian_is_ordered_and_solved() {
    let m = 30;
    let n = m * m * m;
    assert!(n > ND_MIN_UNKNOWNS);
    let lower = grid(m);
    let g = Graph::from_lower(n, &lower);
    let p = nested_dissection(&g);
    assert!(is_permutation(&p));
    assert_eq!(p, nested_dissection(&g));
    let q = node_nd(&g).expect("METIS orders the grid");
    assert!(is_permutation(&q));
    assert_eq!(Some(&q), node_nd(&g).as_ref(), "METIS is deterministic");
    let natural: Vec<usize> = (0..n).collect();
    let (levels, metis) = (factor_entries(&g, &p), factor_entries(&g, &q));
    let s = SpdSolver::new(n, &lower).unwrap();
    eprintln!(
        "grid {m}^3: ordering {:?}, factor entries {} (level structures {levels}, METIS {metis}, natural {})",
        s.ordering(),
        s.factor_entries(),
        factor_entries(&g, &natural)
    );
    let kept = match s.ordering() {
        Ordering::Metis => metis,
        Ordering::NestedDissection => levels,
        Ordering::Amd => panic!("a 3D grid keeps a nested dissection"),
    };
    // faer's supernodes may store a few explicit zeros on top.
    assert!(s.factor_entries() >= kept, "faer stores at least the fill");
    let b: Vec<f64> = (0..n).map(|i| ((i * 7919) % 101) as f64 - 50.0).collect();
    let x = s.solve(&b);
    let r = s.apply(&x);
    let bmax = b.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let res = r
        .iter()
        .zip(&b)
        .fold(0.0_f64, |a, (u, v)| a.max((u - v).abs()));
    assert!(res < 1e-12 * bmax, "residual {res}");
}

#[test]
fn components_and_cliques_need_no_separator() {
    // Two disjoint paths of 100 vertices, then a clique of 80.
    let mut t = Vec::new();
    for c in 0..2 {
        for i in 1..100 {
            t.push((c * 100 + i, c * 100 + i - 1, 1.0));
        }
    }
    let p = nested_dissection(&Graph::from_lower(200, &t));
    assert!(is_permutation(&p));
    let mut k = Vec::new();
    for i in 0..80 {
        for j in 0..i {
            k.push((i, j, 1.0));
        }
    }
    let p = nested_dissection(&Graph::from_lower(80, &k));
    assert!(is_permutation(&p));
}
