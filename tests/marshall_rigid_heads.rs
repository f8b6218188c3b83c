//! Option `marshall.boundary: rigid_heads`: rigid curved heads in unilateral
//! contact with the boundary particles (src/marshall/loading.rs,
//! src/marshall/run.rs).
//!
//! 1. Closed form, delayed contact: two equal columns of two bars (stiffness
//!    k each, on lateral rollers) under a flat head; column A touches it at
//!    seating, column B's top particle has a gap g₀ = 5 Δu. Elastic:
//!    F(u) = k/2 u + k/2 (u − g₀)⁺; hereditary: F(t) = κ [R(t) + R(t − t_c)]
//!    with R the constant-rate response at the bar strain rate rate/2 and
//!    t_c = g₀/rate.
//!
//! ```text
//!        head ─────────────   ↓ u
//!          A2 ●     ○ B2   (gap g₀)
//!             │     │
//!          A1 ●     ● B1
//!             │     │
//!          A0 ●     ● B0
//!        ═════════════════ (fixed head)
//! ```
//!
//! 2. Seating of the default specimen: each head touches `seat_contacts`
//!    particles at u = 0, every other gap is positive, every candidate lies
//!    under its head's arc.
//! 3. The default specimen with a constant modulus (secant, Table 2): the
//!    final state satisfies the contact conditions (no particle inside a
//!    head, no head pulling a particle, no load on a free particle), the
//!    contact zone grows and the heads balance; with ±90° arcs and eight
//!    seated particles some seated ones are pulled and leave.
//! 4. Step refinement: 95/190/380/760 steps, monotone, 190 within 0.2 % of 760.
//! 5. Closed form, frictionless head (`marshall.head_contact: frictionless`):
//!    a particle on two bars (k_x along x, k_z along z, the far ends held)
//!    under a head whose normal at it is n = (sin α, 0, cos α); the head
//!    moves by (0, 0, −u) and holds only n·u₁ = −u cos α, the particle slides
//!    along it: F = u cos²α / (sin²α/k_x + cos²α/k_z) (minimum of
//!    ½k_x u_x² + ½k_z u_z² on the constraint); no slip: F = k_z u. Direct
//!    and iterative solves.
//!
//! ```text
//!            ╲ head, normal n at α from z
//!    2 ●──k_x──● 1
//!              │ k_z
//!              ● 0
//! ```
//! 6. The default specimen under frictionless heads (eight seated
//!    particles): the contact conditions of 3 in the frictionless form (no
//!    tangential load on a particle in contact), the contact set changes, and
//!    the iterative solve (nodal frames in the multigrid's near-null space)
//!    agrees with the direct one to 1e-9.
//!
//! Tolerance: 1e-10 relative for the closed forms.
use asphalt_dem::marshall::loading::{
    Candidate, HeadContact, HeadGeometry, Heads, RigidHeads, rigid_heads,
};
use asphalt_dem::marshall::run::{Problem, run};
use asphalt_dem::marshall::{self, Formulation};
use asphalt_dem::network::{Element, Network};
use asphalt_dem::pipeline;
use asphalt_dem::scenario::Scenario;
use asphalt_dem::solver::viscoelastic::Relaxation;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn delayed_contact_of_a_second_column() {
    let x = 0.05;
    let nodes = vec![
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.01],
        [0.0, 0.0, 0.02],
        [x, 0.0, 0.0],
        [x, 0.0, 0.01],
        [x, 0.0, 0.02],
    ];
    let radii = vec![0.004; 6];
    let net = Network {
        elements: [(0, 1), (1, 2), (3, 4), (4, 5)]
            .iter()
            .map(|&(i, j)| Element::new(i, j, &nodes, &radii, 1.0))
            .collect(),
        nodes,
        radii,
    };
    let (rate, max_u, steps) = (1e-3, 2e-3, 40);
    let du = max_u / steps as f64;
    let g0 = 5.0 * du;
    let up = [0.0, 0.0, 1.0];
    let down = [0.0, 0.0, -1.0];
    let c = |node, normal, gap| Candidate { node, normal, gap };
    let contact = RigidHeads {
        top: vec![c(2, up, 0.0), c(5, up, g0)],
        bottom: vec![c(0, down, 0.0), c(3, down, 0.0)],
        contact: HeadContact::NoSlip,
        radius: f64::INFINITY,
        centre_z: [f64::INFINITY, f64::NEG_INFINITY],
    };
    let heads: Heads = contact.seated();
    assert_eq!(heads.top, vec![2]);
    let rollers: Vec<usize> = [1, 4, 5].iter().flat_map(|&i| [3 * i, 3 * i + 1]).collect();
    let kappa = 3e-2;
    let visco = Relaxation {
        e_inf: 1e6,
        terms: vec![(5e6, 0.2), (2e6, 1.5)],
    };
    let elastic = Relaxation {
        e_inf: 2e6,
        terms: vec![],
    };
    for (r, formulation) in [
        (&elastic, Formulation::Secant),
        (&elastic, Formulation::Hereditary),
        (&visco, Formulation::Hereditary),
    ] {
        let p = Problem {
            network: &net,
            heads: &heads,
            k_of_eb: &|_, eb| Ok(kappa * eb),
            relaxation: r.clone(),
            formulation,
            rate,
            max_u,
            steps,
            contact: Some(&contact),
            failure: None,
            extra_fixed: rollers.clone(),
            solver: Default::default(),
        };
        let curve = run(&p).unwrap();
        let tc = g0 / rate;
        for k in 1..=steps {
            let t = curve.t[k];
            let column = |t: f64| kappa * r.constant_rate_response(rate / 2.0, t.max(0.0));
            let exact = column(t) + column(t - tc);
            assert!(
                rel(curve.f_top[k], exact) < 1e-10,
                "{formulation:?} step {k}: {} vs {exact}",
                curve.f_top[k]
            );
            assert!(rel(curve.f_bottom[k], exact) < 1e-10);
            let expect_contacts = if k > 5 { 2 } else { 1 };
            assert_eq!(curve.contacts[k][0], expect_contacts, "step {k}");
        }
        assert_eq!(curve.head_nodes[0], vec![2, 5]);
    }
}

