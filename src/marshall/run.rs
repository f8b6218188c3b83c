//! Time stepping of the Marshall test (small strain, Eqn 9): the upper head
//! moves down at the constant rate; each step solves the equilibrium of the
//! free nodes.
//!
//! * `hereditary`: element force f = κ ∫ E(t − s) dε(s) (recursive Prony
//!   update, [`crate::solver::viscoelastic`]); κ = k_n(E_ref)/E_ref with E_ref
//!   the long-time modulus, so k_n(t) = κ E(t). For a constant Δt the
//!   incremental stiffness E_incr·K_κ is the same at every step.
//! * `secant`: f = k_n(t) ε with k_n(t) the two-particle k_total at E(t)
//!   (Eqn 4). When every element scales alike (uniform stiffness) the unit
//!   solution is scaled; otherwise K is refactorised each step with the
//!   symbolic analysis reused.
//!
//! Three paths, one mechanism ([`run_stepping`] is the general one):
//!
//! * bands + hereditary ([`run`]): every element relaxes with the same shape
//!   E(t), so with a fixed set of driven nodes the displacement field is the
//!   elastic unit field û (K_κ û = 0 on the free dofs, head at −1 m) times the
//!   head displacement g(t) (correspondence principle): the discrete recursion
//!   inherits it exactly, element force f_e = κ_e ε̂_e H_n with H_n the scalar
//!   recursion of g. One factorisation and one solve serve the curve;
//!   `tests/marshall_fast_path.rs` checks it against [`run_stepping`].
//! * bands + secant ([`run`]): u = g(t) û(K(t)).
//! * rigid heads ([`run_stepping`]): the set of nodes tied to a head changes
//!   (active set, below), so each step solves the incremental problem; the
//!   factorisation is reused while the set and stiffness stay the same.
//!
//! Unilateral contact of the rigid heads (active set per step): a candidate
//! particle of a head touches it when its gap g = g₀ − n·(u_i − u_head)
//! becomes negative in the trial solution; it is then tied to the head at the
//! point of the trial position projected back onto the head surface
//! (u_i ← u_i + g n) and moves with the head (no slip). A tied particle leaves
//! the head when the head would pull it (reaction P·n > 0). The step is
//! re-solved until no particle enters or leaves. `head_contact:
//! frictionless` ties only the normal component (the node is solved in its
//! frame n, e_y, n × e_y; [`crate::solver::assemble_framed`]) and releases
//! one particle per pass, the most pulled.
//!
//! The Marshall force is the vertical force the upper head applies,
//! F = Σ over its tied nodes of the element forces' z components (compression > 0).

#![allow(
    clippy::cast_possible_truncation,
    reason = "node, element and tetrahedron ids are u32: specimens are validated below 2^31 particles and the memory check refuses networks anywhere near 2^32 entries"
)]

use super::loading::{Candidate, HeadContact, Heads, RigidHeads};
use super::{Formulation, MarshallError};
use crate::failure::stone::Stone;
use crate::failure::{Bond, Event, Failure, Trace};
use crate::network::{Element, Network};
use crate::solver::amg::rigid_body_modes;
use crate::solver::element::resisting;
use crate::solver::lowrank::{Change, Entries, LowRank};
use crate::solver::par::map_indexed;
use crate::solver::viscoelastic::{History, Relaxation};
use crate::solver::{
    Dofs, Frame, LinearSolver, SolveError, SolveStats, SolverConfig, Triplets, assemble,
    assemble_framed,
};

/// A force–displacement curve with the final displacement field.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Time, s.
    pub t: Vec<f64>,
    /// Head displacement, m.
    pub u: Vec<f64>,
    /// Force on the upper head, N.
    pub f_top: Vec<f64>,
    /// Force on the lower head, N (equilibrium check: equals `f_top`).
    pub f_bottom: Vec<f64>,
    /// Nodes in contact with the (upper, lower) head at each time.
    pub contacts: Vec<[usize; 2]>,
    /// Nodes on the (upper, lower) head at the last step.
    pub head_nodes: [Vec<u32>; 2],
    /// Node displacements at the last step, m.
    pub displacement: Vec<[f64; 3]>,
    /// Wall-clock seconds in assembly, factorisation and solves (for the
    /// bench; never written to an output file).
    pub timing: [f64; 3],
    /// What the linear solves did (`summary.json` → `solver`).
    pub solver: SolveStats,
    /// The springs of each step of [`run_corotational_recording`]: per
    /// element (stiffness N/m, rest length m) — the secant k_n(t) and the
    /// initial length, or the hereditary κ E_incr and L0 − a_n/E_incr.
    /// Empty on every other path (engine decks of the whole curve read it).
    pub springs: Vec<Vec<[f64; 2]>>,
    /// With failure ([`Problem::failure`]): the damage along the curve.
    pub failure: Option<Trace>,
}

impl Curve {
    /// The unloaded state at t = 0.
    fn start(n_nodes: usize, contacts: [usize; 2]) -> Self {
        Self {
            t: vec![0.0],
            u: vec![0.0],
            f_top: vec![0.0],
            f_bottom: vec![0.0],
            contacts: vec![contacts],
            head_nodes: [Vec::new(), Vec::new()],
            displacement: vec![[0.0; 3]; n_nodes],
            timing: [0.0; 3],
            solver: SolveStats::default(),
            springs: Vec::new(),
            failure: None,
        }
    }

    /// The curve as (displacement mm, force kN) points for plots.
    pub fn points_mm_kn(&self) -> Vec<(f64, f64)> {
        self.u
            .iter()
            .zip(&self.f_top)
            .map(|(u, f)| (u * 1e3, f * 1e-3))
            .collect()
    }

    /// Append one state.
    fn push(&mut self, t: f64, u: f64, f_top: f64, f_bottom: f64, contacts: [usize; 2]) {
        self.t.push(t);
        self.u.push(u);
        self.f_top.push(f_top);
        self.f_bottom.push(f_bottom);
        self.contacts.push(contacts);
    }

    /// Store the final displacement field (3 per node).
    fn set_displacement(&mut self, u: &[f64]) {
        for (i, d) in self.displacement.iter_mut().enumerate() {
            *d = [u[3 * i], u[3 * i + 1], u[3 * i + 2]];
        }
    }
}

/// A solution path ([`run`], [`run_stepping`], [`run_corotational`]).
pub type Path = fn(&Problem) -> Result<Curve, MarshallError>;

/// The problem of one run.
pub struct Problem<'a> {
    /// Nodes and elements (their `k_n` is ignored; stiffness comes from `k_of_eb`).
    pub network: &'a Network,
    /// Head nodes.
    pub heads: &'a Heads,
    /// Element stiffness k_n (N/m) of element `e` at matrix modulus `eb` (Pa).
    pub k_of_eb: &'a dyn Fn(usize, f64) -> Result<f64, MarshallError>,
    /// Matrix modulus history E(t) in physical time.
    pub relaxation: Relaxation,
    /// Formulation.
    pub formulation: Formulation,
    /// Head speed, m/s.
    pub rate: f64,
    /// Final displacement, m.
    pub max_u: f64,
    /// Steps.
    pub steps: usize,
    /// Rigid heads in unilateral contact (option `rigid_heads`); `None`: the
    /// nodes of `heads` are bonded to the heads throughout (option `bands`).
    pub contact: Option<&'a RigidHeads>,
    /// Further dofs (3·node + axis) held at zero, e.g. lateral rollers of a
    /// verification lattice; for the Marshall test empty, or the axial pin of
    /// frictionless heads ([`RigidHeads::axial_pin`]). On a node that a
    /// frictionless head ties, only y (3·node + 1) may be held: its x and z
    /// are solved in the contact's frame.
    pub extra_fixed: Vec<usize>,
    /// The linear solver (scenario `solver`).
    pub solver: SolverConfig,
    /// Element failure (scenario `failure`, an extension); `None`: the
    /// elements stay linear (the paper's model, every path unchanged).
    pub failure: Option<&'a Failure>,
}

struct Setup {
    dofs: Dofs,
    top_dof: Vec<usize>,
    bottom_dof: Vec<usize>,
}

fn setup(p: &Problem) -> Setup {
    let n = p.network.nodes.len();
    let mut fixed = vec![false; 3 * n];
    for &i in p.heads.top.iter().chain(&p.heads.bottom) {
        for a in 0..3 {
            fixed[3 * i as usize + a] = true;
        }
    }
    for &d in &p.extra_fixed {
        fixed[d] = true;
    }
    Setup {
        dofs: Dofs::new(&fixed),
        top_dof: p.heads.top.iter().map(|&i| 3 * i as usize + 2).collect(),
        bottom_dof: p.heads.bottom.iter().map(|&i| 3 * i as usize + 2).collect(),
    }
}

fn with_k(els: &[Element], k: &[f64]) -> Vec<Element> {
    els.iter()
        .zip(k)
        .map(|(e, &k)| Element { k_n: k, ..*e })
        .collect()
}

/// Forces the elements exert on the head nodes: (upper head, lower head), z, N.
fn head_forces(els: &[Element], f: &[f64], s: &Setup, n_nodes: usize) -> (f64, f64) {
    let r = resisting(els, f, n_nodes);
    // Upper head: the elements push it up (−r_z > 0) in compression.
    let top: f64 = s.top_dof.iter().map(|&d| -r[d]).sum();
    let bottom: f64 = s.bottom_dof.iter().map(|&d| r[d]).sum();
    (top, bottom)
}

/// The reference modulus E_ref (long-time, or E(0) when there is none) and
/// the element stiffnesses k_n(E_ref).
fn reference(p: &Problem) -> Result<(f64, Vec<f64>), MarshallError> {
    let e_ref = if p.relaxation.e_inf > 0.0 {
        p.relaxation.e_inf
    } else {
        p.relaxation.at(0.0)
    };
    let k_ref = (0..p.network.elements.len())
        .map(|e| (p.k_of_eb)(e, e_ref))
        .collect::<Result<_, _>>()?;
    Ok((e_ref, k_ref))
}

/// The checks of a run before its first solve: every element's stiffness
/// at the reference modulus, and the failure law's teeth for each element
/// ([`crate::failure::Failure::bonds`]).
///
/// # Errors
///
/// `MarshallError` naming the key whose value a run would stop at.
pub fn check(p: &Problem) -> Result<(), MarshallError> {
    let (_, k_ref) = reference(p)?;
    if let Some(fl) = p.failure {
        fl.bonds(&k_ref)?;
    }
    Ok(())
}

/// Run the test (bands: the fast paths of the module doc; rigid heads:
/// [`run_stepping`]).
///
/// # Errors
///
/// `MarshallError` when the heads find no nodes or cannot seat, the contact set does not settle, a solve fails, or the curve is not finite.
pub fn run(p: &Problem) -> Result<Curve, MarshallError> {
    if p.contact.is_some() || p.failure.is_some() {
        return run_stepping(p);
    }
    let s = setup(p);
    let els = &p.network.elements;
    let n_nodes = p.network.nodes.len();
    let dt = p.max_u / p.rate / p.steps as f64;
    let du = p.rate * dt;
    let (e_ref, k_ref) = reference(p)?;
    let mut curve = Curve::start(n_nodes, [p.heads.top.len(), p.heads.bottom.len()]);
    let clock = std::time::Instant::now;
    // Displacement field for the head at −1 m under the stiffnesses `k`.
    let mut last: Option<Vec<f64>> = None;
    let mut unit = |k: &[f64], solver: &mut Option<LinearSolver>, curve: &mut Curve| {
        let t0 = clock();
        let (lower, coupling) = assemble(&with_k(els, k), &s.dofs);
        curve.timing[0] += t0.elapsed().as_secs_f64();
        let t0 = clock();
        if s.dofs.n_free > 0 {
            match solver.as_mut() {
                None => {
                    *solver = Some(LinearSolver::from_triplets(
                        s.dofs.n_free,
                        lower,
                        &p.solver,
                        || rigid_body_modes(&s.dofs.eq, s.dofs.n_free, &p.network.nodes),
                    )?);
                }
                Some(sv) => {
                    sv.refactor(&lower)?;
                    drop(lower);
                }
            }
        }
        curve.timing[1] += t0.elapsed().as_secs_f64();
        let mut rhs = vec![0.0; s.dofs.n_free];
        for &(q, d, v) in &coupling {
            if s.top_dof.contains(&d) {
                rhs[q] += v;
            }
        }
        let t0 = clock();
        let x = match solver.as_mut() {
            Some(sv) => sv.solve(&rhs, last.as_deref())?,
            None => Vec::new(),
        };
        curve.timing[2] += t0.elapsed().as_secs_f64();
        last = Some(x.clone());
        let full: Vec<f64> = s
            .dofs
            .eq
            .iter()
            .enumerate()
            .map(|(d, eq)| match eq {
                Some(q) => x[*q],
                None if s.top_dof.contains(&d) => -1.0,
                None => 0.0,
            })
            .collect();
        Ok::<_, SolveError>(full)
    };
    let mut solver = None;
    let mut u1;
    match p.formulation {
        Formulation::Hereditary => {
            let kappa: Vec<f64> = k_ref.iter().map(|k| k / e_ref).collect();
            u1 = unit(&kappa, &mut solver, &mut curve)?;
            let f1: Vec<f64> = els
                .iter()
                .zip(&kappa)
                .map(|(e, k)| k * e.elongation(&u1))
                .collect();
            let (ft1, fb1) = head_forces(els, &f1, &s, n_nodes);
            let decay = p.relaxation.decay(dt);
            let mut h = History::new(p.relaxation.terms.len());
            for n in 1..=p.steps {
                let g = n as f64 * du;
                let hn = h.step(&p.relaxation, &decay, g);
                curve.push(n as f64 * dt, g, ft1 * hn, fb1 * hn, curve.contacts[0]);
            }
        }
        Formulation::Secant => {
            u1 = unit(&k_ref, &mut solver, &mut curve)?;
            for n in 1..=p.steps {
                let t = n as f64 * dt;
                let un = n as f64 * du;
                let eb = p.relaxation.at(t);
                let k_now: Vec<f64> = (0..els.len())
                    .map(|e| (p.k_of_eb)(e, eb))
                    .collect::<Result<_, _>>()?;
                let r0 = k_now[0] / k_ref[0];
                let uniform = k_now
                    .iter()
                    .zip(&k_ref)
                    .all(|(a, b)| (a / b - r0).abs() <= 1e-14 * r0);
                if !uniform {
                    u1 = unit(&k_now, &mut solver, &mut curve)?;
                }
                let f: Vec<f64> = els
                    .iter()
                    .zip(&k_now)
                    .map(|(e, k)| k * un * e.elongation(&u1))
                    .collect();
                let (ft, fb) = head_forces(els, &f, &s, n_nodes);
                curve.push(t, un, ft, fb, curve.contacts[0]);
            }
        }
    }
    if let Some(sv) = &solver {
        curve.solver = sv.stats().clone();
    }
    curve.head_nodes = [p.heads.top.clone(), p.heads.bottom.clone()];
    let g = p.steps as f64 * du;
    u1.iter_mut().for_each(|x| *x *= g);
    curve.set_displacement(&u1);
    Ok(curve)
}

