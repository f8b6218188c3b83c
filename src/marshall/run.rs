//! Time stepping of the Marshall test (small strain, Eqn 9): the upper head
//! moves down at the constant rate; each step solves the equilibrium of the
//! free nodes for the displacement increment.
//!
//! * `hereditary`: element force f = κ ∫ E(t − s) dε(s) (recursive Prony
//!   update, [`crate::solver::viscoelastic`]); κ = k_n(E_ref)/E_ref with E_ref
//!   the long-time modulus, so k_n(t) = κ E(t). One factorisation of
//!   E_incr·K serves every step.
//! * `secant`: f = k_n(t) ε with k_n(t) the two-particle k_total at E(t)
//!   (Eqn 4). When every element scales alike (uniform stiffness) the unit
//!   solution is scaled; otherwise K is refactorised each step with the
//!   symbolic analysis reused.
//!
//! The Marshall force is the vertical force the upper head applies,
//! F = Σ over its nodes of the element forces' z components (compression > 0).

use super::loading::Heads;
use super::{Formulation, MarshallError};
use crate::network::{Element, Network};
use crate::solver::viscoelastic::{History, Relaxation};
use crate::solver::{Dofs, SpdSolver, assemble};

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
    /// Node displacements at the last step, m.
    pub displacement: Vec<[f64; 3]>,
    /// Wall-clock seconds in assembly, factorisation and solves (for the
    /// bench; never written to an output file).
    pub timing: [f64; 3],
}

impl Curve {
    /// The unloaded state at t = 0.
    fn start(n_nodes: usize) -> Self {
        Self {
            t: vec![0.0],
            u: vec![0.0],
            f_top: vec![0.0],
            f_bottom: vec![0.0],
            displacement: vec![[0.0; 3]; n_nodes],
            timing: [0.0; 3],
        }
    }

    /// Store the final displacement field (3 per node).
    fn set_displacement(&mut self, u: &[f64]) {
        for (i, d) in self.displacement.iter_mut().enumerate() {
            *d = [u[3 * i], u[3 * i + 1], u[3 * i + 2]];
        }
    }
}

/// The problem of one run.
pub struct Problem<'a> {
    /// Nodes and elements (their `k_n` is ignored; stiffness comes from `k_of_eb`).
    pub network: &'a Network,
    /// Head nodes.
    pub heads: &'a Heads,
    /// Element stiffness k_n (N/m) of element `e` at matrix modulus `eb` (Pa).
    pub k_of_eb: &'a dyn Fn(usize, f64) -> Result<f64, crate::contact::ContactError>,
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
    /// Further dofs (3·node + axis) held at zero, e.g. lateral rollers of a
    /// verification lattice; empty for the Marshall test.
    pub extra_fixed: Vec<usize>,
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

fn elongation(e: &Element, u: &[f64]) -> f64 {
    let (i, j) = (3 * e.i as usize, 3 * e.j as usize);
    (0..3).map(|a| e.normal[a] * (u[j + a] - u[i + a])).sum()
}

/// Forces the elements exert on the head nodes: (upper head, lower head), z, N.
fn head_forces(els: &[Element], f: &[f64], s: &Setup, n_nodes: usize) -> (f64, f64) {
    let mut fz = vec![0.0; n_nodes];
    for (e, &fe) in els.iter().zip(f) {
        // Tension pulls node i along +n and node j along −n.
        fz[e.i as usize] += fe * e.normal[2];
        fz[e.j as usize] -= fe * e.normal[2];
    }
    let top: f64 = s.top_dof.iter().map(|&d| fz[d / 3]).sum();
    let bottom: f64 = s.bottom_dof.iter().map(|&d| fz[d / 3]).sum();
    // Upper head: the elements push it up (fz > 0) in compression.
    (top, -bottom)
}