fn default_geometry(sc: &Scenario) -> HeadGeometry {
    HeadGeometry {
        radius: sc.marshall.head_radius_mm * 1e-3,
        half_angle: sc.marshall.head_half_angle_deg.to_radians(),
        seat_contacts: sc.marshall.seat_contacts,
        contact: sc.marshall.head_contact,
    }
}

#[test]
fn frictionless_head_on_an_inclined_contact() {
    let l = 0.01;
    let nodes = vec![[0.0, 0.0, 0.0], [0.0, 0.0, l], [-l, 0.0, l]];
    let radii = vec![0.004; 3];
    let (kx, kz) = (3.0e4, 7.0e4);
    let net = Network {
        elements: vec![
            Element::new(0, 1, &nodes, &radii, kz),
            Element::new(2, 1, &nodes, &radii, kx),
        ],
        nodes,
        radii,
    };
    let (rate, max_u, steps) = (1e-3, 1e-4, 4);
    let elastic = Relaxation {
        e_inf: 2e6,
        terms: vec![],
    };
    for alpha_deg in [0.0_f64, 25.0, 60.0] {
        let a = alpha_deg.to_radians();
        let n = [a.sin(), 0.0, a.cos()];
        for (slip, kind) in [
            (
                HeadContact::Frictionless,
                asphalt_dem::solver::SolverKind::Direct,
            ),
            (
                HeadContact::Frictionless,
                asphalt_dem::solver::SolverKind::Iterative,
            ),
            (HeadContact::NoSlip, asphalt_dem::solver::SolverKind::Direct),
        ] {
            let contact = RigidHeads {
                top: vec![Candidate {
                    node: 1,
                    normal: n,
                    gap: 0.0,
                }],
                bottom: vec![],
                contact: slip,
                radius: f64::INFINITY,
                centre_z: [f64::INFINITY, f64::NEG_INFINITY],
            };
            let heads = contact.seated();
            let p = Problem {
                network: &net,
                heads: &heads,
                k_of_eb: &|e, eb| Ok([kz, kx][e] * eb / 2e6),
                relaxation: elastic.clone(),
                formulation: Formulation::Secant,
                rate,
                max_u,
                steps,
                contact: Some(&contact),
                // Nodes 0 and 2 held; node 1's y (no element resists it).
                failure: None,
                extra_fixed: vec![0, 1, 2, 6, 7, 8, 4],
                solver: asphalt_dem::solver::SolverConfig {
                    kind,
                    ..Default::default()
                },
            };
            let curve = run(&p).unwrap_or_else(|e| panic!("{slip:?} {kind:?} α {alpha_deg}: {e}"));
            for k in 1..=steps {
                let u = curve.u[k];
                let exact = match slip {
                    HeadContact::Frictionless => {
                        u * a.cos().powi(2) / (a.sin().powi(2) / kx + a.cos().powi(2) / kz)
                    }
                    HeadContact::NoSlip => kz * u,
                };
                assert!(
                    rel(curve.f_top[k], exact) < 1e-10,
                    "{slip:?} {kind:?} α {alpha_deg}° step {k}: {} vs {exact}",
                    curve.f_top[k]
                );
                assert_eq!(curve.contacts[k], [1, 0]);
            }
            if slip == HeadContact::Frictionless && alpha_deg > 0.0 {
                // The particle slid: u_x = c sin α / k_x / (nᵀK⁻¹n), c = −u cos α.
                let u = max_u;
                let c = -u * a.cos();
                let ux = c * a.sin() / kx / (a.sin().powi(2) / kx + a.cos().powi(2) / kz);
                assert!(rel(curve.displacement[1][0], ux) < 1e-10);
            }
        }
    }
}