/// The factorised system of the current tie set and element stiffnesses.
///
/// Direct: the free dofs of the current tie set (a new numbering and a new
/// factorisation when the set changes, the symbolic analysis reused while it
/// does not). Iterative: one numbering for the whole run — every dof but the
/// `extra_fixed` ones — with a tied dof's row and column reduced to its
/// diagonal entry and a zero right-hand side (d x = 0; the tied values are
/// the prescribed ones, set after the solve), so a change of the contact set or
/// of the stiffnesses only replaces the matrix and the multigrid hierarchy is
/// kept (rebuilt only when it stops converging fast, [`crate::solver::linear`]);
/// each solve starts from the previous solution.
struct System {
    fixed: Vec<bool>,
    frames: Vec<Option<Frame>>,
    k: Vec<f64>,
    dofs: Dofs,
    coupling: Triplets,
    solver: Option<LinearSolver>,
    /// Iterative: the tied dofs of the current matrix (equation numbers).
    tied: Vec<bool>,
    /// Iterative: the previous solution.
    last: Option<Vec<f64>>,
    /// Statistics of replaced direct solvers.
    stats: SolveStats,
    /// The stiffnesses the system stands for: `k` (factorised) plus the
    /// low-rank corrections of `changed`.
    k_eff: Vec<f64>,
    /// Direct: elements whose stiffness changed since the factorisation.
    changed: Vec<Changed>,
    /// Their Woodbury columns.
    low: LowRank,
    /// Direct: the last base right-hand side and K₀⁻¹ of it.
    y_cache: Option<(Vec<f64>, Vec<f64>)>,
    /// Direct, failure: the elements likely to change next, most likely
    /// first (their columns are solved with a needed one, [`LowRank::set`]).
    hint: Vec<usize>,
}

impl System {
    fn stats(&self) -> SolveStats {
        let mut s = self.stats.clone();
        if let Some(sv) = &self.solver {
            s.merge(sv.stats());
        }
        s
    }
}

/// Express the 3-vectors of the nodes with a frame in it (q = Q v), or
/// back in global coordinates (v = Qᵀ q) when `back`.
fn to_frames(v: &mut [f64], frames: &[Option<Frame>], back: bool) {
    for (i, f) in frames.iter().enumerate() {
        let Some(q) = f else { continue };
        let w = [v[3 * i], v[3 * i + 1], v[3 * i + 2]];
        for a in 0..3 {
            v[3 * i + a] = (0..3)
                .map(|b| if back { q[b][a] * w[b] } else { q[a][b] * w[b] })
                .sum();
        }
    }
}

/// Solve K_ff x_f = −(b_f + K_fp x_p) for the full vector x (x_p taken from
/// `x` at the fixed dofs), as [`System`] describes. A node with a frame
/// (`frames[node]`, frictionless contact) has its dofs — `fixed`, and the
/// parts of `b` and `x` — in that frame inside the solve; `b` and `x` are
/// global on entry and `x` is global on return.
#[allow(
    clippy::too_many_arguments,
    reason = "one solve of the stepping loop: its state and inputs"
)]
fn solve_linear(
    sys: &mut Option<System>,
    p: &Problem,
    k: &[f64],
    fixed: &[bool],
    frames: &[Option<Frame>],
    b: &[f64],
    x: &mut [f64],
    timing: &mut [f64; 3],
) -> Result<(), SolveError> {
    if frames.iter().all(Option::is_none) {
        return solve_in_frames(sys, p, k, fixed, &[], b, x, timing);
    }
    let mut bl = b.to_vec();
    to_frames(&mut bl, frames, false);
    to_frames(x, frames, false);
    let r = solve_in_frames(sys, p, k, fixed, frames, &bl, x, timing);
    to_frames(x, frames, true);
    r
}

/// [`solve_linear`] with `b` and `x` already in the nodes' frames.
#[allow(
    clippy::too_many_arguments,
    reason = "one solve of the stepping loop: its state and inputs"
)]
fn solve_in_frames(
    sys: &mut Option<System>,
    p: &Problem,
    k: &[f64],
    fixed: &[bool],
    frames: &[Option<Frame>],
    b: &[f64],
    x: &mut [f64],
    timing: &mut [f64; 3],
) -> Result<(), SolveError> {
    let els = &p.network.elements;
    let n_dofs = fixed.len();
    let mut base = vec![false; n_dofs];
    for &d in &p.extra_fixed {
        base[d] = true;
    }
    let n_base = base.iter().filter(|f| !**f).count();
    if p.solver.iterative_for(n_base) {
        return solve_iterative(sys, p, k, fixed, frames, &base, b, x, timing);
    }
    let clock = std::time::Instant::now;
    let same_set = sys
        .as_ref()
        .is_some_and(|s| s.fixed == fixed && s.frames == frames);
    let unchanged = same_set && sys.as_ref().is_some_and(|s| s.k_eff == k);
    let low_rank = !unchanged
        && same_set
        && frames.iter().all(Option::is_none)
        && sys.as_mut().is_some_and(|s| {
            let t0 = clock();
            let ok = s.set_low_rank(els, k).unwrap_or(false);
            timing[1] += t0.elapsed().as_secs_f64();
            ok
        });
    if !unchanged && !low_rank {
        refactor_direct(sys, p, k, fixed, frames, same_set, timing)?;
    }
    let Some(s) = sys.as_mut() else {
        return Ok(());
    };
    let mut rhs = vec![0.0; s.dofs.n_free];
    for (d, eq) in s.dofs.eq.iter().enumerate() {
        if let Some(q) = eq {
            rhs[*q] = -b[d];
        }
    }
    for &(q, d, v) in &s.coupling {
        rhs[q] -= v * x[d];
    }
    // y = K₀⁻¹ rhs: the base part kept while it repeats (the events at one
    // head displacement), the changed elements' part of K_fp x_p from their
    // columns z = K₀⁻¹ g (rhs −= Δk g_f (g_p · x_p)).
    let t0 = clock();
    let known = s
        .y_cache
        .as_ref()
        .and_then(|(r0, y0)| s.low.in_span(&rhs, r0, y0));
    let mut xf = match (s.solver.as_mut(), known) {
        (None, _) => Vec::new(),
        (Some(_), Some(y)) => y,
        (Some(sv), None) => {
            let y0 = sv.solve(&rhs, None)?;
            s.y_cache = Some((rhs, y0.clone()));
            y0
        }
    };
    timing[2] += t0.elapsed().as_secs_f64();
    let cols = s.low.columns();
    for (c, z) in s
        .changed
        .iter()
        .filter(|c| !c.change.g.is_empty())
        .zip(cols)
    {
        let gp: f64 = c.fixed.iter().map(|&(d, v)| v * x[d]).sum();
        if gp != 0.0 {
            for (xi, zi) in xf.iter_mut().zip(z) {
                *xi -= c.change.dk * gp * zi;
            }
        }
    }
    let xf = if s.changed.is_empty() {
        xf
    } else {
        match s.low.correct(xf) {
            Some(xc) if s.residual_ok(els, k, b, &xc, x) => xc,
            // The correction lost accuracy: factorise the changed matrix.
            _ => {
                refactor_direct(sys, p, k, fixed, frames, true, timing)?;
                return solve_in_frames(sys, p, k, fixed, frames, b, x, timing);
            }
        }
    };
    for (d, eq) in s.dofs.eq.iter().enumerate() {
        if let Some(q) = eq {
            x[d] = xf[*q];
        }
    }
    Ok(())
}

/// Most changed elements a direct factorisation carries as low-rank
/// corrections before it is refactorised ([`crate::solver::lowrank`]),
/// below [`LARGE_WINDOW_MIN_UNKNOWNS`].
const MAX_LOW_RANK: usize = 48;

/// From this many free unknowns on, a direct factorisation carries
/// [`LARGE_MAX_LOW_RANK`] changes and solves its columns in blocks of
/// [`LARGE_COLUMN_BLOCK`] ([`low_rank_window`]).
const LARGE_WINDOW_MIN_UNKNOWNS: usize = 20_000;

/// [`MAX_LOW_RANK`] from [`LARGE_WINDOW_MIN_UNKNOWNS`] on.
const LARGE_MAX_LOW_RANK: usize = 96;

/// [`COLUMN_BLOCK`] from [`LARGE_WINDOW_MIN_UNKNOWNS`] on.
const LARGE_COLUMN_BLOCK: usize = 16;

// The spares of a block (all but the needed column) fit in what a LowRank keeps.
const _: () = assert!(LARGE_COLUMN_BLOCK < crate::solver::lowrank::MAX_SPARE);

/// The low-rank window of a direct factorisation of `n_free` unknowns: (most
/// changed elements carried before it is refactorised, columns solved in one
/// block). A fixed rule of the size, never a timing, so a run's result does
/// not depend on the machine. A factorisation costs more solves the larger
/// the system (its work grows faster than the factor's size) while a
/// correction costs one pass over the columns held, so large systems carry
/// more changes; and a block of columns costs little more than one (the
/// solve reads the factor once), so they solve more spares with each.
/// Both settings and the sweep they were chosen from are measured in
/// docs/performance.md ("Column blocks" at paper size, "Low-rank window" on
/// the 1 mm graded specimen).
fn low_rank_window(n_free: usize) -> (usize, usize) {
    if n_free < LARGE_WINDOW_MIN_UNKNOWNS {
        (MAX_LOW_RANK, COLUMN_BLOCK)
    } else {
        (LARGE_MAX_LOW_RANK, LARGE_COLUMN_BLOCK)
    }
}

/// The `k` largest of `ratio(e)` over e < n (`None` and NaN left out),
/// (ratio, e), largest first and of equal ones the first e. Each part of
/// [`crate::solver::par::ranges`] keeps its own first k, then they are merged
/// (a stable sort keeps the parts' order among equal ratios): the same list
/// as one sequential pass for any thread count.
fn top_ratios<F>(n: usize, k: usize, ratio: F) -> Vec<(f64, usize)>
where
    F: Fn(usize) -> Option<f64> + Sync,
{
    let parts = crate::solver::par::ranges(n);
    let tops = crate::solver::par::map_parts(&parts, |range| {
        let mut top: Vec<(f64, usize)> = Vec::with_capacity(k + 1);
        for e in range {
            let Some(r) = ratio(e).filter(|r| !r.is_nan()) else {
                continue;
            };
            if top.len() < k || top.last().is_some_and(|l| r > l.0) {
                let at = top.partition_point(|t| t.0 >= r);
                top.insert(at, (r, e));
                top.truncate(k);
            }
        }
        top
    });
    let mut top: Vec<(f64, usize)> = tops.into_iter().flatten().collect();
    // The parts' comparison (NaN is left out, so partial_cmp is total here).
    top.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap_or(std::cmp::Ordering::Equal));
    top.truncate(k);
    top
}

/// The first of `ranked` elements if it is over its strength (f/f_i > OVER).
fn first_over(ranked: &[(f64, usize)]) -> Option<usize> {
    ranked.first().filter(|t| t.0 > OVER).map(|t| t.1)
}

/// Columns solved in one block when a changed element needs its column:
/// it and the likeliest next ones ([`System::hint`]), below
/// [`LARGE_WINDOW_MIN_UNKNOWNS`].
const COLUMN_BLOCK: usize = 4;

/// An element's g = ∂(elongation)/∂x split into its free part
/// (equation, value) and its prescribed part (dof, value).
fn split(dofs: &Dofs, el: &Element) -> (Entries, Entries) {
    let (mut g, mut fixed) = (Vec::new(), Vec::new());
    for (node, sign) in [(el.i, -1.0), (el.j, 1.0)] {
        for a in 0..3 {
            let d = 3 * node as usize + a;
            let v = sign * el.normal[a];
            match dofs.eq[d] {
                Some(q) => g.push((q, v)),
                None => fixed.push((d, v)),
            }
        }
    }
    (g, fixed)
}

/// An element whose stiffness differs from the factorised one.
struct Changed {
    change: Change,
    /// Its entries at prescribed dofs (full dof number, value).
    fixed: Vec<(usize, f64)>,
}

