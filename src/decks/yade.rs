//! YADE deck (tested with Debian's yade 2023.02a): a fixed Python script
//! `run.py` that reads the numbers of `network.json` (nodes, radii, bonds with
//! k_n, head ids, u, tolerance) — the script holds no scenario text at all.
//! Spheres of `CohFrictMat` are joined by `createInteraction` (no collider);
//! each bond gets its k_n, ks = 0, no moments, unbreakable adhesion, and its
//! rest length fixed by setting `unp` to the initial penetration depth. The
//! head spheres are blocked (the upper ones moved by −u first); a damped
//! NewtonIntegrator relaxes the rest with O.dt = 0.2 √(m / Σk) computed here
//! (PWaveTimeStep ignores a hand-set kn) until `unbalancedForce()` is below
//! the tolerance. Run by hand: `yade -n -x run.py` (exit 0 converged, 3 not).

use super::{LoadCase, f};
use std::fmt::Write;

/// Unbalanced-force tolerance of the dynamic relaxation.
pub const UNBALANCED_TOL: f64 = 1e-9;

/// Unbalanced-force tolerance of the frictionless-heads relaxation: the
/// comparison's own tolerances are 1e-3 and above there (extrapolation and
/// small-strain difference), and each decade below this costs YADE minutes.
pub const HEADS_UNBALANCED_TOL: f64 = 1e-7;