#[test]
fn seating_of_the_default_specimen() {
    let sc = Scenario::canonical();
    let (_, built) = asphalt_dem::pipeline::specimen_and_network(&sc).unwrap();
    let net = &built.network;
    let g = default_geometry(&sc);
    let rh = rigid_heads(&net.nodes, &net.radii, &g).unwrap();
    let seated = rh.seated();
    eprintln!(
        "candidates top {} bottom {}, seated {} / {}",
        rh.top.len(),
        rh.bottom.len(),
        seated.top.len(),
        seated.bottom.len()
    );
    assert_eq!(seated.top.len(), g.seat_contacts);
    assert_eq!(seated.bottom.len(), g.seat_contacts);
    // Exact seating: each gap is the distance from the particle's surface to
    // the seated head circle; the last seated particle touches it.
    for (h, cs) in [&rh.top, &rh.bottom].into_iter().enumerate() {
        let mut touching = 0;
        for c in cs.iter() {
            let p = net.nodes[c.node as usize];
            let r = net.radii[c.node as usize];
            let exact = g.radius - r - p[0].hypot(p[2] - rh.centre_z[h]);
            if c.gap > 0.0 {
                assert!((c.gap - exact).abs() < 1e-15, "{} vs {exact}", c.gap);
            } else {
                assert!(
                    exact <= 1e-15,
                    "seated node {} outside the head: {exact}",
                    c.node
                );
                touching += usize::from(exact.abs() < 1e-15);
            }
        }
        assert!(touching >= 1);
    }
    eprintln!("head axes at seating: z = {:?} m", rh.centre_z);
    for (sign, cs) in [(1.0, &rh.top), (-1.0, &rh.bottom)] {
        for c in cs.iter() {
            assert!(c.gap >= 0.0);
            let p = net.nodes[c.node as usize];
            assert!(sign * p[2] > 0.0);
            assert!((sign * p[2] / p[0].hypot(p[2])).acos() <= g.half_angle + 1e-15);
        }
    }
}