/// Run the test.
pub fn run(p: &Problem) -> Result<Curve, MarshallError> {
    let s = setup(p);
    let els = &p.network.elements;
    let n_nodes = p.network.nodes.len();
    let dt = p.max_u / p.rate / p.steps as f64;
    let du = p.rate * dt;
    let e_ref = if p.relaxation.e_inf > 0.0 {
        p.relaxation.e_inf
    } else {
        p.relaxation.at(0.0)
    };
    let k_ref: Vec<f64> = (0..els.len())
        .map(|e| (p.k_of_eb)(e, e_ref))
        .collect::<Result<_, _>>()?;
    let mut curve = Curve::start(n_nodes);
    let clock = std::time::Instant::now;
    let mut u = vec![0.0; 3 * n_nodes];
    // Prescribed increment per step.
    let mut dup = vec![0.0; 3 * n_nodes];
    for &d in &s.top_dof {
        dup[d] = -du;
    }
    match p.formulation {
        Formulation::Hereditary => {
            let kappa: Vec<f64> = k_ref.iter().map(|k| k / e_ref).collect();
            let e_incr = p.relaxation.incremental(dt);
            let decay = p.relaxation.decay(dt);
            let t0 = clock();
            let kels = with_k(els, &kappa.iter().map(|k| k * e_incr).collect::<Vec<_>>());
            let (lower, coupling) = assemble(&kels, &s.dofs);
            curve.timing[0] += t0.elapsed().as_secs_f64();
            let t0 = clock();
            let solver = if s.dofs.n_free > 0 {
                Some(SpdSolver::new(s.dofs.n_free, &lower)?)
            } else {
                None
            };
            curve.timing[1] += t0.elapsed().as_secs_f64();
            let mut hist: Vec<History> = (0..els.len())
                .map(|_| History::new(p.relaxation.terms.len()))
                .collect();
            for n in 1..=p.steps {
                // History part of each element force (Δε = 0).
                let mut rhs = vec![0.0; s.dofs.n_free];
                for (k, e) in els.iter().enumerate() {
                    let g = kappa[k] * hist[k].peek(&p.relaxation, &decay, dt, hist[k].eps);
                    for (node, sign) in [(e.i, -1.0), (e.j, 1.0)] {
                        for a in 0..3 {
                            if let Some(q) = s.dofs.eq[3 * node as usize + a] {
                                // Resisting force p = −(force on node); rhs = −p.
                                rhs[q] -= sign * g * e.normal[a];
                            }
                        }
                    }
                }
                for &(q, d, v) in &coupling {
                    rhs[q] -= v * dup[d];
                }
                let t0 = clock();
                let duf = solver.as_ref().map(|sv| sv.solve(&rhs)).unwrap_or_default();
                curve.timing[2] += t0.elapsed().as_secs_f64();
                for (d, eq) in s.dofs.eq.iter().enumerate() {
                    u[d] += match eq {
                        Some(q) => duf[*q],
                        None => dup[d],
                    };
                }
                let mut f = vec![0.0; els.len()];
                for (k, e) in els.iter().enumerate() {
                    f[k] = kappa[k] * hist[k].step(&p.relaxation, &decay, dt, elongation(e, &u));
                }
                let (ft, fb) = head_forces(els, &f, &s, n_nodes);
                curve.t.push(n as f64 * dt);
                curve.u.push(n as f64 * du);
                curve.f_top.push(ft);
                curve.f_bottom.push(fb);
            }
        }
        Formulation::Secant => {
            let kels = with_k(els, &k_ref);
            let (lower, coupling) = assemble(&kels, &s.dofs);
            let mut solver = if s.dofs.n_free > 0 {
                Some(SpdSolver::new(s.dofs.n_free, &lower)?)
            } else {
                None
            };
            let unit = |solver: &Option<SpdSolver>, coupling: &[(usize, usize, f64)]| -> Vec<f64> {
                // Displacement field for the head at −1 m.
                let mut rhs = vec![0.0; s.dofs.n_free];
                for &(q, d, v) in coupling {
                    if s.top_dof.contains(&d) {
                        rhs[q] += v;
                    }
                }
                let x = solver.as_ref().map(|sv| sv.solve(&rhs)).unwrap_or_default();
                let mut full = vec![0.0; 3 * n_nodes];
                for (d, eq) in s.dofs.eq.iter().enumerate() {
                    full[d] = match eq {
                        Some(q) => x[*q],
                        None => {
                            if s.top_dof.contains(&d) {
                                -1.0
                            } else {
                                0.0
                            }
                        }
                    };
                }
                full
            };
            let mut u1 = unit(&solver, &coupling);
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
                    let (lower, c2) = assemble(&with_k(els, &k_now), &s.dofs);
                    if let Some(sv) = solver.as_mut() {
                        sv.refactor(&lower)?;
                    }
                    u1 = unit(&solver, &c2);
                }
                u = u1.iter().map(|x| x * un).collect();
                let f: Vec<f64> = els
                    .iter()
                    .zip(&k_now)
                    .map(|(e, k)| k * elongation(e, &u))
                    .collect();
                let (ft, fb) = head_forces(els, &f, &s, n_nodes);
                curve.t.push(t);
                curve.u.push(un);
                curve.f_top.push(ft);
                curve.f_bottom.push(fb);
            }
        }
    }
    curve.set_displacement(&u);
    Ok(curve)
}

/// Geometrically nonlinear run (secant form): at each step every element is a
/// spring k_n(t) with its initial length as rest length, solved by
/// co-rotational Newton from the previous step's state.
pub fn run_corotational(p: &Problem) -> Result<Curve, MarshallError> {
    let s = setup(p);
    let els = &p.network.elements;
    let n_nodes = p.network.nodes.len();
    let dt = p.max_u / p.rate / p.steps as f64;
    let du = p.rate * dt;
    let mut prescribed = vec![false; 3 * n_nodes];
    for (d, eq) in s.dofs.eq.iter().enumerate() {
        prescribed[d] = eq.is_none();
    }
    let mut curve = Curve::start(n_nodes);
    let mut u = vec![0.0; 3 * n_nodes];
    for n in 1..=p.steps {
        let t = n as f64 * dt;
        let un = n as f64 * du;
        let eb = p.relaxation.at(t);
        let k_now: Vec<f64> = (0..els.len())
            .map(|e| (p.k_of_eb)(e, eb))
            .collect::<Result<_, _>>()?;
        let kels = with_k(els, &k_now);
        for &d in &s.top_dof {
            u[d] = -un;
        }
        let scale = k_now.iter().cloned().fold(0.0, f64::max) * p.max_u;
        let eq = crate::solver::corotational::solve(
            &p.network.nodes,
            &kels,
            &prescribed,
            &u,
            1e-12 * scale,
            50,
        )?;
        u = eq.u;
        let fz = crate::solver::corotational::node_forces_z(&p.network.nodes, &u, els, &eq.force);
        curve.t.push(t);
        curve.u.push(un);
        curve.f_top.push(s.top_dof.iter().map(|&d| fz[d / 3]).sum());
        curve
            .f_bottom
            .push(-s.bottom_dof.iter().map(|&d| fz[d / 3]).sum::<f64>());
    }
    curve.set_displacement(&u);
    Ok(curve)
}