/// `network.json`: numbers and ids only.
pub fn network_json(c: &LoadCase) -> String {
    let net = &c.network;
    let mut s = String::new();
    let _ = write!(
        s,
        "{{\"u\": {}, \"tol\": {}, \"nodes\": [",
        f(c.u),
        f(UNBALANCED_TOL)
    );
    for (k, p) in net.nodes.iter().enumerate() {
        let _ = write!(
            s,
            "{}[{}, {}, {}]",
            if k > 0 { ", " } else { "" },
            f(p[0]),
            f(p[1]),
            f(p[2])
        );
    }
    let _ = write!(s, "], \"radii\": [");
    for (k, r) in net.radii.iter().enumerate() {
        let _ = write!(s, "{}{}", if k > 0 { ", " } else { "" }, f(*r));
    }
    let _ = write!(s, "], \"bonds\": [");
    for (k, e) in net.elements.iter().enumerate() {
        let _ = write!(
            s,
            "{}[{}, {}, {}]",
            if k > 0 { ", " } else { "" },
            e.i,
            e.j,
            f(e.k_n)
        );
    }
    let ids = |v: &[u32]| {
        v.iter()
            .map(|i| i.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (h, strained) = c.affine.clone().unwrap_or(([[0.0; 3]; 3], Vec::new()));
    let hs: Vec<String> = h
        .iter()
        .map(|r| format!("[{}, {}, {}]", f(r[0]), f(r[1]), f(r[2])))
        .collect();
    let _ = write!(
        s,
        "], \"top\": [{}], \"bottom\": [{}], \"gradient\": [{}], \"strained\": [{}]}}",
        ids(&c.top),
        ids(&c.bottom),
        hs.join(", "),
        ids(&strained)
    );
    s
}

/// `network.json` of a loading curve: [`network_json`] plus `curve`, one
/// `[u, [[k_n, rest length], …]]` per increment (the same increments as the
/// LAMMPS curve deck, [`super::lammps::Increment`]).
pub fn curve_json(c: &LoadCase, increments: &[super::lammps::Increment]) -> String {
    let mut s = network_json(c);
    s.pop();
    let _ = write!(s, ", \"curve\": [");
    for (k, inc) in increments.iter().enumerate() {
        let _ = write!(s, "{}[{}, [", if k > 0 { ", " } else { "" }, f(inc.u));
        for (b, p) in inc.springs.iter().enumerate() {
            let _ = write!(
                s,
                "{}[{}, {}]",
                if b > 0 { ", " } else { "" },
                f(p[0]),
                f(p[1])
            );
        }
        let _ = write!(s, "]]");
    }
    let _ = write!(s, "]}}");
    s
}

/// `network.json` of frictionless rigid heads ([`super::HeadsDeck`]):
/// [`network_json`] with nothing held plus `heads`: the wall stiffness, the
/// increments and per candidate `[head, node, q, n]` — the plane tangent to
/// the head at seating, through q = x + (r + g) n with the candidate's
/// normal n and gap g (seated particles: g = 0, so the plane touches them
/// whatever their seating offset), the heads' axes `centre_z` at u = 0, and `starts`: the positions each
/// increment starts from (as [`super::HeadsDeck::starts`]).
pub fn heads_json(d: &super::HeadsDeck) -> String {
    let free = LoadCase {
        top: Vec::new(),
        bottom: Vec::new(),
        u: 0.0,
        ..d.case.clone()
    };
    let net = &d.case.network;
    let mut s = network_json(&free);
    s.pop();
    let _ = write!(
        s,
        ", \"heads\": {{\"kw\": {}, \"tol\": {}, \"centre_z\": [{}, {}], \"increments\": [",
        f(d.k_wall),
        f(HEADS_UNBALANCED_TOL),
        f(d.heads.centre_z[0]),
        f(d.heads.centre_z[1])
    );
    for (k, u) in d.increments.iter().enumerate() {
        let _ = write!(s, "{}{}", if k > 0 { ", " } else { "" }, f(*u));
    }
    let _ = write!(s, "], \"facets\": [");
    let mut first = true;
    for (head, cs) in [&d.heads.top, &d.heads.bottom].into_iter().enumerate() {
        for c in cs.iter() {
            let i = c.node as usize;
            let (x, r) = (net.nodes[i], net.radii[i]);
            let q = [0, 1, 2].map(|a| x[a] + (r + c.gap) * c.normal[a]);
            let _ = write!(
                s,
                "{}[{head}, {}, [{}, {}, {}], [{}, {}, {}]]",
                if first { "" } else { ", " },
                c.node,
                f(q[0]),
                f(q[1]),
                f(q[2]),
                f(c.normal[0]),
                f(c.normal[1]),
                f(c.normal[2])
            );
            first = false;
        }
    }
    let _ = write!(s, "], \"starts\": [");
    for (k, start) in d.starts.iter().enumerate() {
        let _ = write!(s, "{}[", if k > 0 { ", " } else { "" });
        for (i, p) in start.iter().enumerate() {
            let _ = write!(
                s,
                "{}[{}, {}, {}]",
                if i > 0 { ", " } else { "" },
                f(p[0]),
                f(p[1]),
                f(p[2])
            );
        }
        let _ = write!(s, "]");
    }
    let _ = write!(s, "]}}}}");
    s
}

/// Unbalanced-force tolerance of each increment's relaxation in the
/// failure curve: breaking is decided during the relaxation (the fragile
/// law acts at every step), so this sets how near equilibrium each bond's
/// force is when it is compared with its strength.
pub const FAILURE_UNBALANCED_TOL: f64 = 1e-7;

/// `network.json` of a brittle failure curve (issue 14): [`network_json`]
/// (the case's u should be 0: the increments move the head) plus `failure`:
/// each bond's strength f_t (N, its `normalAdhesion` with `fragile`), the
/// upper head's displacement after each increment (m) and the tolerance.
pub fn failure_json(c: &LoadCase, strengths: &[f64], increments: &[f64]) -> String {
    let mut s = network_json(c);
    s.pop();
    let list = |v: &[f64]| v.iter().map(|x| f(*x)).collect::<Vec<_>>().join(", ");
    let _ = write!(
        s,
        ", \"failure\": {{\"tol\": {}, \"strengths\": [{}], \"increments\": [{}]}}}}",
        f(FAILURE_UNBALANCED_TOL),
        list(strengths),
        list(increments)
    );
    s
}

/// The fixed script `run.py`.
pub const RUN_PY: &str = r#"# asphalt-dem: quasi-static network step in YADE. Reads network.json; no other input.
import json, math, sys
from yade import O, utils
from yade.wrapper import (CohFrictMat, ForceResetter, FrictMat, InteractionLoop, Ig2_Facet_Sphere_ScGeom,
                          Ig2_Sphere_Sphere_ScGeom6D, Ip2_CohFrictMat_CohFrictMat_CohFrictPhys,
                          Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom6D_CohFrictPhys_CohesionMoment,
                          Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator, PyRunner)
from yade import Quaternion, Vector3

d = json.load(open('network.json'))
O.reset()
mat = O.materials.append(CohFrictMat(young=1e9, poisson=0.3, density=2650.0, frictionAngle=0.0,
                                     isCohesive=True, normalCohesion=1e300, shearCohesion=1e300,
                                     momentRotationLaw=False))
for p, r in zip(d['nodes'], d['radii']):
    b = utils.sphere(tuple(p), r, material=mat)
    b.state.blockedDOFs = 'XYZ'
    O.bodies.append(b)
# Bonds: ScGeom6D + CohFrictPhys. Frictionless heads (a 'heads' section):
# sphere-facet ScGeom + FrictPhys, unilateral (CundallStrack, kept when open).
O.engines = [ForceResetter(),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D(), Ig2_Facet_Sphere_ScGeom()],
                             [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(), Ip2_FrictMat_FrictMat_FrictPhys()],
                             [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(),
                              Law2_ScGeom_FrictPhys_CundallStrack(neverErase=True)]),
             NewtonIntegrator(damping=0.7, gravity=(0, 0, 0))]