impl System {
    /// Carry the stiffnesses `k` as low-rank corrections of the factorised
    /// ones when few differ (direct solver only); false when it cannot.
    fn set_low_rank(&mut self, els: &[Element], k: &[f64]) -> Result<bool, SolveError> {
        let Some(sv) = self.solver.as_mut() else {
            return Ok(false);
        };
        if !self.tied.is_empty() || sv.stats().kind != "direct" {
            return Ok(false);
        }
        #[allow(clippy::float_cmp, reason = "which stiffnesses changed at all")]
        let diff: Vec<usize> = (0..els.len()).filter(|&e| k[e] != self.k[e]).collect();
        let (window, block) = low_rank_window(self.dofs.n_free);
        if diff.len() > window {
            return Ok(false);
        }
        let mut changed = Vec::with_capacity(diff.len());
        for &e in &diff {
            let (g, fixed) = split(&self.dofs, &els[e]);
            changed.push(Changed {
                change: Change {
                    key: e,
                    g,
                    dk: k[e] - self.k[e],
                },
                fixed,
            });
        }
        let likely: Vec<(usize, Entries)> = self
            .hint
            .iter()
            .filter(|e| diff.binary_search(e).is_err())
            .map(|&e| (e, split(&self.dofs, &els[e]).0))
            .collect();
        let n = self.dofs.n_free;
        let free: Vec<Change> = changed
            .iter()
            .filter(|c| !c.change.g.is_empty())
            .map(|c| c.change.clone())
            .collect();
        self.low
            .set(free, &likely, block, n, |b| sv.solve_many(b))?;
        self.changed = changed;
        self.k_eff = k.to_vec();
        Ok(true)
    }

    /// The corrected solution satisfies K x = −b on the free dofs to 1e-11
    /// of the element forces' scale (checked through the elements).
    fn residual_ok(&self, els: &[Element], k: &[f64], b: &[f64], xf: &[f64], x: &[f64]) -> bool {
        let mut full = x.to_vec();
        for (d, eq) in self.dofs.eq.iter().enumerate() {
            if let Some(q) = eq {
                full[d] = xf[*q];
            }
        }
        let f = map_indexed(els.len().min(k.len()), |e| k[e] * els[e].elongation(&full));
        let scale = f.iter().map(|v| v * v).sum::<f64>().sqrt()
            + self
                .dofs
                .eq
                .iter()
                .zip(b)
                .filter(|(eq, _)| eq.is_some())
                .map(|(_, v)| v * v)
                .sum::<f64>()
                .sqrt();
        let r = resisting(els, &f, self.dofs.eq.len());
        let res = self
            .dofs
            .eq
            .iter()
            .enumerate()
            .filter(|(_, eq)| eq.is_some())
            .map(|(d, _)| (r[d] + b[d]).powi(2))
            .sum::<f64>()
            .sqrt();
        res <= 1e-11 * scale
    }
}

/// Assemble and factorise the direct system of the current set (the
/// symbolic analysis reused when the set is the same).
fn refactor_direct(
    sys: &mut Option<System>,
    p: &Problem,
    k: &[f64],
    fixed: &[bool],
    frames: &[Option<Frame>],
    same_set: bool,
    timing: &mut [f64; 3],
) -> Result<(), SolveError> {
    let clock = std::time::Instant::now;
    let els = &p.network.elements;
    let t0 = clock();
    let dofs = Dofs::new(fixed);
    let (lower, coupling) = assemble_framed(&with_k(els, k), &dofs, frames);
    timing[0] += t0.elapsed().as_secs_f64();
    let t0 = clock();
    let mut stats = sys.as_ref().map(System::stats).unwrap_or_default();
    let hint = sys
        .as_mut()
        .map(|s| std::mem::take(&mut s.hint))
        .unwrap_or_default();
    let solver = match (same_set, sys.take()) {
        (
            true,
            Some(System {
                solver: Some(mut sv),
                stats: old,
                ..
            }),
        ) => {
            stats = old;
            sv.refactor(&lower)?;
            Some(sv)
        }
        _ if dofs.n_free > 0 => Some(LinearSolver::new(dofs.n_free, &lower, &p.solver, || {
            framed_modes(&dofs, frames, &p.network.nodes)
        })?),
        _ => None,
    };
    timing[1] += t0.elapsed().as_secs_f64();
    *sys = Some(System {
        fixed: fixed.to_vec(),
        frames: frames.to_vec(),
        k: k.to_vec(),
        k_eff: k.to_vec(),
        dofs,
        coupling,
        solver,
        tied: Vec::new(),
        last: None,
        stats,
        low: LowRank::new(),
        changed: Vec::new(),
        y_cache: None,
        hint,
    });
    Ok(())
}

/// The iterative branch of [`solve_linear`] (one numbering, tied rows
/// reduced to their diagonal; [`System`]).
#[allow(
    clippy::too_many_arguments,
    reason = "one solve of the stepping loop: its state and inputs"
)]
fn solve_iterative(
    sys: &mut Option<System>,
    p: &Problem,
    k: &[f64],
    fixed: &[bool],
    frames: &[Option<Frame>],
    base: &[bool],
    b: &[f64],
    x: &mut [f64],
    timing: &mut [f64; 3],
) -> Result<(), SolveError> {
    let clock = std::time::Instant::now;
    let els = &p.network.elements;
    let unchanged = sys
        .as_ref()
        .is_some_and(|s| s.fixed == fixed && s.frames == frames && s.k == k);
    if !unchanged {
        let t0 = clock();
        let dofs = Dofs::new(base);
        let (lower, coupling) = assemble_framed(&with_k(els, k), &dofs, frames);
        let mut tied = vec![false; dofs.n_free];
        for (d, eq) in dofs.eq.iter().enumerate() {
            if let Some(q) = eq {
                tied[*q] = fixed[d];
            }
        }
        // Tied rows and columns keep their diagonal entry only; the entries
        // coupling a free row to a tied dof go to the right-hand side.
        let eq_dof: Vec<usize> = (0..dofs.eq.len())
            .filter(|&d| dofs.eq[d].is_some())
            .collect();
        let mut all = coupling;
        let mut reduced: Triplets = Vec::with_capacity(lower.len());
        for (r, c, v) in lower {
            if r == c || !(tied[r] || tied[c]) {
                reduced.push((r, c, v));
            } else if tied[c] && !tied[r] {
                all.push((r, eq_dof[c], v));
            } else if tied[r] && !tied[c] {
                all.push((c, eq_dof[r], v));
            }
        }
        timing[0] += t0.elapsed().as_secs_f64();
        let t0 = clock();
        let (solver, stats, last) = match sys.take() {
            Some(System {
                solver: Some(mut sv),
                stats,
                last,
                ..
            }) => {
                sv.refactor(&reduced)?;
                (Some(sv), stats, last)
            }
            _ if dofs.n_free > 0 => (
                Some(LinearSolver::new(dofs.n_free, &reduced, &p.solver, || {
                    framed_modes(&dofs, frames, &p.network.nodes)
                })?),
                SolveStats::default(),
                None,
            ),
            _ => (None, SolveStats::default(), None),
        };
        timing[1] += t0.elapsed().as_secs_f64();
        *sys = Some(System {
            fixed: fixed.to_vec(),
            frames: frames.to_vec(),
            k: k.to_vec(),
            k_eff: k.to_vec(),
            dofs,
            coupling: all,
            solver,
            tied,
            last,
            stats,
            low: LowRank::new(),
            changed: Vec::new(),
            y_cache: None,
            hint: Vec::new(),
        });
    }
    let Some(s) = sys.as_mut() else {
        return Ok(());
    };
    let Some(sv) = s.solver.as_mut() else {
        return Ok(());
    };
    let mut rhs = vec![0.0; s.dofs.n_free];
    for (d, eq) in s.dofs.eq.iter().enumerate() {
        if let Some(q) = eq {
            if !s.tied[*q] {
                rhs[*q] = -b[d];
            }
        }
    }
    for &(q, d, v) in &s.coupling {
        if !s.tied[q] {
            rhs[q] -= v * x[d];
        }
    }
    let t0 = clock();
    let xf = sv.solve(&rhs, s.last.as_deref())?;
    timing[2] += t0.elapsed().as_secs_f64();
    for (d, eq) in s.dofs.eq.iter().enumerate() {
        if let Some(q) = eq {
            if !s.tied[*q] {
                x[d] = xf[*q];
            }
        }
    }
    s.last = Some(xf);
    Ok(())
}

/// The rigid-body modes of the free dofs, in the nodes' frames.
fn framed_modes(
    dofs: &Dofs,
    frames: &[Option<Frame>],
    nodes: &[[f64; 3]],
) -> crate::solver::amg::NearNull {
    let mut m = rigid_body_modes(&dofs.eq, dofs.n_free, nodes);
    m.rotate(&dofs.eq, frames);
    m
}

/// A node tied to a head: its displacement is `anchor` plus the head's —
/// all three components (no slip), or only the component along the head's
/// normal `normal` (frictionless: it slides along the head).
#[derive(Clone, Copy, PartialEq)]
struct Tie {
    head: usize,
    anchor: [f64; 3],
    normal: Option<[f64; 3]>,
}

impl Tie {
    /// The frame of a frictionless tie: rows n, e_y, n × e_y (n lies in the
    /// x–z plane, so the three are orthonormal); local dof 0 is the tied one.
    fn frame(&self) -> Option<Frame> {
        self.normal
            .map(|n| [n, [0.0, 1.0, 0.0], [-n[2], 0.0, n[0]]])
    }
}

/// Largest number of active-set passes in one step before giving up.
const MAX_CONTACT_PASSES: usize = 100;

/// A run long enough to show a progress bar (on a terminal): more than
/// 1e7 element-steps of the stepping paths.
fn long_run(p: &Problem) -> bool {
    p.steps as f64 * p.network.elements.len() as f64 > 1e7
}

/// Element tensions at the trial displacement `u_new`: the hereditary force
/// κ [E∞ ε + Σ h_m] with the histories peeked (not advanced), or the secant k ε.
fn element_forces(
    p: &Problem,
    kappa: &[f64],
    hist: &[History],
    decay: &crate::solver::viscoelastic::Decay,
    k_now: &[f64],
    u_new: &[f64],
) -> Vec<f64> {
    let els = &p.network.elements;
    match p.formulation {
        Formulation::Hereditary => {
            let relaxation = &p.relaxation;
            map_indexed(els.len(), |k| {
                let eps = els[k].elongation(u_new);
                kappa[k] * hist[k].peek(relaxation, decay, eps)
            })
        }
        Formulation::Secant => map_indexed(els.len().min(k_now.len()), |e| {
            k_now[e] * els[e].elongation(u_new)
        }),
    }
}

/// The prescribed dofs of a step and their values: the extra fixed dofs at
/// zero and every tied node at its anchor plus its head's displacement; for
/// the hereditary formulation as increments over the previous state `u`.
fn prescribed(
    p: &Problem,
    ties: &[Option<Tie>],
    head_u: &[[f64; 3]; 2],
    u: &[f64],
) -> (Vec<bool>, Vec<f64>) {
    let n = u.len();
    let mut fixed = vec![false; n];
    let mut x = vec![0.0; n];
    for &d in &p.extra_fixed {
        fixed[d] = true;
    }
    let mut tied = vec![false; n];
    for (i, tie) in ties.iter().enumerate() {
        if let Some(tie) = tie {
            // Frictionless: the normal (local dof 0) only; x stays global here.
            let held = if tie.normal.is_some() { 1 } else { 3 };
            for a in 0..3 {
                fixed[3 * i + a] |= a < held;
                tied[3 * i + a] = true;
                x[3 * i + a] = tie.anchor[a] + head_u[tie.head][a];
            }
        }
    }
    if p.formulation == Formulation::Hereditary {
        // Increments: prescribed minus previous.
        for d in 0..n {
            if fixed[d] || tied[d] {
                x[d] -= u[d];
            }
        }
    }
    (fixed, x)
}

/// One active-set pass of the unilateral heads (module doc): a tied particle
/// the head would pull (P·n > 1e-9 of the largest contact force, or of
/// `force_floor` when every contact force is smaller: the round-off of a
/// state in which the contacts carry nothing, e.g. frictionless heads that
/// let the specimen move rigidly, is no pull) leaves — frictionless heads:
/// only the most pulled one per pass; a
/// free candidate whose gap has closed (g < −`gap_tol`) is tied at its
/// projection onto the head. Returns how many particles entered and left.
#[allow(
    clippy::too_many_arguments,
    reason = "one active-set pass: the candidates, the ties and the state it reads"
)]
fn update_ties(
    cands: &[&[Candidate]; 2],
    slip: HeadContact,
    ties: &mut [Option<Tie>],
    r: &[f64],
    u_new: &[f64],
    head_u: &[[f64; 3]; 2],
    gap_tol: f64,
    force_floor: f64,
) -> [usize; 2] {
    let [mut entered, mut left] = [0, 0];
    // Leave: the head would pull the particle (P·n > 0).
    let pull = |c: &Candidate| -> f64 {
        let i = 3 * c.node as usize;
        (0..3).map(|a| r[i + a] * c.normal[a]).sum()
    };
    let scale = cands
        .iter()
        .flat_map(|c| c.iter())
        .filter(|c| ties[c.node as usize].is_some())
        .fold(force_floor, |m, c| m.max(pull(c).abs()));
    // Frictionless: only the most pulled particle leaves per pass (releasing
    // every pulled one at once can strip the heads to a mechanism; the
    // others are pulled no more once it has gone, or leave in later passes).
    let worst = (slip == HeadContact::Frictionless)
        .then(|| {
            cands
                .iter()
                .flat_map(|c| c.iter())
                .filter(|c| ties[c.node as usize].is_some() && pull(c) > 1e-9 * scale)
                .max_by(|a, b| pull(a).total_cmp(&pull(b)))
                .map(|c| c.node)
        })
        .flatten();
    let leaves = |c: &Candidate| match slip {
        HeadContact::NoSlip => pull(c) > 1e-9 * scale,
        HeadContact::Frictionless => worst == Some(c.node),
    };
    for (head, cs) in cands.iter().enumerate() {
        for c in cs.iter() {
            let i = c.node as usize;
            match ties[i] {
                Some(_) if leaves(c) => {
                    ties[i] = None;
                    left += 1;
                }
                Some(_) => {}
                None => {
                    // Enter: the gap has closed.
                    let g = c.gap
                        - (0..3)
                            .map(|a| c.normal[a] * (u_new[3 * i + a] - head_u[head][a]))
                            .sum::<f64>();
                    if g < -gap_tol {
                        let mut anchor = [0.0; 3];
                        for a in 0..3 {
                            anchor[a] = u_new[3 * i + a] + g * c.normal[a] - head_u[head][a];
                        }
                        ties[i] = Some(Tie {
                            head,
                            anchor,
                            normal: (slip == HeadContact::Frictionless).then_some(c.normal),
                        });
                        entered += 1;
                    }
                }
            }
        }
    }
    [entered, left]
}

