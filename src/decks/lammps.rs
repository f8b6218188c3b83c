//! LAMMPS deck (tested with Debian's "29 Sep 2021 - Update 2"): `atom_style
//! hybrid bond sphere` (each atom carries its particle's diameter; the
//! density, 2650 kg/m³, only sets masses, which a minimisation does not
//! use), `bond_style harmonic` with one bond type per element (harmonic
//! energy is K (r − r0)², so K = k_n / 2, and r0 is per type), `special_bonds
//! lj/coul 0 1 1` and `bond_style` before `read_data`, `pair_style none`,
//! `boundary s s s` (shrink-wrapped: any displacement holds),
//! `comm_modify cutoff` above the longest element (MPI runs otherwise lose
//! bond atoms). The upper head is applied with `displace_atoms` (a `fix move`
//! is ignored by `minimize`), both heads are held by `fix setforce 0 0 0`,
//! and the reaction is the setforce fix's global vector (the force on the
//! group before it is zeroed). `min_style hftn` converges to ~1e-11
//! relative. Run by hand: `lmp -in in.network` (or `mpirun -np 2 lmp -in in.network`).

use super::{LoadCase, f};
use std::fmt::Write;

/// Force tolerance of the minimisation, N, for the paper's specimen: above
/// the round-off floor of the force norm there (~1e-11 N).
pub const FTOL: f64 = 1e-10;

/// The minimisation's force tolerance for a load case, N: [`FTOL`] scaled
/// with the round-off floor of the force two-norm, which grows with the
/// largest element force k_max |u| (per newton beyond 1 N) and with the
/// square root of the atom count (beyond the paper's 1012). The paper's
/// specimen keeps 1e-10 N (k_max |u| = 0.71 N); the 1 mm graded preset
/// (k_max |u| = 5.2 N, 21 684 atoms) gets 2.4e-9 N, where hftn's trust
/// region stops at a force norm of 8.1e-10 N.
pub fn force_tolerance(c: &LoadCase) -> f64 {
    let kmax = c.network.elements.iter().map(|e| e.k_n).fold(0.0, f64::max);
    tolerance(c, kmax, c.u)
}

/// [`FTOL`] × max(1, k_max |u|) × [`atoms_factor`], N.
fn tolerance(c: &LoadCase, kmax: f64, u: f64) -> f64 {
    FTOL * (kmax * u.abs()).max(1.0) * atoms_factor(c)
}

/// Particle density in the data file, kg/m³ (granite; masses play no part
/// in a minimisation).
pub const PARTICLE_DENSITY: f64 = 2650.0;