#[test]
fn default_specimen_satisfies_the_contact_conditions() {
    let o = contact_conditions(60.0, 3);
    // The contact zone grows from the three seated particles per head.
    assert!(o.summary.head_contacts.iter().all(|&n| n > 3));
}

/// Wide arcs and eight seated particles per head: some seated particles at
/// the arc ends are pulled at once and leave the heads (the release branch).
#[test]
fn seated_particles_that_would_be_pulled_leave_the_head() {
    let o = contact_conditions(90.0, 8);
    let first = o.curve.contacts[1];
    eprintln!("contacts after step 1: {first:?} of 8 seated");
    assert!(first[0] < 8 || first[1] < 8);
}

fn contact_conditions(half_angle_deg: f64, seat: usize) -> marshall::Outcome {
    let mut sc = Scenario::canonical();
    sc.marshall.head_half_angle_deg = half_angle_deg;
    sc.marshall.seat_contacts = seat;
    sc.marshall.boundary = marshall::Boundary::RigidHeads;
    sc.marshall.modulus = marshall::ModulusSource::Table2;
    sc.marshall.formulation = Formulation::Secant;
    let (_, built) = asphalt_dem::pipeline::specimen_and_network(&sc).unwrap();
    let o = pipeline::simulate_on(&sc, built.clone()).unwrap();
    assert_contact_conditions(&sc, &built.network, &o, false);
    let s = &o.summary;
    eprintln!(
        "rigid heads ±{half_angle_deg}°, {seat} seated, Table 2 modulus: F(3.8) = {:.4} kN, contacts at the end {:?}, mismatch {:.1e}",
        s.force_at_3_8mm_kn.unwrap_or(f64::NAN),
        s.head_contacts,
        s.head_force_mismatch
    );
    assert!(s.head_force_mismatch < 1e-10);
    o
}

#[test]
fn frictionless_heads_on_the_default_specimen() {
    let mut sc = Scenario::canonical();
    sc.marshall.boundary = marshall::Boundary::RigidHeads;
    sc.marshall.head_contact = HeadContact::Frictionless;
    sc.marshall.seat_contacts = 8;
    sc.marshall.modulus = marshall::ModulusSource::Table2;
    sc.marshall.formulation = Formulation::Secant;
    let (_, built) = asphalt_dem::pipeline::specimen_and_network(&sc).unwrap();
    let o = pipeline::simulate_on(&sc, built.clone()).unwrap();
    assert_contact_conditions(&sc, &built.network, &o, true);
    let s = &o.summary;
    let first = o.curve.contacts[1];
    eprintln!(
        "frictionless heads, 8 seated, Table 2: F(3.8) = {:.4} kN, contacts after step 1 {first:?}, at the end {:?}, mismatch {:.1e}",
        s.force_at_3_8mm_kn.unwrap_or(f64::NAN),
        s.head_contacts,
        s.head_force_mismatch
    );
    assert!(first[0] < 8 || first[1] < 8);
    assert!(s.head_contacts.iter().all(|&n| n > 8));
    assert!(s.head_force_mismatch < 1e-10);
    // The iterative solve with nodal frames.
    sc.solver.kind = asphalt_dem::solver::SolverKind::Iterative;
    sc.solver.rtol = 1e-12;
    let it = pipeline::simulate_on(&sc, built).unwrap();
    for (a, b) in o.curve.f_top.iter().zip(&it.curve.f_top).skip(1) {
        assert!(rel(*b, *a) < 1e-9, "iterative {b} vs direct {a}");
    }
    assert_eq!(o.curve.contacts, it.curve.contacts);
}