/// The state of the stepping loop that every solve of a step shares: the
/// system, the tie set and the constants of the run.
struct Stepper<'p, 'a> {
    p: &'p Problem<'a>,
    /// With stone contacts: the network the linear solves see, `p`'s with
    /// the candidate contacts appended to its elements (stiffness 0 while
    /// inactive).
    net: Option<Network>,
    /// Candidate stone-on-stone contacts ([`crate::failure::stone`]) and
    /// which are active.
    stones: Vec<Stone>,
    active: Vec<bool>,
    sys: Option<System>,
    /// Statistics of the systems a stone search replaced.
    replaced: SolveStats,
    /// The state of the last stone search (all zeros: the candidates' own).
    stone_ref: Vec<f64>,
    ties: Vec<Option<Tie>>,
    cands: [&'p [Candidate]; 2],
    slip: HeadContact,
    gap_tol: f64,
    du: f64,
    kappa: Vec<f64>,
    decay: crate::solver::viscoelastic::Decay,
    timing: [f64; 3],
    /// Measure the snaps of the heads' ties ([`Stepper::take_snaps`]): set
    /// where the energy balance is formed.
    snaps_on: bool,
    /// Since the last [`Stepper::take_snaps`]: the energy the ties that
    /// left released, J, and the head work the curve's trapezoids miss by
    /// them, J.
    snaps: [f64; 2],
}

impl Stepper<'_, '_> {
    /// The energy released by the ties that left the heads in the solves
    /// since the last call, and the work the curve's trapezoids miss by
    /// them (both J; zeros unless `snaps_on`). A tie leaves when the head
    /// pulls its particle, found at a solve's end: past the instant the
    /// pull crossed zero, so the particle snaps off with the pull P it has
    /// reached, releasing the energy between the state still tied and the
    /// state it settles in at the same head displacement (½ P² C, C the
    /// compliance it sees: small for a particle held by its bonds, large
    /// for a cluster whose bonds have broken). Like an event's, that energy
    /// is dissipated (Trace::release), and the curve, which keeps the
    /// settled state, misses ½ (F_tied − F_settled) Δh of the head's work
    /// (Trace::late_work).
    fn take_snaps(&mut self) -> [f64; 2] {
        std::mem::take(&mut self.snaps)
    }

    /// The elements likely to change next ([`System::hint`]).
    fn hint(&mut self, elements: Vec<usize>) {
        if let Some(s) = self.sys.as_mut() {
            s.hint = elements;
        }
    }

    /// Columns the current system solves in one block ([`low_rank_window`]).
    fn column_block(&self) -> usize {
        self.sys
            .as_ref()
            .map_or(COLUMN_BLOCK, |s| low_rank_window(s.dofs.n_free).1)
    }

    /// Step length α ∈ (0, 1) from the iterate `uc` (element tensions `fc`)
    /// towards a solve's state `un` (`fnew`) at which the energy of the
    /// elements and of every candidate contact, ½ k_s min(g, 0)², is least
    /// along the segment: the root of its slope
    /// φ'(α) = Σ_e f_e(α) Δε_e + Σ_c k_s min(g_c(α), 0) Δg_c
    /// (f and g affine in α; φ' continuous and non-decreasing: the energy is
    /// convex and C¹), by bisection to round-off: the upper end of the last
    /// bracket (φ' ≥ 0 there), with each candidate's [g_c(α), Δg_c] there.
    /// `None` (take the whole step) when it does not overshoot (φ'(1) ≤ 0),
    /// or is no descent (φ'(0) ≥ 0: the iterate at its minimum along it, up
    /// to the set's tolerance).
    fn step_length(
        &self,
        uc: &[f64],
        fc: &[f64],
        un: &[f64],
        fnew: &[f64],
    ) -> Option<(f64, Vec<[f64; 2]>)> {
        let (mut slope0, mut curvature) = (0.0, 0.0);
        for (k, e) in self.p.network.elements.iter().enumerate() {
            let de = e.elongation(un) - e.elongation(uc);
            slope0 += fc[k] * de;
            curvature += (fnew[k] - fc[k]) * de;
        }
        let lines: Vec<[f64; 3]> = self
            .stones
            .iter()
            .map(|c| {
                let g = c.gap_at(uc);
                [c.k, g, c.gap_at(un) - g]
            })
            .collect();
        let slope = |a: f64| {
            slope0
                + a * curvature
                + lines
                    .iter()
                    .map(|&[k, g, dg]| k * (g + a * dg).min(0.0) * dg)
                    .sum::<f64>()
        };
        if slope(0.0) >= 0.0 || slope(1.0) <= 0.0 {
            return None;
        }
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if slope(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some((
            hi,
            lines.iter().map(|&[_, g, dg]| [g + hi * dg, dg]).collect(),
        ))
    }

    /// Elastic energy of a state, J: the elements' Σ f²/(2 k s) ([`stored`],
    /// tensions `f`, stiffness `k_now`, factors `s`) plus Σ ½ k_s g² of the
    /// engaged stone contacts at the displacements `u` (g < 0 closed;
    /// small-strain gap [`Stone::gap_at`]; 0 without contacts).
    fn stored_energy(&self, f: &[f64], k_now: &[f64], s: &[f64], u: &[f64]) -> f64 {
        stored(f, k_now, s)
            + self
                .stones
                .iter()
                .zip(&self.active)
                .filter(|(_, on)| **on)
                .map(|(c, _)| {
                    let g = c.gap_at(u);
                    0.5 * c.k * g * g
                })
                .sum::<f64>()
    }
}

/// One solved state: displacements, element tensions, resisting forces.
struct State {
    u: Vec<f64>,
    f: Vec<f64>,
    r: Vec<f64>,
}

impl Stepper<'_, '_> {
    /// Stone contacts of the specimen (module doc of [`crate::failure::stone`]).
    fn set_stones(&mut self, stones: Vec<Stone>) {
        self.active = vec![false; stones.len()];
        self.stones = stones;
        self.net = (!self.stones.is_empty()).then(|| {
            let n = self.p.network;
            Network {
                nodes: n.nodes.clone(),
                radii: n.radii.clone(),
                elements: n.elements.clone(),
            }
        });
        if let Some(net) = &mut self.net {
            net.elements.extend(self.stones.iter().map(Stone::element));
        }
    }

    /// Keep the candidates complete: every pair outside them has a gap above
    /// the margin m at the state `stone_ref` of the last search, so while no
    /// node has moved m/2 from it none can have met. Beyond that, find every
    /// pair whose small-strain gap g₀ − s + n·(u_j − u_i) is at most m
    /// ([`crate::failure::stone::closable`], exact) and add those missing —
    /// active if closed (< 0). True when a closed pair
    /// was added (the state must be solved again); any addition sets the
    /// system up anew.
    fn refresh_stones(&mut self, fl: &Failure, u: &[f64]) -> bool {
        if !fl.config.stone_contact {
            return false;
        }
        let m = fl.config.contact_margin_mm * 1e-3;
        if 2.0 * crate::failure::stone::largest_move(u, &self.stone_ref) < m {
            return false;
        }
        let net = self.p.network;
        let near = crate::failure::stone::closable(
            &net.nodes,
            &net.radii,
            u,
            fl.films,
            m,
            fl.stone_modulus,
        );
        let (mut added, mut closed) = (false, false);
        for c in near {
            if self
                .stones
                .binary_search_by_key(&(c.i, c.j), |o| (o.i, o.j))
                .is_ok()
            {
                continue;
            }
            let g = c.gap_at(u);
            let at = self.stones.partition_point(|o| (o.i, o.j) < (c.i, c.j));
            self.stones.insert(at, c);
            self.active.insert(at, g < -self.gap_tol);
            added = true;
            closed |= g < -self.gap_tol;
        }
        self.stone_ref = u.to_vec();
        if added {
            let n = net.elements.len();
            let els = &mut self
                .net
                .get_or_insert_with(|| Network {
                    nodes: net.nodes.clone(),
                    radii: net.radii.clone(),
                    elements: net.elements.clone(),
                })
                .elements;
            els.truncate(n);
            els.extend(self.stones.iter().map(Stone::element));
            if let Some(old) = self.sys.take() {
                self.replaced.merge(&old.stats());
            }
        }
        closed
    }