ksum = [0.0] * len(d['nodes'])
for i, j, kn in d['bonds']:
    inter = utils.createInteraction(int(i), int(j))
    inter.phys.kn = kn
    inter.phys.ks = 0.0
    inter.phys.kr = 0.0
    inter.phys.ktw = 0.0
    inter.phys.normalAdhesion = 1e300
    inter.phys.shearAdhesion = 1e300
    inter.phys.cohesionBroken = False
    inter.phys.unp = inter.geom.penetrationDepth
    ksum[int(i)] += kn
    ksum[int(j)] += kn
for i in d['top'] + d['bottom']:
    O.bodies[i].state.blockedDOFs = 'xyzXYZ'
for i in d['top']:
    O.bodies[i].state.pos = O.bodies[i].state.pos + (0.0, 0.0, -d['u'])
for i in d['strained']:
    b = O.bodies[i]
    b.state.blockedDOFs = 'xyzXYZ'
    x = b.state.pos
    h = d['gradient']
    b.state.pos = x + tuple(h[r][0] * x[0] + h[r][1] * x[1] + h[r][2] * x[2] for r in range(3))
curve = d.get('curve', [])
if curve:
    # The time step from each bond's stiffest spring along the curve.
    ksum = [0.0] * len(d['nodes'])
    for b, (i, j, kn) in enumerate(d['bonds']):
        kmax = max([kn] + [springs[b][0] for u, springs in curve])
        ksum[int(i)] += kmax
        ksum[int(j)] += kmax
heads = d.get('heads')
contacts = []
seat = []
if heads:
    # Frictionless rigid heads: per candidate a fixed facet in the plane
    # tangent to its head at seating (no collider: it acts on that particle
    # only). createInteraction needs an overlap, so the facet is brought to
    # half a radius from the centre and put back. The candidate's mass is scaled by
    # (k + kw)/k, which keeps the time step of the network (a quasi-static
    # answer does not depend on masses).
    fm = O.materials.append(FrictMat(young=1e9, poisson=0.3, density=2650.0, frictionAngle=0.0))
    kw = heads['kw']
    for head, node, q, n in heads['facets']:
        q = Vector3(*q)
        n = Vector3(*n)
        t1 = Vector3(0.0, 1.0, 0.0)
        t2 = n.cross(t1)
        r = O.bodies[node].shape.radius
        verts = [q + 2.0 * r * (t2 * math.cos(a) + t1 * math.sin(a)) for a in (0.0, 2.0 * math.pi / 3, 4.0 * math.pi / 3)]
        fid = O.bodies.append(utils.facet(verts, material=fm, fixed=True))
        shift = (q - O.bodies[node].state.pos).dot(n) - 0.5 * r
        O.bodies[fid].state.pos = O.bodies[fid].state.pos - shift * n
        inter = utils.createInteraction(node, fid)
        O.bodies[fid].state.pos = O.bodies[fid].state.pos + shift * n
        inter.phys.kn = kw
        inter.phys.ks = 0.0
        b = O.bodies[node]
        b.state.mass = b.state.mass * (ksum[node] + kw) / max(ksum[node], 1e-300)
        contacts.append((head, node, fid, O.bodies[fid].state.pos))
        axis = Vector3(0.0, q[1], heads['centre_z'][head])
        seat.append((head, node, fid, n, (q - axis).dot(n)))