/// The final state of a rigid-heads run satisfies the contact conditions:
/// a particle on a head has gap 0 and is not pulled, a free candidate is
/// outside its head and unloaded; `frictionless`: no particle in contact
/// carries a tangential load either.
fn assert_contact_conditions(
    sc: &Scenario,
    net: &Network,
    o: &marshall::Outcome,
    frictionless: bool,
) {
    let rh = rigid_heads(&net.nodes, &net.radii, &default_geometry(sc)).unwrap();
    let k = asphalt_dem::contact::element_stiffness(&sc.contact_input())
        .unwrap()
        .k_total;
    let u: Vec<f64> = o.curve.displacement.iter().flatten().copied().collect();
    let f: Vec<f64> = net.elements.iter().map(|e| k * e.elongation(&u)).collect();
    let r = asphalt_dem::solver::element::resisting(&net.elements, &f, net.nodes.len());
    let umax = 1e-3 * sc.marshall.max_displacement_mm;
    let head_u = [[0.0, 0.0, -umax], [0.0; 3]];
    let fmax = o.curve.f_top.last().unwrap().abs();
    for (head, cs) in [&rh.top, &rh.bottom].into_iter().enumerate() {
        for c in cs.iter() {
            let i = 3 * c.node as usize;
            let on = o.curve.head_nodes[head].contains(&c.node);
            let gap = c.gap
                - (0..3)
                    .map(|a| c.normal[a] * (u[i + a] - head_u[head][a]))
                    .sum::<f64>();
            let pull: f64 = (0..3).map(|a| r[i + a] * c.normal[a]).sum();
            if frictionless {
                let tangential: f64 = (0..3)
                    .map(|a| (r[i + a] - pull * c.normal[a]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert!(
                    tangential < 1e-9 * fmax,
                    "node {} sheared: {tangential}",
                    c.node
                );
            }
            if on {
                assert!(gap.abs() < 1e-12 * umax, "node {} gap {gap}", c.node);
                assert!(pull <= 1e-9 * fmax, "node {} pulled: {pull}", c.node);
            } else {
                assert!(
                    gap >= -1e-12 * umax,
                    "node {} inside the head: {gap}",
                    c.node
                );
                assert!(
                    pull.abs() < 1e-9 * fmax,
                    "free node {} loaded: {pull}",
                    c.node
                );
            }
        }
    }
}

#[test]
fn rigid_heads_default_curve_is_reproducible() {
    let mut sc = Scenario::canonical();
    sc.marshall.boundary = marshall::Boundary::RigidHeads;
    let a = pipeline::simulate(&sc).unwrap();
    let b = pipeline::simulate(&sc).unwrap();
    let bits = |c: &marshall::run::Curve| c.f_top.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.curve), bits(&b.curve));
    eprintln!(
        "rigid heads, default: F(3.8) = {:.4} kN, angle {:.3} deg, contacts {:?}",
        a.summary.force_at_3_8mm_kn.unwrap_or(f64::NAN),
        a.summary.tangent_angle_deg,
        a.summary.head_contacts
    );
}

/// Contact entry inside a step is resolved at the step's end, so the rigid
/// heads' curve converges with the step (first order); the default 190 steps
/// lie within 0.2 % of 760 steps and the force rises monotonically with
/// refinement.
#[test]
fn rigid_heads_converge_with_the_step() {
    let mut sc = Scenario::canonical();
    sc.marshall.boundary = marshall::Boundary::RigidHeads;
    let (_, built) = asphalt_dem::pipeline::specimen_and_network(&sc).unwrap();
    let mut f = Vec::new();
    for steps in [95, 190, 380, 760] {
        sc.marshall.steps = steps;
        f.push(
            pipeline::simulate_on(&sc, built.clone())
                .unwrap()
                .summary
                .force_at_3_8mm_kn
                .unwrap_or(f64::NAN),
        );
    }
    eprintln!("F(3.8 mm) at 95/190/380/760 steps: {f:?}");
    assert!(f.windows(2).all(|w| w[0] < w[1]));
    assert!(rel(f[1], f[3]) < 2e-3, "{}", rel(f[1], f[3]));
}