    /// Equilibrium with the upper head at `un` (the heads' active set
    /// settled), element stiffnesses `k_now` scaled by the damage factors `s`
    /// (f = s f_ve), from the accepted state `u` with histories `hist`.
    fn solve(
        &mut self,
        un: f64,
        k_now: &[f64],
        s: &[f64],
        u: &[f64],
        hist: &[History],
        step: usize,
    ) -> Result<State, MarshallError> {
        let p = self.p;
        let els = &p.network.elements;
        let n_nodes = p.network.nodes.len();
        let damaged = |v: Vec<f64>| -> Vec<f64> {
            if s.is_empty() {
                v
            } else {
                v.iter().zip(s).map(|(a, b)| a * b).collect()
            }
        };
        let mut k_eff = damaged(k_now.to_vec());
        let head_u = [[0.0, 0.0, -un], [0.0; 3]];
        // History part of the element forces (Δε = 0) as a resisting force.
        let b = match p.formulation {
            Formulation::Hereditary => {
                let (relaxation, kappa, decay) = (&p.relaxation, &self.kappa, &self.decay);
                let g = map_indexed(els.len(), |k| {
                    kappa[k] * hist[k].peek(relaxation, decay, hist[k].eps)
                });
                resisting(els, &damaged(g), n_nodes)
            }
            Formulation::Secant => vec![0.0; 3 * n_nodes],
        };
        let n_bonds = k_eff.len();
        let mut passes = 0;
        // The energy and upper-head force of the last settled state whose
        // tie set changed in a snap (Stepper::take_snaps), and whether one
        // has begun in this solve.
        let mut snapped: Option<(f64, f64)> = None;
        let mut snapping = false;
        // With stone contacts: the current iterate (displacements, element
        // tensions) from the second pass on for the tie set as it is.
        let mut current: Option<(Vec<f64>, Vec<f64>)> = None;
        loop {
            // Active stone contacts: stiffness k_s and the force at the state
            // the solve starts from (hereditary: increments from `u`;
            // secant: totals, so the force at u = 0).
            let mut with_stones_b = Vec::new();
            if !self.stones.is_empty() {
                with_stones_b.clone_from(&b);
                let bs = &mut with_stones_b;
                k_eff.truncate(n_bonds);
                for (c, &on) in self.stones.iter().zip(&self.active) {
                    k_eff.push(if on { c.k } else { 0.0 });
                    if on {
                        let g = match p.formulation {
                            Formulation::Hereditary => c.gap_at(u),
                            Formulation::Secant => c.gap,
                        };
                        add_pair_force(bs, c, c.k * g);
                    }
                }
            }
            // Without stone contacts the history load as it is (no copy per pass).
            let bs: &[f64] = if self.stones.is_empty() {
                &b
            } else {
                &with_stones_b
            };
            let (fixed, mut x) = prescribed(p, &self.ties, &head_u, u);
            let frames: Vec<Option<Frame>> = match self.slip {
                HeadContact::NoSlip => Vec::new(),
                HeadContact::Frictionless => self
                    .ties
                    .iter()
                    .map(|t| t.and_then(|t| t.frame()))
                    .collect(),
            };
            let with_stones;
            let ps: &Problem = match &self.net {
                None => p,
                Some(net) => {
                    with_stones = Problem {
                        network: net,
                        heads: p.heads,
                        k_of_eb: p.k_of_eb,
                        relaxation: p.relaxation.clone(),
                        formulation: p.formulation,
                        rate: p.rate,
                        max_u: p.max_u,
                        steps: p.steps,
                        contact: p.contact,
                        extra_fixed: p.extra_fixed.clone(),
                        solver: p.solver,
                        failure: p.failure,
                    };
                    &with_stones
                }
            };
            solve_linear(
                &mut self.sys,
                ps,
                &k_eff,
                &fixed,
                &frames,
                bs,
                &mut x,
                &mut self.timing,
            )?;
            let u_new: Vec<f64> = match p.formulation {
                Formulation::Hereditary => u.iter().zip(&x).map(|(a, b)| a + b).collect(),
                Formulation::Secant => x,
            };
            let f = damaged(element_forces(
                p,
                &self.kappa,
                hist,
                &self.decay,
                k_now,
                &u_new,
            ));
            // The stone contacts first: with the tie set as it is, the
            // equilibrium minimises the convex energy of elements and
            // contacts (½ k_s min(g, 0)² each), found by a damped active-set
            // Newton — from the second pass on, the way from the current
            // iterate to this solve's state is cut where the energy along it
            // is least ([`Stepper::step_length`]) and the set is read there.
            // The energy falls at every damped pass (a whole step is taken
            // where it does not overshoot, or where round-off or the set's
            // tolerance make it no descent); a pass whose whole step keeps
            // its set is that equilibrium. (The rule
            // before kept a pair it had released in a solve released to the
            // solve's end: closed pairs were left unengaged, and their energy
            // appeared from no work at the next solve.)
            let contacts_on = p.failure.is_some_and(|fl| fl.config.stone_contact);
            let (u_new, f) = if contacts_on {
                // The gaps where the set is read: at a cut, the affine
                // g + α Δg the bisection used (not the gap of the
                // interpolated state, which round-off may put on the other
                // side of the kink of the pair that stopped it).
                let (at_u, at_f, gaps, full) = match current.take() {
                    None => (u_new, f, None, true),
                    Some((uc, fc)) => match self.step_length(&uc, &fc, &u_new, &f) {
                        None => (u_new, f, None, true),
                        Some((a, gaps)) => {
                            (lerp(&uc, &u_new, a), lerp(&fc, &f, a), Some(gaps), false)
                        }
                    },
                };
                // At a cut the set is read without the tolerance: the
                // minimum lies past the kink of the pair that stopped it, by
                // about φ'/(k_s Δg²), so that pair engages; one sitting on
                // its kink engages if it was closing.
                let mut changed = false;
                for (k, (c, on)) in self.stones.iter().zip(self.active.iter_mut()).enumerate() {
                    let flip = match &gaps {
                        None => {
                            let g = c.gap_at(&at_u);
                            (*on && g > self.gap_tol) || (!*on && g < -self.gap_tol)
                        }
                        Some(gs) => {
                            let [g, closing] = gs[k];
                            (*on && g > 0.0) || (!*on && (g < 0.0 || (g == 0.0 && closing < 0.0)))
                        }
                    };
                    if flip {
                        *on = !*on;
                        changed = true;
                    }
                }
                // Pairs outside the candidates that have met join them.
                if let Some(fl) = p.failure {
                    changed |= self.refresh_stones(fl, &at_u);
                }
                if !full || changed {
                    current = Some((at_u, at_f));
                    passes += 1;
                    if passes >= 4 * MAX_CONTACT_PASSES {
                        return Err(MarshallError::ContactCycling { step, passes });
                    }
                    continue;
                }
                (at_u, at_f)
            } else {
                (u_new, f)
            };
            let mut r = resisting(els, &f, n_nodes);
            for (c, _) in self.stones.iter().zip(&self.active).filter(|(_, on)| **on) {
                add_pair_force(&mut r, c, c.k * c.gap_at(&u_new));
            }
            if p.contact.is_none() {
                return Ok(State { u: u_new, f, r });
            }
            // Frictionless: a force-free state's round-off is no pull (no
            // slip keeps its relative-only threshold).
            let floor = match self.slip {
                HeadContact::NoSlip => 0.0,
                HeadContact::Frictionless => {
                    k_eff[..n_bonds].iter().fold(0.0_f64, |m, k| m.max(*k)) * self.du
                }
            };
            // The upper head's force with the ties this state was solved
            // with (read before they change), for a snap's missed work; the
            // energy only where a snap needs it (Stepper::take_snaps).
            let head_force = self.snaps_on.then(|| self.head_forces(&r).0);
            // The settled state after a pass of a snap closes that pass.
            if let (Some((e0, f0)), Some(f1)) = (snapped.take(), head_force) {
                let e1 = self.stored_energy(&f, k_now, s, &u_new);
                self.snaps[0] += e0 - e1;
                self.snaps[1] += 0.5 * (f0 - f1) * self.du;
            }
            let [entered, left] = update_ties(
                &self.cands,
                self.slip,
                &mut self.ties,
                &r,
                &u_new,
                &head_u,
                self.gap_tol,
                floor,
            );
            if entered + left == 0 {
                return Ok(State { u: u_new, f, r });
            }
            // A snap begins with a pass where ties leave, at this head
            // displacement; every pass after it is part of it (a particle
            // that snapped off may meet the head again elsewhere). Entries
            // in passes before it are no snap: the head has moved onto those
            // particles, which are put back on it, an O(Δh²) term of the
            // work; entries in the pass that begins it are counted with it
            // (their terms are O(Δh²) too).
            snapping |= left > 0;
            if snapping {
                snapped = head_force.map(|fh| (self.stored_energy(&f, k_now, s, &u_new), fh));
            }
            // A new tie set prescribes other dofs: the stones' passes start
            // again from its first solve.
            current = None;
            passes += 1;
            if passes >= 4 * MAX_CONTACT_PASSES {
                return Err(MarshallError::ContactCycling { step, passes });
            }
        }
    }

    /// Forces on the (upper, lower) head and their contact counts.
    fn head_forces(&self, r: &[f64]) -> (f64, f64, [usize; 2]) {
        let (mut ft, mut fb, mut count) = (0.0, 0.0, [0, 0]);
        for (i, tie) in self.ties.iter().enumerate() {
            if let Some(tie) = tie {
                count[tie.head] += 1;
                if tie.head == 0 {
                    ft -= r[3 * i + 2];
                } else {
                    fb += r[3 * i + 2];
                }
            }
        }
        (ft, fb, count)
    }
}

/// a + α (b − a), entry by entry.
fn lerp(a: &[f64], b: &[f64], alpha: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + alpha * (y - x)).collect()
}

/// Add the force `f` (tension > 0) of the pair `c` to the resisting vector `r`.
fn add_pair_force(r: &mut [f64], c: &Stone, f: f64) {
    for a in 0..3 {
        r[3 * c.i as usize + a] -= f * c.normal[a];
        r[3 * c.j as usize + a] += f * c.normal[a];
    }
}

/// The damage state of a run with failure (module doc of [`crate::failure`]).
struct Damage {
    bonds: Vec<Bond>,
    stage: Vec<u16>,
    s: Vec<f64>,
    /// Rate-independent elements on the small-strain path with a fixed set
    /// of driven nodes and no stone contacts: the events are found exactly
    /// (the step is cut).
    exact: bool,
    /// Rate-independent elements on the small-strain path (bands, strips or
    /// rigid heads, with or without stone contacts): [`accept`] keeps the
    /// energy trace, elements' and engaged contacts', with the ties' snaps
    /// ([`Stepper::take_snaps`]) in the released energy (the co-rotational
    /// path keeps its own).
    balance: bool,
    /// `failure.events: all_over`: an event advances every element over its strength.
    all_over: bool,
    /// The energy balance of time-dependent elements ([`Visco`]).
    visco: Option<Visco>,
    /// The state at the end of the step that holds the peak (as
    /// [`crate::marshall::summary::peak_of`] takes it), with the peak's curve point.
    peak_step: Option<(usize, crate::failure::Snapshot)>,
    trace: Trace,
}

/// The energy balance of time-dependent elements (hereditary, every Prony
/// arm of positive modulus, a fixed set of driven nodes, no stone contacts;
/// small strain, or co-rotational with ε = L − L0). The events are found at
/// a step's end, where the head's work ran along the trial path (the
/// factors s₀ before them; [`crate::failure::Trace::late_work`]), and the
/// step is solved again from its start with the new factors s₁. Per step
/// ([`Damage::visco_step`]): the dashpots' dissipation Σ s₁ κ D_ve of the
/// re-solved path, and the events' release Σ κ [s₀ (U₀ + W_trial) −
/// s₁ (U₀ + W₁)] — what the trial path would have stored and dissipated less
/// what the re-solved one does (W the element's exact work over the step,
/// [`History::step_work`]): as for rate-independent elements, the energy the
/// events take out at the step's end.
struct Visco {
    /// Step length, s.
    dt: f64,
    /// The factors s of the last accepted state.
    s_prev: Vec<f64>,
    /// The elongations of the step's trial state, before its events.
    trial: Option<Vec<f64>>,
}

/// A damage state to go back to: the step that ended a curve early leaves
/// no events.
struct Checkpoint {
    stage: Vec<u16>,
    s: Vec<f64>,
    events: usize,
}

/// Tolerance of the strength check: an element is over its strength when
/// f > (1 + 1e-9) f_i (round-off of a state at its strength is not).
const OVER: f64 = 1.0 + 1e-9;

/// The last step of a curve: `marshall.steps`, or with failure the last
/// whole step at or below `failure.max_displacement_mm` (the same step on).
fn last_step(p: &Problem, du: f64) -> usize {
    match p.failure {
        #[allow(
            clippy::cast_sign_loss,
            reason = "a positive ratio of validated lengths, far below 2^52"
        )]
        Some(fl) => p
            .steps
            .max((fl.config.max_displacement_mm * 1e-3 / du + 1e-9).floor() as usize),
        None => p.steps,
    }
}

impl Damage {
    /// No element damaged yet; `exact`: the events are cut exactly
    /// (rate-independent elements with a fixed set of driven nodes, no stone
    /// contacts); `balance`: [`accept`] keeps the energy trace.
    fn new(fl: &Failure, k_ref: &[f64], exact: bool, balance: bool) -> Result<Self, MarshallError> {
        let bonds = fl.bonds(k_ref)?;
        let mut trace = Trace::default();
        trace.broken.push(0);
        trace.damaged.push(0);
        trace.stones.push(0);
        if balance {
            trace.dissipated.push(0.0);
            trace.stored.push(0.0);
        }
        Ok(Self {
            stage: vec![0; bonds.len()],
            s: vec![1.0; bonds.len()],
            bonds,
            exact,
            balance,
            all_over: fl.config.events == crate::failure::Events::AllOver,
            visco: None,
            peak_step: None,
            trace,
        })
    }