def reseat(u):
    # The heads are cylinders about axes parallel to y through (0, z_c): a
    # fixed tangent plane is the cylinder only to first order in the
    # particle's slide s along it (it misses it by s^2/2rho), and the
    # frictionless specimen rolls in the heads (slides of ~2.6 u here, misses
    # comparable to the penalty penetrations), so before each relaxation
    # chunk every facet is laid tangent to its (moved) cylinder at its
    # particle, keeping its distance from the axis: at equilibrium this is
    # the cylinder law.
    for head, node, fid, n0, d0 in seat:
        axis = Vector3(0.0, 0.0, heads['centre_z'][head] - (u if head == 0 else 0.0))
        c = O.bodies[node].state.pos
        v = Vector3(c[0] - axis[0], 0.0, c[2] - axis[2])
        n = v / v.norm()
        ori = Quaternion((1, 0, 0), 0)
        ori.setFromTwoVectors(n0, n)
        st = O.bodies[fid].state
        st.ori = ori
        st.pos = axis + d0 * n + Vector3(0.0, c[1], 0.0)
spheres = [b for b in O.bodies if b.id < len(d['nodes'])]
# The time step from each sphere's mass and stiffness (a candidate's wall
# included: with its scaled mass it gives the same step as without both).
kwall = [0.0] * len(d['nodes'])
for head, node, fid, n, d0 in seat:
    kwall[node] = heads['kw']
O.dt = 0.2 * min(math.sqrt(b.state.mass / max(ksum[b.id] + kwall[b.id], 1e-300)) for b in spheres)

tol = heads['tol'] if heads else d['tol']

def relax(u=None):
    for chunk in range(4000):
        if u is not None and seat:
            reseat(u)
        O.run(500, True)
        if utils.unbalancedForce() < tol:
            return True
    return False

fail = d.get('failure')
if fail:
    # Brittle bonds (issue 14): each CohFrictPhys gets its strength as
    # normalAdhesion and fragile = True, so YADE's own law removes the bond
    # the step its tension exceeds it (no collider: it never comes back).
    # Every iteration a PyRunner counts the real interactions and, when that
    # falls, prints which bonds went: ASPHALT_DEM_BROKEN k iteration bond.
    tol = fail['tol']
    pairs = [(int(i), int(j)) for i, j, kn in d['bonds']]
    for b, (i, j) in enumerate(pairs):
        ph = O.interactions[i, j].phys
        ph.normalAdhesion = fail['strengths'][b]
        ph.fragile = True
    alive = set(range(len(pairs)))
    state = {'step': 0, 'real': O.interactions.countReal()}

    def bonded(i, j):
        try:
            return O.interactions[i, j].isReal
        except Exception:
            return False

    def watch():
        n = O.interactions.countReal()
        if n != state['real']:
            for b in sorted(alive):
                if not bonded(*pairs[b]):
                    alive.discard(b)
                    print('ASPHALT_DEM_BROKEN %d %d %d' % (state['step'], O.iter, b))
            state['real'] = n
    # Every 20 iterations: at equilibrium (unbalanced force below tol) the
    # relaxation pauses (O.run(..., True) returns; short O.run chunks cost
    # more in their start and stop than in their steps here).
    def settled():
        if utils.unbalancedForce() < tol:
            state['settled'] = True
            O.pause()
    O.engines = O.engines + [PyRunner(iterPeriod=1, command='watch()'),
                             PyRunner(iterPeriod=20, command='settled()')]

    def relax_failure():
        state['settled'] = False
        O.run(2000000, True)
        return state['settled']
    held = set(d['top'] + d['bottom'] + d['strained'])
    start = {i: Vector3(O.bodies[i].state.pos) for i in d['top']}
    # The driven and the held heads' mean heights (an affine field between them).
    zd = sum(O.bodies[i].state.pos[2] for i in d['top']) / len(d['top'])
    zh = sum(O.bodies[i].state.pos[2] for i in d['bottom']) / len(d['bottom'])
    z0 = [b.state.pos[2] for b in spheres]
    prev = [Vector3(b.state.pos) for b in spheres]
    uprev, duprev, broke = 0.0, 0.0, True
    converged = True
    for step, u in enumerate(fail['increments']):
        state['step'] = step + 1
        cur = [Vector3(b.state.pos) for b in spheres]
        # Predictor. After an increment without a break: the free spheres
        # extrapolated along it (the equilibrium of a linear network is
        # linear in u). After a break (and at the first increment): the
        # last equilibrium plus the affine field of the head's move (an
        # extrapolated break would throw the spheres past their new
        # equilibrium and break bonds that statically hold).
        for b in spheres:
            if b.id in held:
                continue
            if not broke and duprev > 0.0:
                a = (u - uprev) / duprev
                b.state.pos = cur[b.id] + a * (cur[b.id] - prev[b.id])
            else:
                dz = -(u - uprev) * (z0[b.id] - zh) / (zd - zh)
                b.state.pos = cur[b.id] + Vector3(0.0, 0.0, dz)
        intact = len(alive)
        for b in spheres:
            b.state.vel = Vector3(0.0, 0.0, 0.0)
        for i in d['top']:
            O.bodies[i].state.pos = start[i] + Vector3(0.0, 0.0, -u)
        ok = relax_failure()
        converged = converged and ok
        top = sum(O.forces.f(i)[2] for i in d['top'])
        bottom = sum(O.forces.f(i)[2] for i in d['bottom'])
        print('ASPHALT_DEM_STEP %d %.17g %.17g %d %.17g %d' % (step + 1, top, bottom, len(alive), utils.unbalancedForce(), ok))
        sys.stdout.flush()
        prev, uprev, duprev, broke = cur, u, u - uprev, len(alive) < intact