/// The data file `network.data`.
pub fn data_file(c: &LoadCase) -> String {
    let net = &c.network;
    let mut s = String::new();
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in &net.nodes {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    let _ = writeln!(
        s,
        "LAMMPS data file written by asphalt-dem (connection-element network)"
    );
    let _ = writeln!(s);
    let _ = writeln!(s, "{} atoms", net.nodes.len());
    let _ = writeln!(s, "{} bonds", net.elements.len());
    let _ = writeln!(s, "1 atom types");
    let _ = writeln!(s, "{} bond types", net.elements.len());
    let _ = writeln!(s);
    for (a, name) in ["x", "y", "z"].iter().enumerate() {
        let m = 0.1 * (hi[a] - lo[a]) + 1e-3;
        let _ = writeln!(s, "{} {} {name}lo {name}hi", f(lo[a] - m), f(hi[a] + m));
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "Masses");
    let _ = writeln!(s);
    let _ = writeln!(s, "1 1.0");
    let _ = writeln!(s);
    let _ = writeln!(s, "Bond Coeffs # harmonic");
    let _ = writeln!(s);
    for (k, e) in net.elements.iter().enumerate() {
        let _ = writeln!(s, "{} {} {}", k + 1, f(0.5 * e.k_n), f(e.length));
    }
    let _ = writeln!(s);
    // atom_style hybrid bond sphere: id type x y z molecule diameter density.
    let _ = writeln!(s, "Atoms # hybrid");
    let _ = writeln!(s);
    for (i, (p, r)) in net.nodes.iter().zip(&net.radii).enumerate() {
        let _ = writeln!(
            s,
            "{} 1 {} {} {} 1 {} {}",
            i + 1,
            f(p[0]),
            f(p[1]),
            f(p[2]),
            f(2.0 * r),
            f(PARTICLE_DENSITY)
        );
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "Bonds");
    let _ = writeln!(s);
    for (k, e) in net.elements.iter().enumerate() {
        let _ = writeln!(s, "{} {} {} {}", k + 1, k + 1, e.i + 1, e.j + 1);
    }
    s
}

fn id_list(ids: &[u32]) -> String {
    ids.iter()
        .map(|i| (i + 1).to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The input script `in.network`.
pub fn input_script(c: &LoadCase) -> String {
    let mut s = preamble(c, "quasi-static diametral compression, one load step");
    let _ = writeln!(s, "displace_atoms top move 0 0 {} units box", f(-c.u));
    fixes_and_minimiser(&mut s, c);
    let _ = writeln!(s, "minimize 0.0 {} 100000 1000000", f(force_tolerance(c)));
    reactions(&mut s);
    let _ = writeln!(s, "print \"ASPHALT_DEM_REACTION_TOP_Z ${{sftz}}\"");
    let _ = writeln!(s, "print \"ASPHALT_DEM_REACTION_BOTTOM_Z ${{sfbz}}\"");
    final_dump(&mut s);
    s
}

/// One increment of a loading curve: the upper head's total displacement
/// (m, downwards) and every bond's spring (stiffness N/m, rest length m).
#[derive(Debug, Clone, PartialEq)]
pub struct Increment {
    /// Head displacement after the increment, m.
    pub u: f64,
    /// Per element: [k_n, rest length].
    pub springs: Vec<[f64; 2]>,
}

/// The input script of a loading curve: per increment, the bonds whose
/// spring changed get new `bond_coeff` (K = k/2, r0), the upper head moves
/// by the increment (`displace_atoms`), a minimisation to the force
/// tolerance at that size, and a line `ASPHALT_DEM_STEP k F_top F_bottom`.
pub fn curve_script(c: &LoadCase, increments: &[Increment]) -> String {
    let mut s = preamble(
        c,
        &format!(
            "quasi-static diametral compression, {} increments",
            increments.len()
        ),
    );
    fixes_and_minimiser(&mut s, c);
    reactions(&mut s);
    let mut u_prev = 0.0;
    let mut prev: Vec<[f64; 2]> = c
        .network
        .elements
        .iter()
        .map(|e| [e.k_n, e.length])
        .collect();
    for (k, inc) in increments.iter().enumerate() {
        let _ = writeln!(s, "# increment {}: u = {} m", k + 1, f(inc.u));
        for (b, (new, old)) in inc.springs.iter().zip(&prev).enumerate() {
            #[allow(clippy::float_cmp, reason = "an unchanged spring is written once")]
            if new != old {
                let _ = writeln!(s, "bond_coeff {} {} {}", b + 1, f(0.5 * new[0]), f(new[1]));
            }
        }
        let _ = writeln!(
            s,
            "displace_atoms top move 0 0 {} units box",
            f(u_prev - inc.u)
        );
        let kmax = inc.springs.iter().map(|p| p[0]).fold(0.0, f64::max);
        let ftol = tolerance(c, kmax, inc.u);
        let _ = writeln!(s, "minimize 0.0 {} 100000 1000000", f(ftol));
        let _ = writeln!(
            s,
            "print \"ASPHALT_DEM_STEP {} ${{sftz}} ${{sfbz}}\"",
            k + 1
        );
        u_prev = inc.u;
        prev.clone_from(&inc.springs);
    }
    let _ = writeln!(s, "print \"ASPHALT_DEM_REACTION_TOP_Z ${{sftz}}\"");
    let _ = writeln!(s, "print \"ASPHALT_DEM_REACTION_BOTTOM_Z ${{sfbz}}\"");
    final_dump(&mut s);
    s
}

/// The input script of a brittle failure curve (issue 14): per element e a
/// `fix bond/break` on its own bond type with the breaking distance
/// `rmax[e]` (r0 + f_t/k: harmonic force 2K(r − r0) = k(r − r0) reaches the
/// strength f_t there); per increment the upper head moves to `increments[k]`
/// (m, downwards), then a cascade at that displacement: minimise (hftn, force
/// tolerance `ftol` N), `run 1` with no integrator (the atoms stay where the
/// minimiser left them; `fix bond/break` looks at every bond of its type at
/// that equilibrium and removes it beyond `rmax`), and while bonds went,
/// `ASPHALT_DEM_BROKEN k step` and the surviving bond types (`broken_k_step.txt`,
/// a `write_dump local` of `property/local btype`), then again. After the
/// cascade: `ASPHALT_DEM_STEP k F_top F_bottom bonds`. Breaking is only ever
/// checked at an equilibrium: the zero-rate limit of damped dynamics.
pub fn failure_script(c: &LoadCase, rmax: &[f64], increments: &[f64], ftol: f64) -> String {
    let mut s = preamble(
        c,
        &format!(
            "brittle bond failure, quasi-static, {} increments",
            increments.len()
        ),
    );
    // fix bond/break rebuilds the special lists of a broken bond's atoms
    // and their neighbours past the room read_data leaves (this LAMMPS then
    // corrupts its heap: a crash in a later minimisation or at exit). The
    // room added: the most atoms within three bonds of one atom (what a
    // list of 1-2, 1-3 and 1-4 neighbours can hold), i.e. twice LAMMPS' own.
    s = s.replace(
        "read_data network.data\n",
        &format!(
            "read_data network.data extra/special/per/atom {}\n",
            three_bond_neighbours(c)
        ),
    );
    fixes_and_minimiser(&mut s, c);
    reactions(&mut s);
    for (e, r) in rmax.iter().enumerate() {
        let _ = writeln!(s, "fix break{} all bond/break 1 {} {}", e + 1, e + 1, f(*r));
    }
    // The reduce makes the property/local compute current after each run
    // (thermo invokes it), which write_dump requires.
    let _ = writeln!(s, "compute btype all property/local btype");
    let _ = writeln!(s, "compute btsum all reduce sum c_btype");
    let _ = writeln!(s, "thermo_style custom step pe fnorm bonds c_btsum");
    let _ = writeln!(s, "thermo_modify norm no");
    let _ = writeln!(s, "variable nb equal bonds");
    let _ = writeln!(s, "variable nbprev equal {}", rmax.len());
    let mut u_prev = 0.0;
    for (k, u) in increments.iter().enumerate() {
        let k = k + 1;
        let _ = writeln!(s, "# increment {k}: u = {} m", f(*u));
        let _ = writeln!(s, "displace_atoms top move 0 0 {} units box", f(u_prev - u));
        let _ = writeln!(s, "label cascade{k}");
        let _ = writeln!(s, "minimize 0.0 {} 100000 1000000", f(ftol));
        let _ = writeln!(s, "run 1");
        let _ = writeln!(
            s,
            "if \"${{nb}} < ${{nbprev}}\" then \"print 'ASPHALT_DEM_BROKEN {k} $(step)'\" \"write_dump all local broken_{k}_$(step).txt c_btype\" \"variable nbprev equal ${{nb}}\" \"jump SELF cascade{k}\""
        );
        let _ = writeln!(
            s,
            "print \"ASPHALT_DEM_STEP {k} ${{sftz}} ${{sfbz}} ${{nb}}\""
        );
        u_prev = *u;
    }
    let _ = writeln!(s, "print \"ASPHALT_DEM_REACTION_TOP_Z ${{sftz}}\"");
    let _ = writeln!(s, "print \"ASPHALT_DEM_REACTION_BOTTOM_Z ${{sfbz}}\"");
    final_dump(&mut s);
    s
}

/// The most atoms within three bonds of one atom (breadth-first).
fn three_bond_neighbours(c: &LoadCase) -> usize {
    let n = c.network.nodes.len();
    let mut adj = vec![Vec::new(); n];
    for e in &c.network.elements {
        adj[e.i as usize].push(e.j as usize);
        adj[e.j as usize].push(e.i as usize);
    }
    let mut seen = vec![usize::MAX; n];
    let mut most = 0;
    for a in 0..n {
        seen[a] = a;
        let mut front = vec![a];
        let mut count = 0;
        for _ in 0..3 {
            let mut next = Vec::new();
            for &v in &front {
                for &w in &adj[v] {
                    if seen[w] != a {
                        seen[w] = a;
                        next.push(w);
                    }
                }
            }
            count += next.len();
            front = next;
        }
        most = most.max(count);
    }
    most.max(1)
}

/// The input script of frictionless rigid heads ([`super::HeadsDeck`]).
///
/// Each head is a cylinder of radius R_h about an axis parallel to y through
/// (0, z_c): the upper one at z_c(u) = z_c0 − u. A candidate at distance
/// ρ_c from the axis penetrates it by p = r + o − (R_h − ρ_c) (o: the
/// seating offset, [`super::HeadsDeck::offsets`], a per-atom property) and
/// gets the frictionless force k_w p⁺ along −(x, 0, z − z_c)/ρ_c with the
/// energy ½ k_w p⁺². The law is written with `fix addforce` on atom-style
/// variables (with `energy` and `fix_modify energy yes`, so `minimize` sees
/// it), not with `fix wall/region`: in this LAMMPS (29 Sep 2021) that fix's
/// energy is computed once and then frozen (fixed upstream in PR #3953,
/// 2023), and hftn and cg stop at once ("trust region too small", "linesearch
/// alpha is zero"). Nothing is held. Minimiser: FIRE (force-based; hftn
/// and cg crawl here: the penalty contacts switch on and off along the way
/// and the frictionless specimen has a soft rolling mode), the time step
/// from the network (0.1 √(m/Σk) per atom) with each candidate's mass scaled
/// by (Σk + k_w)/Σk, so the wall does not shrink it (masses play no part in
/// the equilibrium). Per increment: every atom placed at
/// [`super::HeadsDeck::starts`] (when given), the axis moved, a minimisation
/// to a force norm of 1e-6 of the head force, and `ASPHALT_DEM_HEADS k
/// F_top F_bottom n_top n_bottom` (forces the heads apply, compression
/// positive; particles penetrating by more than 1e-9 u).
pub fn heads_script(d: &super::HeadsDeck) -> String {
    let c = &d.case;
    let mut s = preamble(
        c,
        &format!(
            "frictionless rigid heads, {} increments, wall stiffness {} N/m",
            d.increments.len(),
            f(d.k_wall)
        ),
    );
    let _ = writeln!(s, "fix offsets all property/atom d_off");
    for (node, _, o) in d.offsets() {
        if o < 0.0 {
            let _ = writeln!(s, "set atom {} d_off {}", node + 1, f(o));
        }
    }
    // Atom-style variables read per-atom values through computes here.
    let _ = writeln!(s, "compute rad all property/atom radius");
    let _ = writeln!(s, "compute off all property/atom d_off");
    let _ = writeln!(s, "variable R equal {}", f(d.heads.radius));
    let _ = writeln!(s, "variable kw equal {}", f(d.k_wall));
    let _ = writeln!(s, "variable ut equal 0.0");
    let _ = writeln!(s, "variable thr equal 0.0");
    let _ = writeln!(s, "variable zt equal {}-v_ut", f(d.heads.centre_z[0]));
    let _ = writeln!(s, "variable zb equal {}", f(d.heads.centre_z[1]));
    for (h, group) in [("t", "top"), ("b", "bottom")] {
        let _ = writeln!(s, "variable d{h} atom sqrt(x*x+(z-v_z{h})^2)");
        let _ = writeln!(s, "variable p{h} atom c_rad+c_off-(v_R-v_d{h})");
        let _ = writeln!(s, "variable q{h} atom (v_p{h}>0)*v_p{h}");
        let _ = writeln!(s, "variable fx{h} atom -v_kw*v_q{h}*x/v_d{h}");
        let _ = writeln!(s, "variable fz{h} atom -v_kw*v_q{h}*(z-v_z{h})/v_d{h}");
        let _ = writeln!(s, "variable e{h} atom 0.5*v_kw*v_q{h}*v_q{h}");
        let _ = writeln!(s, "variable n{h} atom v_p{h}>v_thr");
        let _ = writeln!(
            s,
            "fix head{h} {group} addforce v_fx{h} 0.0 v_fz{h} energy v_e{h}"
        );
        let _ = writeln!(s, "fix_modify head{h} energy yes");
        let _ = writeln!(s, "compute h{h} {group} reduce sum v_fz{h} v_n{h}");
    }
    // Invoked by thermo at the end of each minimisation (a compute read
    // between runs must be current).
    let _ = writeln!(
        s,
        "thermo_style custom step pe fnorm c_ht[1] c_hb[1] c_ht[2] c_hb[2]"
    );
    let _ = writeln!(s, "thermo_modify norm no");
    let _ = writeln!(s, "variable ftz equal -c_ht[1]");
    let _ = writeln!(s, "variable fbz equal c_hb[1]");
    let _ = writeln!(s, "variable sftz format ftz %.17g");
    let _ = writeln!(s, "variable sfbz format fbz %.17g");
    let _ = writeln!(s, "variable cnt equal c_ht[2]");
    let _ = writeln!(s, "variable cnb equal c_hb[2]");
    // Mass scaling of the candidates and the time step.
    let net = &c.network;
    let mut ksum = vec![0.0; net.nodes.len()];
    for e in &net.elements {
        ksum[e.i as usize] += e.k_n;
        ksum[e.j as usize] += e.k_n;
    }
    let mass =
        |i: usize| PARTICLE_DENSITY * 4.0 / 3.0 * std::f64::consts::PI * net.radii[i].powi(3);
    for &i in c.top.iter().chain(&c.bottom) {
        let i = i as usize;
        let scaled = mass(i) * (ksum[i] + d.k_wall) / ksum[i].max(f64::MIN_POSITIVE);
        let _ = writeln!(s, "set atom {} mass {}", i + 1, f(scaled));
    }
    let dt = (0..net.nodes.len())
        .map(|i| 0.1 * (mass(i) / ksum[i].max(f64::MIN_POSITIVE)).sqrt())
        .fold(f64::INFINITY, f64::min);
    let _ = writeln!(s, "min_style fire");
    let _ = writeln!(s, "timestep {}", f(dt));
    for (k, &u) in d.increments.iter().enumerate() {
        let _ = writeln!(s, "# increment {}: u = {} m", k + 1, f(u));
        if let Some(start) = d.starts.get(k) {
            for (i, p) in start.iter().enumerate() {
                let _ = writeln!(
                    s,
                    "set atom {} x {} y {} z {}",
                    i + 1,
                    f(p[0]),
                    f(p[1]),
                    f(p[2])
                );
            }
        }
        let _ = writeln!(s, "variable ut equal {}", f(u));
        let _ = writeln!(s, "variable thr equal {}", f(1e-9 * u));
        let ftol = d.force_tolerance.get(k).copied().unwrap_or(FTOL);
        let _ = writeln!(s, "minimize 0.0 {} 1000000 1000000", f(ftol));
        let _ = writeln!(
            s,
            "print \"ASPHALT_DEM_HEADS {} ${{sftz}} ${{sfbz}} ${{cnt}} ${{cnb}}\"",
            k + 1
        );
    }
    let _ = writeln!(s, "print \"ASPHALT_DEM_REACTION_TOP_Z ${{sftz}}\"");
    let _ = writeln!(s, "print \"ASPHALT_DEM_REACTION_BOTTOM_Z ${{sfbz}}\"");
    final_dump(&mut s);
    s
}

/// √(atoms/1012), at least 1: the force norm's round-off floor grows with it.
fn atoms_factor(c: &LoadCase) -> f64 {
    #[allow(clippy::cast_precision_loss, reason = "an atom count, far below 2^52")]
    let atoms = c.network.nodes.len() as f64;
    (atoms / 1012.0).sqrt().max(1.0)
}

fn preamble(c: &LoadCase, what: &str) -> String {
    let longest = c
        .network
        .elements
        .iter()
        .map(|e| e.length)
        .fold(0.0, f64::max);
    let mut s = String::new();
    let _ = writeln!(s, "# asphalt-dem network: {what}");
    let _ = writeln!(s, "units si");
    let _ = writeln!(s, "dimension 3");
    // Shrink-wrapped: the box follows the atoms, so any head displacement
    // holds (a fixed box loses atoms that leave it: "Bond atoms missing").
    let _ = writeln!(s, "boundary s s s");
    let _ = writeln!(s, "atom_style hybrid bond sphere");
    let _ = writeln!(s, "atom_modify map array");
    let _ = writeln!(s, "bond_style harmonic");
    let _ = writeln!(s, "special_bonds lj/coul 0 1 1");
    let _ = writeln!(s, "read_data network.data");
    let _ = writeln!(s, "pair_style none");
    let _ = writeln!(s, "comm_modify cutoff {}", f(2.0 * longest));
    let _ = writeln!(s, "group top id {}", id_list(&c.top));
    let _ = writeln!(s, "group bottom id {}", id_list(&c.bottom));
    s
}

fn fixes_and_minimiser(s: &mut String, c: &LoadCase) {
    let _ = writeln!(s, "fix holdtop top setforce 0.0 0.0 0.0");
    let _ = writeln!(s, "fix holdbottom bottom setforce 0.0 0.0 0.0");
    if let Some((h, ids)) = &c.affine {
        let _ = writeln!(s, "group strained id {}", id_list(ids));
        for (r, name) in ["dx", "dy", "dz"].iter().enumerate() {
            let _ = writeln!(
                s,
                "variable {name} atom {}*x+{}*y+{}*z",
                f(h[r][0]),
                f(h[r][1]),
                f(h[r][2])
            );
        }
        let _ = writeln!(s, "displace_atoms strained move v_dx v_dy v_dz units box");
        let _ = writeln!(s, "fix holdstrained strained setforce 0.0 0.0 0.0");
    }
    let _ = writeln!(s, "thermo_modify norm no");
    let _ = writeln!(s, "min_style hftn");
}

fn reactions(s: &mut String) {
    let _ = writeln!(s, "variable ftx equal f_holdtop[1]");
    let _ = writeln!(s, "variable fty equal f_holdtop[2]");
    let _ = writeln!(s, "variable ftz equal f_holdtop[3]");
    let _ = writeln!(s, "variable fbz equal f_holdbottom[3]");
    let _ = writeln!(s, "variable sftz format ftz %.17g");
    let _ = writeln!(s, "variable sfbz format fbz %.17g");
}

fn final_dump(s: &mut String) {
    let _ = writeln!(
        s,
        "write_dump all custom final.dump id x y z modify sort id format float %.17g"
    );
}