    /// Bookkeeping at the end of step `n` of `last` (`points` curve points
    /// so far, `u` the accepted state): a snapshot for the damage series
    /// when one is due; true when the curve stops (past `steps`, the force
    /// `f_now` below `failure.stop_fraction` of the peak).
    #[allow(
        clippy::too_many_arguments,
        reason = "the step's position in the curve and its state"
    )]
    fn end_of_step(
        &mut self,
        fl: &Failure,
        n: usize,
        steps: usize,
        last: usize,
        peak: f64,
        f_top: &[f64],
        u: &[f64],
    ) -> bool {
        let points = f_top.len();
        let f_now = f_top.last().copied().unwrap_or(0.0);
        let stop = n >= steps && peak > 0.0 && f_now < fl.config.stop_fraction * peak;
        // The peak as the summary takes it (`summary::peak_of`: before the
        // first drop where the force rises again), so that the series' peak
        // frame is the summary's; its index only moves on, into this step.
        let (at, _, _) =
            crate::marshall::summary::peak_of(f_top, &self.trace.broken, fl.config.stop_fraction);
        if self.peak_step.as_ref().is_none_or(|(k, _)| at != *k) {
            // Overwritten in place at each step the peak moves into (one buffer, not one a step).
            let mut f = self.peak_step.take().unwrap_or_default().1;
            f.point = points - 1;
            f.displacement.clear();
            f.displacement
                .extend(u.chunks(3).map(|c| [c[0], c[1], c[2]]));
            f.omega.clear();
            f.omega.extend(self.s.iter().map(|s| 1.0 - s));
            self.peak_step = Some((at, f));
        }
        if stop || n == last || n % last.div_ceil(crate::failure::FRAMES) == 0 {
            self.snapshot(points - 1, u);
        }
        stop
    }

    /// A frame of the damage series: curve point `point`, state `u`.
    fn snapshot(&mut self, point: usize, u: &[f64]) {
        self.trace.frames.push(crate::failure::Snapshot {
            point,
            displacement: u.chunks(3).map(|c| [c[0], c[1], c[2]]).collect(),
            omega: self.omega(),
        });
    }

    /// The ties' snaps of an accepted step ([`Stepper::take_snaps`]): their
    /// energy released, their missed head work late (where the balance is
    /// formed).
    fn add_snaps(&mut self, [snap, missed]: [f64; 2]) {
        if self.balance {
            self.trace.release += snap;
            self.trace.late_work += missed;
        }
    }

    /// Balance the time-dependent elements' energy ([`Visco`]) from now on,
    /// steps of length `dt`.
    fn balance_viscous(&mut self, dt: f64) {
        self.trace.stored.push(0.0);
        self.trace.dissipated.push(0.0);
        self.trace.viscous.push(0.0);
        self.visco = Some(Visco {
            dt,
            s_prev: self.s.clone(),
            trial: None,
        });
    }

    /// A step's trial elongations, before its first event ([`Visco`]).
    fn visco_trial(&mut self, eps: impl FnOnce() -> Vec<f64>) {
        if let Some(v) = self.visco.as_mut().filter(|v| v.trial.is_none()) {
            v.trial = Some(eps());
        }
    }

    /// The energies of a step from the histories `hist` at its start to the
    /// elongations `eps` of its end ([`Visco`]), before the histories advance.
    fn visco_step(&mut self, p: &Problem, kappa: &[f64], hist: &[History], eps: &[f64]) {
        let Some(v) = self.visco.as_mut() else {
            return;
        };
        let rel = &p.relaxation;
        let (mut viscous, mut release) = (0.0, 0.0);
        let trial = v.trial.take();
        for (k, &eps) in eps.iter().enumerate() {
            let h = &hist[k];
            let s_new = self.s[k];
            viscous += s_new * kappa[k] * h.step_dissipation(rel, v.dt, eps);
            if let Some(trial) = &trial {
                // What the step's trial path (the factors before its
                // events) would have stored and dissipated, less what
                // the re-solved one does: s₀ (U₀ + W_trial) − s₁ (U₀ + W₁).
                let s_old = v.s_prev[k];
                release += kappa[k]
                    * ((s_old - s_new) * h.energy(rel) + s_old * h.step_work(rel, v.dt, trial[k])
                        - s_new * h.step_work(rel, v.dt, eps));
            }
        }
        v.s_prev.clone_from(&self.s);
        self.trace.release += release;
        let total = self.trace.viscous.last().copied().unwrap_or(0.0) + viscous;
        self.trace.viscous.push(total);
    }

    /// After the histories advanced: the stored energy Σ s κ U_ve of the
    /// accepted state and the released energy so far ([`Visco`]).
    fn visco_stored(&mut self, p: &Problem, kappa: &[f64], hist: &[History]) {
        if self.visco.is_some() {
            let u: f64 = hist
                .iter()
                .zip(kappa)
                .zip(&self.s)
                .map(|((h, k), s)| s * k * h.energy(&p.relaxation))
                .sum();
            self.trace.stored.push(u);
            self.trace.dissipated.push(self.trace.release);
        }
    }

    fn record(&mut self, stones: u32) {
        let (broken, damaged) = self.broken();
        self.trace.broken.push(broken);
        self.trace.damaged.push(damaged);
        self.trace.stones.push(stones);
    }

    /// The trace of the finished curve (`points` curve points, final state
    /// `u`; `ended`: why it ended early, if it did — then the series gets
    /// its closing snapshot here; `current`: the overlap at the end from the
    /// current positions, as the co-rotational path sees it, else from the
    /// small-strain gap).
    fn finish(
        mut self,
        fl: &Failure,
        p: &Problem,
        points: usize,
        u: &[f64],
        ended: Option<String>,
        current: bool,
    ) -> Trace {
        if ended.is_some()
            && self
                .trace
                .frames
                .last()
                .is_none_or(|f| f.point + 1 != points)
        {
            self.snapshot(points - 1, u);
        }
        self.trace.ended = ended;
        self.trace.overlap_at_end = if current {
            crate::failure::stone::largest_current_overlap(
                &p.network.nodes,
                &p.network.radii,
                u,
                fl.films,
            )
        } else {
            crate::failure::stone::largest_overlap(
                &p.network.nodes,
                &p.network.radii,
                u,
                fl.films,
                fl.stone_modulus,
            )
        };
        // The peak's step joins the series (in curve order) when no frame has it.
        if let Some((_, f)) = self.peak_step.take() {
            let at = self.trace.frames.partition_point(|g| g.point < f.point);
            if self.trace.frames.get(at).is_none_or(|g| g.point != f.point) {
                self.trace.frames.insert(at, f);
            }
            self.trace.peak_frame = Some(at);
        }
        self.trace.omega = self.omega();
        self.trace.stage = self.stage;
        self.trace
    }

    /// The most critical element over its strength (largest f/f_i > OVER;
    /// of equal ones the first).
    fn critical(&self, f: &[f64]) -> Option<usize> {
        first_over(&self.ranked(f, 1))
    }

    /// The `k` elements in tension nearest their strength, (f/f_i, element),
    /// nearest first (of equal ones the first): the likeliest next events.
    fn ranked(&self, f: &[f64], k: usize) -> Vec<(f64, usize)> {
        top_ratios(f.len().min(self.bonds.len()), k, |e| {
            (f[e] > 0.0).then(|| f[e] / self.bonds[e].strength(self.stage[e]))
        })
    }

    /// Every element over its strength other than `but`, most critical first.
    fn over(&self, f: &[f64], but: usize) -> Vec<usize> {
        let mut v: Vec<(f64, usize)> = f
            .iter()
            .zip(&self.bonds)
            .enumerate()
            .filter(|&(e, (&fe, _))| e != but && fe > 0.0)
            .map(|(e, (&fe, b))| (fe / b.strength(self.stage[e]), e))
            .filter(|&(r, _)| r > OVER)
            .collect();
        v.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        v.into_iter().map(|(_, e)| e).collect()
    }

    /// An event at curve point `point`, head displacement `head_u`, element
    /// forces `f`: the critical element `e` one tooth on and, with
    /// `all_over`, every other element over its strength too.
    fn event(&mut self, e: usize, point: usize, head_u: f64, f: &[f64]) {
        self.damage(e, point, head_u, f[e]);
        if self.all_over {
            for o in self.over(f, e) {
                self.damage(o, point, head_u, f[o]);
            }
        }
    }

    /// The damage state, to go back to ([`Damage::rollback`]).
    fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            stage: self.stage.clone(),
            s: self.s.clone(),
            events: self.trace.events.len(),
        }
    }

    /// Back to a checkpoint: the events since are undone.
    fn rollback(&mut self, c: Checkpoint) {
        self.stage = c.stage;
        self.s = c.s;
        self.trace.events.truncate(c.events);
    }

    /// ω = 1 − s of each element.
    fn omega(&self) -> Vec<f64> {
        self.s.iter().map(|s| 1.0 - s).collect()
    }

    /// Advance element `e` one tooth (an event).
    fn damage(&mut self, e: usize, point: usize, head_u: f64, force: f64) {
        self.stage[e] += 1;
        self.s[e] = self.bonds[e].teeth.factor(self.stage[e]);
        self.trace.events.push(Event {
            point: point as u32,
            element: e as u32,
            tooth: self.stage[e],
            head_u,
            force,
        });
    }

    fn broken(&self) -> (u32, u32) {
        let mut broken = 0;
        let mut damaged = 0;
        for (e, &st) in self.stage.iter().enumerate() {
            damaged += u32::from(st > 0);
            broken += u32::from(st >= self.bonds[e].teeth.n);
        }
        (broken, damaged)
    }
}

/// The resisting forces of a solved state: its own, or those of its
/// element forces when the solve left them out.
fn resisting_of<'s>(p: &Problem, state: &'s State) -> std::borrow::Cow<'s, [f64]> {
    if state.r.is_empty() {
        std::borrow::Cow::Owned(resisting(
            &p.network.elements,
            &state.f,
            p.network.nodes.len(),
        ))
    } else {
        std::borrow::Cow::Borrowed(&state.r)
    }
}

/// Elements whose stiffness does not change with time (every relaxation
/// term of zero modulus): the only ones whose energy balance is formed.
fn rate_independent(p: &Problem) -> bool {
    p.relaxation.terms.iter().all(|&(e, _)| e == 0.0)
}

/// Is the energy balance of time-dependent elements ([`Visco`]) formed?
/// Hereditary elements of positive Prony arms (not rate-independent ones,
/// which have their own), without stone contacts; the small-strain path
/// also needs a fixed set of driven nodes (bands).
fn viscous_balance(p: &Problem) -> bool {
    !rate_independent(p)
        && p.formulation == Formulation::Hereditary
        && p.relaxation.has_branch_energies()
        && p.failure.is_some_and(|fl| !fl.config.stone_contact)
}

/// Each element's small-strain elongation at the displacements `u`.
fn elongations(p: &Problem, u: &[f64]) -> Vec<f64> {
    p.network.elements.iter().map(|e| e.elongation(u)).collect()
}

/// Each element's co-rotational stretch L − L0 at the displacements `u`.
fn stretches(p: &Problem, u: &[f64]) -> Vec<f64> {
    p.network
        .elements
        .iter()
        .map(|e| crate::solver::corotational::geometry(&p.network.nodes, u, e).1 - e.length)
        .collect()
}

/// Elastic energy Σ f²/(2 k s) of a rate-independent state, J.
fn stored(f: &[f64], k_now: &[f64], s: &[f64]) -> f64 {
    f.iter()
        .zip(k_now)
        .zip(s)
        .map(|((f, k), s)| 0.5 * f * f / (k * s))
        .sum()
}