elif heads:
    converged = True
    for step, u in enumerate(heads['increments']):
        for head, node, fid, pos in contacts:
            if head == 0:
                O.bodies[fid].state.pos = pos + (0.0, 0.0, -u)
        if step < len(heads['starts']):
            for b, p in zip(spheres, heads['starts'][step]):
                b.state.pos = Vector3(*p)
                b.state.vel = Vector3(0.0, 0.0, 0.0)
        ok = relax(u)
        converged = converged and ok
        top = sum(O.forces.f(fid)[2] for head, node, fid, pos in contacts if head == 0)
        bottom = -sum(O.forces.f(fid)[2] for head, node, fid, pos in contacts if head == 1)
        count = [0, 0]
        for head, node, fid, pos in contacts:
            if O.interactions[node, fid].geom.penetrationDepth > 1e-9 * u:
                count[head] += 1
        print('ASPHALT_DEM_HEADS %d %.17g %.17g %d %d %.17g %d' % (step + 1, top, bottom, count[0], count[1], utils.unbalancedForce(), ok))
elif curve:
    # A loading curve: per increment, each bond's spring (stiffness, rest
    # length through unp = r_i + r_j - l0), the upper head moved to -u, relax.
    start = {i: O.bodies[i].state.pos + (0.0, 0.0, d['u']) for i in d['top']}
    converged = True
    for step, (u, springs) in enumerate(curve):
        for (i, j, kn), (k, l0) in zip(d['bonds'], springs):
            ph = O.interactions[int(i), int(j)].phys
            ph.kn = k
            ph.unp = O.bodies[int(i)].shape.radius + O.bodies[int(j)].shape.radius - l0
        for i in d['top']:
            O.bodies[i].state.pos = start[i] + (0.0, 0.0, -u)
        ok = relax()
        converged = converged and ok
        top = sum(O.forces.f(i)[2] for i in d['top'])
        bottom = sum(O.forces.f(i)[2] for i in d['bottom'])
        print('ASPHALT_DEM_STEP %d %.17g %.17g %.17g %d' % (step + 1, top, bottom, utils.unbalancedForce(), ok))
else:
    converged = relax()
if not heads and not fail:
    top = sum(O.forces.f(i)[2] for i in d['top'])
    bottom = sum(O.forces.f(i)[2] for i in d['bottom'])
print('ASPHALT_DEM_ITERATIONS %d' % O.iter)
print('ASPHALT_DEM_UNBALANCED %.17g' % utils.unbalancedForce())
print('ASPHALT_DEM_REACTION_TOP_Z %.17g' % top)
print('ASPHALT_DEM_REACTION_BOTTOM_Z %.17g' % bottom)
with open('final_positions.txt', 'w') as out:
    for b in spheres:
        out.write('%d %.17g %.17g %.17g\n' % (b.id, b.state.pos[0], b.state.pos[1], b.state.pos[2]))
sys.stdout.flush()
sys.exit(0 if converged else 3)
"#;
