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

/// The fixed script `run.py`.
pub const RUN_PY: &str = r#"# asphalt-dem: quasi-static network step in YADE. Reads network.json; no other input.
import json, math, sys
from yade import O, utils
from yade.wrapper import (CohFrictMat, ForceResetter, InteractionLoop, Ig2_Sphere_Sphere_ScGeom6D,
                          Ip2_CohFrictMat_CohFrictMat_CohFrictPhys, Law2_ScGeom6D_CohFrictPhys_CohesionMoment,
                          NewtonIntegrator)

d = json.load(open('network.json'))
O.reset()
mat = O.materials.append(CohFrictMat(young=1e9, poisson=0.3, density=2650.0, frictionAngle=0.0,
                                     isCohesive=True, normalCohesion=1e300, shearCohesion=1e300,
                                     momentRotationLaw=False))
for p, r in zip(d['nodes'], d['radii']):
    b = utils.sphere(tuple(p), r, material=mat)
    b.state.blockedDOFs = 'XYZ'
    O.bodies.append(b)
O.engines = [ForceResetter(),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D()], [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys()],
                             [Law2_ScGeom6D_CohFrictPhys_CohesionMoment()]),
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
O.dt = 0.2 * min(math.sqrt(b.state.mass / max(ksum[b.id], 1e-300)) for b in O.bodies)

def relax():
    for chunk in range(4000):
        O.run(500, True)
        if utils.unbalancedForce() < d['tol']:
            return True
    return False

if curve:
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
top = sum(O.forces.f(i)[2] for i in d['top'])
bottom = sum(O.forces.f(i)[2] for i in d['bottom'])
print('ASPHALT_DEM_ITERATIONS %d' % O.iter)
print('ASPHALT_DEM_UNBALANCED %.17g' % utils.unbalancedForce())
print('ASPHALT_DEM_REACTION_TOP_Z %.17g' % top)
print('ASPHALT_DEM_REACTION_BOTTOM_Z %.17g' % bottom)
with open('final_positions.txt', 'w') as out:
    for b in O.bodies:
        out.write('%d %.17g %.17g %.17g\n' % (b.id, b.state.pos[0], b.state.pos[1], b.state.pos[2]))
sys.stdout.flush()
sys.exit(0 if converged else 3)
"#;