/// The general path: per step, the incremental (hereditary) or total
/// (secant) equilibrium with the nodes tied to the heads prescribed; with
/// rigid heads the tie set follows the unilateral contact (module doc).
///
/// With failure ([`Problem::failure`]): after each solve the most critical
/// element over its current strength advances one tooth (`failure.events:
/// all_over`: every element over its strength, each its own event record)
/// and the state is solved again at the same head displacement, until
/// none is over (the force drops at a fixed displacement, as under a
/// displacement-controlled press). Rate-independent elements (no Prony
/// term): the step is first cut where the critical element reaches its
/// strength exactly (λ = (f_i − f₀)/(f − f₀), the response being linear
/// between events: a sequentially linear analysis); time-dependent ones: the
/// events are found at the step's end, so the peak converges with the step
/// (docs/model.md). The curve goes on to `failure.max_displacement_mm` or
/// until, past the peak, the force falls below `failure.stop_fraction` of it.
///
/// # Errors
///
/// `MarshallError` when the heads find no nodes or cannot seat, the contact set does not settle, a solve fails, or the curve is not finite.
pub fn run_stepping(p: &Problem) -> Result<Curve, MarshallError> {
    let els = &p.network.elements;
    let n_nodes = p.network.nodes.len();
    let dt = p.max_u / p.rate / p.steps as f64;
    let du = p.rate * dt;
    let (e_ref, k_ref) = reference(p)?;
    let kappa: Vec<f64> = k_ref.iter().map(|k| k / e_ref).collect();
    let decay = p.relaxation.decay(dt);
    let k_incr: Vec<f64> = kappa
        .iter()
        .map(|k| k * p.relaxation.incremental(dt))
        .collect();
    // Candidates per head (rigid heads) and the initial ties.
    let cands: [&[Candidate]; 2] = match p.contact {
        Some(c) => [&c.top, &c.bottom],
        None => [&[], &[]],
    };
    let initial = match p.contact {
        Some(c) => c.seated(),
        None => p.heads.clone(),
    };
    let slip = p.contact.map_or(HeadContact::NoSlip, |c| c.contact);
    debug_assert!(
        slip == HeadContact::NoSlip
            || p.extra_fixed.iter().all(|&d| {
                d % 3 == 1
                    || !cands
                        .iter()
                        .any(|cs| cs.iter().any(|c| c.node as usize == d / 3))
            }),
        "a frictionless head's candidate may have only y held (Problem::extra_fixed)"
    );
    let mut ties: Vec<Option<Tie>> = vec![None; n_nodes];
    for (head, ids) in [&initial.top, &initial.bottom].into_iter().enumerate() {
        for &i in ids {
            let normal = match slip {
                HeadContact::NoSlip => None,
                HeadContact::Frictionless => {
                    cands[head].iter().find(|c| c.node == i).map(|c| c.normal)
                }
            };
            ties[i as usize] = Some(Tie {
                head,
                anchor: [0.0; 3],
                normal,
            });
        }
    }
    let mut curve = Curve::start(n_nodes, [initial.top.len(), initial.bottom.len()]);
    let mut u = vec![0.0; 3 * n_nodes];
    let mut hist: Vec<History> = (0..els.len())
        .map(|_| History::new(p.relaxation.terms.len()))
        .collect();
    // Stone-on-stone contacts: candidates appended to the solves' elements.
    let stones: Vec<Stone> = match p.failure {
        Some(fl) if fl.config.stone_contact => crate::failure::stone::candidates(
            &p.network.nodes,
            &p.network.radii,
            fl.films,
            fl.config.contact_margin_mm * 1e-3,
            fl.stone_modulus,
        ),
        _ => Vec::new(),
    };
    let mut damage = match p.failure {
        None => None,
        Some(fl) => {
            // Exact events: rate-independent elements and a fixed set of
            // driven nodes (with rigid heads the contact set may change
            // within a cut step, so the events are found at the steps' ends).
            let fixed = p.contact.is_none() && !fl.config.stone_contact;
            let exact = fixed && rate_independent(p);
            // The energy balance with stone contacts too: their energy is
            // a function of the state (½ k_s g²). Not when a candidate starts
            // closed (a pair nearer than its films): it engages in the first
            // solve with energy no work gave (the state u = 0 is then no
            // equilibrium). With rigid heads too: the ties' snaps are
            // dissipated (Stepper::take_snaps).
            let balance = rate_independent(p) && stones.iter().all(|c| c.gap >= 0.0);
            let mut dm = Damage::new(fl, &k_ref, exact, balance)?;
            if fixed && viscous_balance(p) {
                dm.balance_viscous(dt);
            }
            Some(dm)
        }
    };
    let last = last_step(p, du);
    let mut st = Stepper {
        p,
        net: None,
        active: Vec::new(),
        stones: Vec::new(),
        sys: None,
        replaced: SolveStats::default(),
        stone_ref: vec![0.0; 3 * n_nodes],
        ties,
        cands,
        slip,
        gap_tol: 1e-9 * du,
        du,
        kappa,
        decay,
        timing: [0.0; 3],
        snaps_on: damage.as_ref().is_some_and(|d| d.balance),
        snaps: [0.0; 2],
    };
    st.set_stones(stones);
    let bar = long_run(p).then(|| crate::progress::bar(last as u64, "load steps"));
    let mut peak = 0.0_f64;
    // Past marshall.max_displacement_mm with failure, a step whose contact
    // set cannot settle (the specimen has come apart: particles without
    // bonds, held by normal contacts only) ends the curve at the last
    // accepted state instead of failing the run.
    let mut ended: Option<String> = None;
    // The damage state at the start of a step past marshall.steps (events
    // at the steps' ends): a step that ends the curve leaves no events.
    let mut before: Option<Checkpoint> = None;
    macro_rules! solve_or_end {
        ($e:expr, $n:expr, $end:lifetime) => {
            match $e {
                Ok(state) => state,
                Err(MarshallError::ContactCycling { step, passes })
                    if $n > p.steps && p.failure.is_some() =>
                {
                    ended = Some(format!(
                        "the contact set did not settle in step {step} after {passes} passes (the specimen has come apart)"
                    ));
                    break $end;
                }
                Err(e) => return Err(e),
            }
        };
    }
    'steps: for n in 1..=last {
        if let Some(b) = &bar {
            b.inc(1);
        }
        before = damage
            .as_ref()
            .filter(|d| n > p.steps && !d.exact)
            .map(Damage::checkpoint);
        let t = n as f64 * dt;
        let un = n as f64 * du;
        let k_now: Vec<f64> = match p.formulation {
            Formulation::Hereditary => k_incr.clone(),
            Formulation::Secant => {
                let eb = p.relaxation.at(t);
                (0..els.len())
                    .map(|e| (p.k_of_eb)(e, eb))
                    .collect::<Result<_, _>>()?
            }
        };
        // The head displacement of the accepted state `u`.
        let mut h0 = (n - 1) as f64 * du;
        // Time at head displacement h within the step (constant rate).
        let time_at = |h: f64| t - dt + (h - (n - 1) as f64 * du) / du * dt;
        let no_damage: Vec<f64> = Vec::new();
        loop {
            let s = damage.as_ref().map_or(&no_damage, |d| &d.s);
            let trial = solve_or_end!(st.solve(un, &k_now, s, &u, &hist, n), n, 'steps);
            // The ties' snaps as the head moved (those of the events' solves
            // at a fixed head are in the events' released energy), counted
            // when the step is accepted (a step that ends the curve leaves
            // none).
            let snaps = st.take_snaps();
            let Some(dm) = damage.as_mut() else {
                u = accept(p, &mut hist, &st, trial, &mut curve, t, un, &k_now, None);
                break;
            };
            let Some(crit) = dm.critical(&trial.f) else {
                dm.add_snaps(snaps);
                u = accept(
                    p,
                    &mut hist,
                    &st,
                    trial,
                    &mut curve,
                    t,
                    un,
                    &k_now,
                    Some(dm),
                );
                break;
            };
            let mut h = un;
            let mut state = trial;
            let mut e_star = crit;
            if dm.exact {
                // Cut the step where the first element reaches its strength.
                let f0 = damaged_forces(p, &st, &hist, &k_now, &dm.s, &u);
                let mut lam = 1.0_f64;
                for (e, (&fe, &fs)) in state.f.iter().zip(&f0).enumerate() {
                    let str = dm.bonds[e].strength(dm.stage[e]);
                    if fe > OVER * str && fe > fs {
                        let l = ((str - fs) / (fe - fs)).clamp(0.0, 1.0);
                        if l < lam {
                            lam = l;
                            e_star = e;
                        }
                    }
                }
                h = h0 + lam * (un - h0);
                state = if lam > 1e-12 {
                    solve_or_end!(st.solve(h, &k_now, &dm.s, &u, &hist, n), n, 'steps)
                } else {
                    let r = resisting(els, &f0, n_nodes);
                    State {
                        u: u.clone(),
                        f: f0,
                        r,
                    }
                };
                let th = time_at(h);
                if lam > 1e-12 {
                    u = accept(
                        p,
                        &mut hist,
                        &st,
                        state,
                        &mut curve,
                        th,
                        h,
                        &k_now,
                        Some(dm),
                    );
                    state = State {
                        f: damaged_forces(p, &st, &hist, &k_now, &dm.s, &u),
                        r: Vec::new(),
                        u: u.clone(),
                    };
                }
                h0 = h;
            }
            // Events at the fixed head displacement h: the most critical
            // element (all_over: with every other one over its strength),
            // re-solved, until none is over its strength.
            let mut energy = dm
                .balance
                .then(|| st.stored_energy(&state.f, &k_now, &dm.s, &state.u));
            // Found at the step's end: the force before the events, for
            // the late work (Trace::late_work).
            let f_before = (!dm.exact).then(|| st.head_forces(&resisting_of(p, &state)).0);
            let mut dissipated = 0.0;
            let mut next = Some(e_star);
            let mut top = dm.ranked(&state.f, st.column_block() + 1);
            while let Some(e) = next {
                st.hint(top.iter().map(|t| t.1).collect());
                dm.visco_trial(|| elongations(p, &state.u));
                dm.event(e, curve.u.len(), h, &state.f);
                state = solve_or_end!(st.solve(h, &k_now, &dm.s, &u, &hist, n), n, 'steps);
                // A snap at the fixed head is in this event's released energy.
                st.take_snaps();
                if let Some(before) = energy {
                    let after = st.stored_energy(&state.f, &k_now, &dm.s, &state.u);
                    dissipated += before - after;
                    energy = Some(after);
                }
                top = dm.ranked(&state.f, st.column_block() + 1);
                next = first_over(&top);
            }
            dm.trace.release += dissipated;
            dm.add_snaps(snaps);
            let th = if dm.exact { time_at(h) } else { t };
            u = accept(
                p,
                &mut hist,
                &st,
                state,
                &mut curve,
                th,
                h,
                &k_now,
                Some(dm),
            );
            if let Some(fb) = f_before {
                dm.trace.late_work += 0.5 * (fb - curve.f_top.last().copied().unwrap_or(0.0)) * du;
            }
            if !dm.exact || h >= un {
                break;
            }
        }
        peak = peak.max(curve.f_top.iter().fold(0.0_f64, |m, f| m.max(*f)));
        if let (Some(fl), Some(dm)) = (p.failure, damage.as_mut()) {
            if fl.config.stone_contact {
                // Overlap of any candidate, engaged or left released.
                for c in &st.stones {
                    dm.trace.max_overlap = dm.trace.max_overlap.max(-c.gap_at(&u));
                }
            }
            if dm.end_of_step(fl, n, p.steps, last, peak, &curve.f_top, &u) {
                break;
            }
        }
    }
    if ended.is_some() {
        if let (Some(dm), Some(c)) = (damage.as_mut(), before.take()) {
            dm.rollback(c);
        }
    }
    for (i, tie) in st.ties.iter().enumerate() {
        if let Some(tie) = tie {
            curve.head_nodes[tie.head].push(i as u32);
        }
    }
    curve.solver = st.replaced.clone();
    if let Some(s) = &st.sys {
        curve.solver.merge(&s.stats());
    }
    curve.timing = st.timing;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if let (Some(dm), Some(fl)) = (damage, p.failure) {
        curve.failure = Some(dm.finish(fl, p, curve.u.len(), &u, ended, false));
    }
    curve.set_displacement(&u);
    Ok(curve)
}

/// Element tensions of the accepted state `u` with the damage factors `s`.
fn damaged_forces(
    p: &Problem,
    st: &Stepper,
    hist: &[History],
    k_now: &[f64],
    s: &[f64],
    u: &[f64],
) -> Vec<f64> {
    // The histories were advanced to `u`: peek at Δε = 0 is the force there.
    element_forces(p, &st.kappa, hist, &st.decay, k_now, u)
        .iter()
        .zip(s)
        .map(|(f, s)| f * s)
        .collect()
}

/// Accept a solved state: advance the histories, push the curve point (and
/// the failure trace), return the new accepted displacements.
#[allow(
    clippy::too_many_arguments,
    reason = "the state, where it goes and the point's coordinates"
)]
fn accept(
    p: &Problem,
    hist: &mut [History],
    st: &Stepper,
    state: State,
    curve: &mut Curve,
    t: f64,
    un: f64,
    k_now: &[f64],
    mut damage: Option<&mut Damage>,
) -> Vec<f64> {
    if p.formulation == Formulation::Hereditary {
        if let Some(dm) = damage.as_deref_mut().filter(|d| d.visco.is_some()) {
            dm.visco_step(p, &st.kappa, hist, &elongations(p, &state.u));
        }
        for (k, e) in p.network.elements.iter().enumerate() {
            hist[k].step(&p.relaxation, &st.decay, e.elongation(&state.u));
        }
    }
    let (ft, fb, count) = st.head_forces(&resisting_of(p, &state));
    curve.push(t, un, ft, fb, count);
    if let Some(dm) = damage {
        dm.record(st.active.iter().filter(|a| **a).count() as u32);
        if dm.balance {
            // Rate-independent: k_now is the elements' (undamaged) stiffness.
            dm.trace
                .stored
                .push(st.stored_energy(&state.f, k_now, &dm.s, &state.u));
            dm.trace.dissipated.push(dm.trace.release);
        }
        dm.visco_stored(p, &st.kappa, hist);
    }
    state.u
}

/// Geometrically nonlinear run (bands): every element is a spring along its
/// current direction with its initial length L0 as rest length, solved by
/// co-rotational Newton from the previous step's state; the element strain is
/// the change of length ε = L − L0.
///
/// * secant: f = k_n(t) ε;
/// * hereditary: f = κ [E_incr ε + a_n] with the history constant
///   a_n = Σ (e^(−Δt/τ) h_m − c_m ε_n) of the recursive update (f is affine
///   in ε within a step), i.e. a spring of stiffness κ E_incr and rest length
///   L0 − a_n/E_incr; the histories are advanced with the converged ε.
///
/// # Errors
///
/// `MarshallError` when the heads find no nodes or cannot seat, the contact set does not settle, a solve fails, or the curve is not finite.
pub fn run_corotational(p: &Problem) -> Result<Curve, MarshallError> {
    corotational_path(p, false)
}

/// [`run_corotational`] that also keeps each step's springs in
/// [`Curve::springs`] (steps × elements × 2 numbers), for engine decks that
/// load the same network along the same curve.
///
/// # Errors
///
/// As [`run_corotational`].
pub fn run_corotational_recording(p: &Problem) -> Result<Curve, MarshallError> {
    corotational_path(p, true)
}

fn corotational_path(p: &Problem, record: bool) -> Result<Curve, MarshallError> {
    let s = setup(p);
    let els = &p.network.elements;
    let n_nodes = p.network.nodes.len();
    let dt = p.max_u / p.rate / p.steps as f64;
    let du = p.rate * dt;
    let mut prescribed = vec![false; 3 * n_nodes];
    for (d, eq) in s.dofs.eq.iter().enumerate() {
        prescribed[d] = eq.is_none();
    }
    let (e_ref, k_ref) = reference(p)?;
    let kappa: Vec<f64> = k_ref.iter().map(|k| k / e_ref).collect();
    let decay = p.relaxation.decay(dt);
    let e_incr = p.relaxation.incremental(dt);
    let mut hist: Vec<History> = (0..els.len())
        .map(|_| History::new(p.relaxation.terms.len()))
        .collect();
    let mut curve = Curve::start(n_nodes, [p.heads.top.len(), p.heads.bottom.len()]);
    let mut u = vec![0.0; 3 * n_nodes];
    // Failure: the events are found at the steps' ends (the response is
    // not linear between them), f = s f_spring with the damage factor s.
    let mut damage = p
        .failure
        .map(|fl| Damage::new(fl, &k_ref, false, false))
        .transpose()?;
    // The energy balance (rate-independent elements): the elastic energy
    // of elements and contacts at each point and the release of the events
    // (its drop at the fixed head displacement of a step); the work is the
    // curve's trapezoids and the late work (Trace::late_work).
    let balance = damage.is_some() && rate_independent(p);
    if let Some(dm) = damage.as_mut().filter(|_| viscous_balance(p)) {
        // Time-dependent elements of positive arms without stone
        // contacts: the balance of [`Visco`], with the co-rotational
        // elongation L − L0.
        dm.balance_viscous(dt);
    }
    if let Some(dm) = damage.as_mut().filter(|_| balance) {
        dm.trace.stored.push(0.0);
        dm.trace.dissipated.push(0.0);
    }
    let last = last_step(p, du);
    let bar = long_run(p).then(|| crate::progress::bar(last as u64, "load steps"));
    let mut linear: Option<LinearSolver> = None;
    // Stone-on-stone contacts with the current positions' gap
    // ([`crate::failure::stone::Current`]), appended to the springs.
    let mut contacts = p.failure.filter(|fl| fl.config.stone_contact).map(|fl| {
        crate::failure::stone::Current::new(
            &p.network.nodes,
            &p.network.radii,
            fl.films,
            fl.config.contact_margin_mm * 1e-3,
            fl.stone_modulus,
        )
    });
    let gap_tol = 1e-9 * du;
    // With stone contacts an iterative Newton correction is solved to
    // NEWTON_CONTACT_RTOL at the tightest (an inexact Newton step; the
    // Newton tolerance on the forces is unchanged).
    let newton_solver = if contacts.is_some() {
        SolverConfig {
            rtol: p.solver.rtol.max(NEWTON_CONTACT_RTOL),
            ..p.solver
        }
    } else {
        p.solver
    };
    // The heads' reactions (upper, lower) of a state: the connection
    // elements' forces and the stone contacts' (after them in `force`).
    let head_forces =
        |u: &[f64], force: &[f64], contacts: Option<&crate::failure::stone::Current>| {
            let with_contacts: Vec<Element>;
            let all: &[Element] = match contacts {
                None => els,
                Some(cs) => {
                    with_contacts = els.iter().copied().chain(cs.springs()).collect();
                    &with_contacts
                }
            };
            let fz = crate::solver::corotational::node_forces_z(&p.network.nodes, u, all, force);
            (
                s.top_dof.iter().map(|&d| fz[d / 3]).sum::<f64>(),
                -s.bottom_dof.iter().map(|&d| fz[d / 3]).sum::<f64>(),
            )
        };
    // Statistics of the linear solvers a candidate search replaced.
    let mut replaced = SolveStats::default();
    let mut peak = 0.0_f64;
    let mut ended: Option<String> = None;
    for n in 1..=last {
        if let Some(b) = &bar {
            b.inc(1);
        }
        let t = n as f64 * dt;
        let un = n as f64 * du;
        let kels: Vec<Element> = match p.formulation {
            Formulation::Secant => {
                let eb = p.relaxation.at(t);
                let k_now: Vec<f64> = (0..els.len())
                    .map(|e| (p.k_of_eb)(e, eb))
                    .collect::<Result<_, _>>()?;
                with_k(els, &k_now)
            }
            Formulation::Hereditary => els
                .iter()
                .enumerate()
                .map(|(k, e)| {
                    let a = hist[k].peek(&p.relaxation, &decay, 0.0);
                    Element {
                        k_n: kappa[k] * e_incr,
                        length: e.length - a / e_incr,
                        ..*e
                    }
                })
                .collect(),
        };
        // The trial state: the accepted one with the upper head moved on
        // (`u` stays the accepted state, should the step end the curve).
        let mut trial = u.clone();
        for &d in &s.top_dof {
            trial[d] = -un;
        }
        // The tolerance from the undamaged springs (the same through the events).
        let tol = 1e-12 * kels.iter().map(|e| e.k_n).fold(0.0, f64::max) * p.max_u;
        let newton = |from: &[f64],
                      sd: Option<&[f64]>,
                      cs: Option<&crate::failure::stone::Current>,
                      linear: &mut Option<LinearSolver>| {
            // The springs as they are, or damaged (and with the contacts
            // appended: one copy either way).
            let mut springs = match sd {
                None => std::borrow::Cow::Borrowed(&kels[..]),
                Some(sd) => {
                    let k: Vec<f64> = kels.iter().zip(sd).map(|(e, s)| e.k_n * s).collect();
                    std::borrow::Cow::Owned(with_k(&kels, &k))
                }
            };
            if let Some(cs) = cs {
                springs.to_mut().extend(cs.springs());
            }
            crate::solver::corotational::solve(
                &p.network.nodes,
                &springs,
                &prescribed,
                from,
                tol,
                if cs.is_some() {
                    NEWTON_ITERATIONS_WITH_CONTACTS
                } else {
                    NEWTON_ITERATIONS
                },
                &newton_solver,
                linear,
            )
        };
        let newton_error = |source| MarshallError::Newton {
            step: n,
            steps: p.steps,
            source,
        };
        // Equilibrium with the stone contacts' active set settled: every
        // closed pair engages, every pulled one leaves and stays released
        // until the passes settle; then the released ones that overlap may
        // engage again (as [`Stepper::solve`] does with rigid heads), up to
        // 4 × MAX_CONTACT_PASSES passes (else ContactCycling).
        let mut settle =
            |from: &[f64],
             sd: Option<&[f64]>,
             contacts: &mut Option<crate::failure::stone::Current>,
             linear: &mut Option<LinearSolver>|
             -> Result<crate::solver::corotational::Equilibrium, MarshallError> {
                let Some(cs) = contacts.as_mut() else {
                    return newton(from, sd, None, linear).map_err(newton_error);
                };
                let nodes = &p.network.nodes;
                let mut released: std::collections::BTreeSet<(u32, u32)> =
                    std::collections::BTreeSet::new();
                let mut from = from.to_vec();
                let mut passes = 0;
                loop {
                    let eq = newton(&from, sd, Some(cs), linear).map_err(newton_error)?;
                    let mut changed = false;
                    for k in 0..cs.stones.len() {
                        let g = cs.gap(nodes, k, &eq.u);
                        let key = (cs.stones[k].i, cs.stones[k].j);
                        if cs.active[k] && g > gap_tol {
                            cs.active[k] = false;
                            released.insert(key);
                            changed = true;
                        } else if !cs.active[k] && g < -gap_tol && !released.contains(&key) {
                            cs.active[k] = true;
                            changed = true;
                        }
                    }
                    let (added, closed) = cs.refresh(nodes, &p.network.radii, &eq.u, gap_tol);
                    if added {
                        // A new matrix pattern: a new linear solver; and the
                        // forces of `eq` are of the candidates before (solved
                        // again, at once if none of the new ones is closed).
                        if let Some(old) = linear.take() {
                            replaced.merge(old.stats());
                        }
                        changed = true;
                    }
                    if !changed && !closed {
                        // Then the released pairs that overlap engage again
                        // (up to 4 × MAX_CONTACT_PASSES passes in all).
                        let again: Vec<usize> = (0..cs.stones.len())
                            .filter(|&k| {
                                released.contains(&(cs.stones[k].i, cs.stones[k].j))
                                    && cs.gap(nodes, k, &eq.u) < -gap_tol
                            })
                            .collect();
                        if again.is_empty() {
                            return Ok(eq);
                        }
                        for k in again {
                            released.remove(&(cs.stones[k].i, cs.stones[k].j));
                            cs.active[k] = true;
                        }
                    }
                    passes += 1;
                    if passes >= 4 * MAX_CONTACT_PASSES {
                        return Err(MarshallError::ContactCycling { step: n, passes });
                    }
                    from = eq.u;
                }
            };
        // Past marshall.max_displacement_mm with failure, a step whose
        // Newton solve fails (no stable state: the specimen has come apart)
        // or whose stone contacts do not settle ends the curve at the last
        // accepted state, without its events.
        let comes_apart = |e: &MarshallError| {
            n > p.steps
                && matches!(
                    e,
                    MarshallError::Newton {
                        source: SolveError::NotPositiveDefinite { .. }
                            | SolveError::NewtonNotConverged { .. },
                        ..
                    } | MarshallError::ContactCycling { .. }
                )
        };
        let before = damage
            .as_ref()
            .filter(|_| n > p.steps)
            .map(Damage::checkpoint);
        let first = settle(
            &trial,
            damage.as_ref().map(|d| d.s.as_slice()),
            &mut contacts,
            &mut linear,
        );
        // The step's upper-head force before its events (when it has any),
        // and its release and elastic energy at the end (rate-independent);
        // kept when the step is.
        let mut f_before: Option<f64> = None;
        let mut step_release = 0.0;
        let mut energy: Option<f64> = None;
        let k_undamaged: Vec<f64> = if balance {
            kels.iter().map(|e| e.k_n).collect()
        } else {
            Vec::new()
        };
        let outcome = match (damage.as_mut(), first) {
            // Events at this head displacement until none is over its strength.
            (Some(dm), Ok(mut state)) => {
                energy = balance
                    .then(|| elastic_energy(&k_undamaged, &dm.s, contacts.as_ref(), &state.force));
                loop {
                    let Some(e) = dm.critical(&state.force) else {
                        break Ok(state);
                    };
                    if f_before.is_none() {
                        f_before = Some(head_forces(&state.u, &state.force, contacts.as_ref()).0);
                        dm.visco_trial(|| stretches(p, &state.u));
                    }
                    dm.event(e, curve.u.len(), un, &state.force);
                    match settle(&state.u, Some(&dm.s), &mut contacts, &mut linear) {
                        Ok(next) => state = next,
                        Err(err) => break Err(err),
                    }
                    if let Some(before) = energy {
                        let after =
                            elastic_energy(&k_undamaged, &dm.s, contacts.as_ref(), &state.force);
                        step_release += before - after;
                        energy = Some(after);
                    }
                }
            }
            (_, first) => first,
        };
        let eq = match outcome {
            Ok(eq) => eq,
            Err(e) if comes_apart(&e) && damage.is_some() => {
                if let (Some(dm), Some(c)) = (damage.as_mut(), before) {
                    dm.rollback(c);
                }
                // What happened, without the error's advice (it is what happened).
                ended = Some(match e {
                    MarshallError::ContactCycling { step, passes } => format!(
                        "the unilateral contact set did not settle in step {step} after {passes} passes (taken as the end of the curve: the specimen has come apart, or its stone contacts cycle)"
                    ),
                    MarshallError::Newton { step, source, .. } => format!(
                        "the co-rotational Newton solve of step {step} failed ({source}) (the specimen has come apart)"
                    ),
                    other => format!("{other} (the specimen has come apart)"),
                });
                break;
            }
            Err(e) => return Err(e),
        };
        if record {
            curve
                .springs
                .push(kels.iter().map(|e| [e.k_n, e.length]).collect());
        }
        u = eq.u;
        if p.formulation == Formulation::Hereditary {
            // The histories follow the undamaged elongation (f = s f_ve).
            let eps = stretches(p, &u);
            if let Some(dm) = damage.as_mut() {
                dm.visco_step(p, &kappa, &hist, &eps);
            }
            for (k, &e) in eps.iter().enumerate() {
                hist[k].step(&p.relaxation, &decay, e);
            }
            if let Some(dm) = damage.as_mut() {
                dm.visco_stored(p, &kappa, &hist);
            }
        }
        let (f_now, f_bottom) = head_forces(&u, &eq.force, contacts.as_ref());
        curve.push(t, un, f_now, f_bottom, curve.contacts[0]);
        if let (Some(fl), Some(dm)) = (p.failure, damage.as_mut()) {
            dm.record(
                contacts
                    .as_ref()
                    .map_or(0, crate::failure::stone::Current::n_active),
            );
            dm.trace.late_work += 0.5 * (f_before.unwrap_or(f_now) - f_now) * du;
            if let Some(end) = energy {
                dm.trace.release += step_release;
                dm.trace.stored.push(end);
                dm.trace.dissipated.push(dm.trace.release);
            }
            if let Some(cs) = &contacts {
                // Overlap of any candidate, engaged or left released.
                for k in 0..cs.stones.len() {
                    dm.trace.max_overlap =
                        dm.trace.max_overlap.max(-cs.gap(&p.network.nodes, k, &u));
                }
            }
            peak = peak.max(f_now);
            if dm.end_of_step(fl, n, p.steps, last, peak, &curve.f_top, &u) {
                break;
            }
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    curve.solver = replaced;
    if let Some(sv) = &linear {
        curve.solver.merge(sv.stats());
    }
    curve.head_nodes = [p.heads.top.clone(), p.heads.bottom.clone()];
    if let (Some(dm), Some(fl)) = (damage, p.failure) {
        curve.failure = Some(dm.finish(fl, p, curve.u.len(), &u, ended, true));
    }
    curve.set_displacement(&u);
    Ok(curve)
}

/// Elastic energy of a co-rotational state, J: Σ s k ε²/2 = Σ f²/(2 k s) of
/// the elements (`k` undamaged, `sd` their factors s; [`stored`]) and
/// Σ f²/(2 k_s) of the engaged stone contacts (after the elements in
/// `force`; a released one has k = 0 and no force).
fn elastic_energy(
    k: &[f64],
    sd: &[f64],
    contacts: Option<&crate::failure::stone::Current>,
    force: &[f64],
) -> f64 {
    let n = k.len();
    let elements = stored(&force[..n], k, sd);
    let stones: f64 = contacts.map_or(0.0, |cs| {
        cs.springs()
            .zip(&force[n..])
            .filter(|(c, _)| c.k_n > 0.0)
            .map(|(c, f)| 0.5 * f * f / c.k_n)
            .sum()
    });
    elements + stones
}

/// Most Newton iterations of one co-rotational solve.
const NEWTON_ITERATIONS: usize = 50;
/// The same with stone contacts: compressed contacts (2300 × an element's
/// stiffness) make the consistent tangent indefinite after failure, and the
/// solve's tensile-only tangent then converges linearly (factor ≈ 0.4 an
/// iteration, or oscillating at ≈ 0.5 every two): measured 2026-12-24 on the
/// canonical specimen (brittle, `all_over`), 79 iterations at most, 50 not
/// enough in step 123.
const NEWTON_ITERATIONS_WITH_CONTACTS: usize = 200;
/// Relative residual of an iterative Newton correction with stone contacts
/// (when `solver.rtol` is tighter): next to broken elements (1e-6 of their
/// stiffness) the contacts (2300 × an element's) put the tangent's
/// conditioning beyond what PCG reaches at 1e-10 — measured 2026-12-24 on the
/// 200-particle specimen, 4.1e-10 after 500 iterations in step 156 — while a
/// correction solved to 1e-8 still lets Newton reach its force tolerance
/// (an inexact Newton step: each iteration cuts the residual by ≈ this factor).
const NEWTON_CONTACT_RTOL: f64 = 1e-8;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ranking_in_parts_is_the_sequential_one() {
        // 50 000 ratios with many ties (13 distinct values) and gaps: the
        // parts' merge gives the list of one sequential pass, ties by index.
        let n = 50_000;
        let ratio = |e: usize| (e % 7 != 3).then(|| ((e * 7919) % 13) as f64 * 0.25);
        assert!(crate::solver::par::ranges(n).len() > 1);
        for k in [1, 5, 17, 200] {
            let mut seq: Vec<(f64, usize)> =
                (0..n).filter_map(|e| ratio(e).map(|r| (r, e))).collect();
            seq.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            seq.truncate(k);
            assert_eq!(top_ratios(n, k, ratio), seq, "k = {k}");
        }
    }

    #[test]
    fn the_low_rank_window_is_a_rule_of_the_size() {
        // Paper size (2802 free unknowns) keeps the window it was measured with.
        assert_eq!(low_rank_window(2802), (MAX_LOW_RANK, COLUMN_BLOCK));
        assert_eq!(
            low_rank_window(LARGE_WINDOW_MIN_UNKNOWNS - 1),
            (MAX_LOW_RANK, COLUMN_BLOCK)
        );
        // The 1 mm graded specimen (60 486) carries more, in larger blocks.
        assert_eq!(
            low_rank_window(60_486),
            (LARGE_MAX_LOW_RANK, LARGE_COLUMN_BLOCK)
        );
        assert_eq!(
            low_rank_window(LARGE_WINDOW_MIN_UNKNOWNS),
            (LARGE_MAX_LOW_RANK, LARGE_COLUMN_BLOCK)
        );
    }
}
