"""Run the reference scene of the YADE cross-check in YADE itself (benchmark tool, not CI).

Builds ../shared/reference/yade-d07-seed2/specimen.csv (beside the checkout) in YADE 2023.02a with the settings
of its README (CohFrictMat E 15 GPa, ks/kn 0.2, 18 deg, T 25 MPa, C 140 MPa, 2600 kg/m3;
harmonic stiffness; loaders of radius 0.25 m, E = 150 GPa, non-cohesive, prescribed; spheres
blocked 'zXY'; dt = 0.5 PWaveTimeStep; damping 0.08; top loader at 0.0125 m/s; run -j1).
Bonds are the pairs of yade_bonds.csv with ``unp`` = initial overlap:

* default: made before step 0 (``utils.createInteraction``): a stress-free start from rest;
* ``--bond-by-step``: made by running step 0 with ``setCohesionNow`` and ``unp = 0`` and
  setting ``unp`` after it (a one-step kick of ``kn u0`` on every bond). This reproduces the
  reference's yade_curve.csv to all its printed digits (result.md).

Writes ``<out>_curve.csv`` (step = steps completed, t, v, P = force of the disc on the top
loader (+y), P_bottom, broken bonds, interactions) every ``--every`` steps and every step up to
``--dense-until``, and ``<out>_contacts.csv`` for the steps in ``--dump`` (ranges a-b): every
real interaction of a sphere within ``--dump-x`` of the axis and ``--dump-y`` below the top
loader (un, unp, signed Fn, |Fs|, cohesive, fresh).

    yade -n -x -j1 benchmarks/yade_crosscheck/yade_run.py [--bond-by-step] [--reverse-bonds] \
        --steps 363000 --every 100 --out $TMPDIR/yade_ref

Bearing zones (result.md, section 4; off by default): ``--bearing-mm H`` gives the spheres
whose centre lies within H of the top or bottom of the disc (``|y| > R - H``, R =
``--disc-radius-mm`` = 25 mm, and ``|x| < --bearing-x-mm`` when that is > 0) a second
CohFrictMat, identical but for normalCohesion and shearCohesion times ``--bearing-factor F``.
YADE's Ip2_CohFrictMat_CohFrictMat_CohFrictPhys takes min(C1, C2) min(R1, R2)^2 (no MatchMaker
set), so only the bonds with both ends in a zone become F times stronger.  ``--dt-factor``
multiplies dt (a round-off-level perturbation, e.g. 1 + 1e-12); ``--stop-fraction f`` ends the
run once P < f P_max after the first break (past the peak, checked every 1000 steps; 0 = off).
``<out>_bonds.csv`` gets every bond's i, j, unp, kn, ks, normalAdhesion, shearAdhesion as YADE
made them (before step 0 in the default start); ``<out>_breaks.csv`` every bond's midpoint at
the end and the first recorded row (steps completed) at which it was broken (-1: intact).

    yade -n -x -j1 benchmarks/yade_crosscheck/yade_run.py --bearing-mm 4 --bearing-factor 10 \
        --steps 700000 --stop-fraction 0.3 [--reverse-bonds | --dt-factor 1.000000000001] \
        --out $TMPDIR/yb/h4f10
"""

import argparse
import csv
import math
import sys
import tempfile
from pathlib import Path

from yade import O, utils  # noqa: F401  (the yade launcher provides these)
from yade.wrapper import (Bo1_Sphere_Aabb, CohFrictMat, ForceResetter, Ig2_Sphere_Sphere_ScGeom6D,
                          InsertionSortCollider, InteractionLoop,
                          Ip2_CohFrictMat_CohFrictMat_CohFrictPhys,
                          Law2_ScGeom6D_CohFrictPhys_CohesionMoment, NewtonIntegrator, PyRunner)

#: the reference scene in the shared data folder beside the checkout
REFERENCE = Path(__file__).resolve().parents[3] / "shared" / "reference" / "yade-d07-seed2"

ap = argparse.ArgumentParser()
ap.add_argument("--reference", default=str(REFERENCE))
ap.add_argument("--steps", type=int, default=363000)
ap.add_argument("--every", type=int, default=100)
ap.add_argument("--dense-until", type=int, default=0, help="record every step up to this")
ap.add_argument("--dump", default="", help="comma list of step ranges a-b for contact dumps")
ap.add_argument("--dump-x", type=float, default=0.004, help="|x| window of dumped spheres (m)")
ap.add_argument("--dump-y", type=float, default=0.004, help="distance below the top (m)")
ap.add_argument("--out", default=str(Path(tempfile.gettempdir()) / "yade_ref"))
ap.add_argument("--damping", type=float, default=0.08, help="NewtonIntegrator damping")
ap.add_argument("--bond-by-step", action="store_true",
                help="make the bonds by running step 0 with unp = 0, then set unp (as the reference)")
ap.add_argument("--reverse-bonds", action="store_true",
                help="create the bonds in reverse order (round-off-level perturbation)")
ap.add_argument("--blocked", default="zXY", help="blockedDOFs of the spheres")
ap.add_argument("--bearing-mm", type=float, default=0.0,
                help="bearing zones: spheres with |y| > R_disc - H (mm) get F x cohesion (0 = off)")
ap.add_argument("--bearing-factor", type=float, default=10.0, help="cohesion factor F")
ap.add_argument("--bearing-x-mm", type=float, default=0.0,
                help="restrict the zones to |x| < this (mm; 0 = no restriction)")
ap.add_argument("--disc-radius-mm", type=float, default=25.0)
ap.add_argument("--dt-factor", type=float, default=1.0, help="dt = 0.5 PWaveTimeStep * this")
ap.add_argument("--stop-fraction", type=float, default=0.0,
                help="stop once P < this * P_max after the first break (0 = run all steps)")
args = ap.parse_args(sys.argv[1:])

rows = list(csv.DictReader(open(args.reference + "/specimen.csv")))
mat = O.materials.append(CohFrictMat(young=15e9, poisson=0.2, frictionAngle=math.radians(18),
                                     density=2600, normalCohesion=25e6, shearCohesion=140e6,
                                     isCohesive=True, fragile=True, momentRotationLaw=False,
                                     label="concrete"))
lmat = O.materials.append(CohFrictMat(young=150e9, poisson=0.2, frictionAngle=math.radians(18),
                                      density=2600, isCohesive=False, momentRotationLaw=False,
                                      label="loader"))
bmat = None
if args.bearing_mm > 0:
    F = args.bearing_factor
    bmat = O.materials.append(CohFrictMat(young=15e9, poisson=0.2, frictionAngle=math.radians(18),
                                          density=2600, normalCohesion=F * 25e6,
                                          shearCohesion=F * 140e6, isCohesive=True, fragile=True,
                                          momentRotationLaw=False, label="bearing"))


def in_bearing(x, y):
    if bmat is None:
        return False
    if abs(y) <= 1e-3 * (args.disc_radius_mm - args.bearing_mm):
        return False
    return args.bearing_x_mm <= 0 or abs(x) < 1e-3 * args.bearing_x_mm


nbearing = 0
top = bottom = None
for row in rows:
    pos = (float(row["x_m"]), float(row["y_m"]), 0.0)
    if row["phase"].startswith("load"):
        b = utils.sphere(pos, float(row["r_m"]), material=lmat, fixed=True)
        bid = O.bodies.append(b)
        if row["phase"] == "load_top":
            top = bid
        else:
            bottom = bid
    else:
        strong = in_bearing(pos[0], pos[1])
        nbearing += strong
        b = utils.sphere(pos, float(row["r_m"]), material=bmat if strong else mat)
        b.state.blockedDOFs = args.blocked
        O.bodies.append(b)

ip2 = Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True,
                                               setCohesionOnNewContacts=False)
law = Law2_ScGeom6D_CohFrictPhys_CohesionMoment(label="law")
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D()], [ip2], [law]),
    NewtonIntegrator(damping=args.damping),
    PyRunner(command="record()", iterPeriod=1, label="rec"),
]
O.dt = 0.5 * utils.PWaveTimeStep() * args.dt_factor

# bonds: the pairs of yade_bonds.csv, unp = initial overlap
pairs = [(int(r["i"]), int(r["j"])) for r in csv.DictReader(open(args.reference + "/yade_bonds.csv"))]
if args.bond_by_step:
    O.bodies[top].state.vel = (0, -0.0125, 0)
    O.step()
    for inter in O.interactions:
        if inter.isReal and not inter.phys.cohesionBroken:
            inter.phys.unp = inter.geom.penetrationDepth
else:
    for i, j in (pairs[::-1] if args.reverse_bonds else pairs):
        inter = utils.createInteraction(i, j)
        inter.phys.unp = inter.geom.penetrationDepth
nbonds = len(pairs)
with open(args.out + "_bonds.csv", "w") as fb:
    fb.write("i,j,unp,kn,ks,normalAdhesion,shearAdhesion\n")
    for i, j in pairs:
        ph = O.interactions[i, j].phys
        fb.write(f"{i},{j},{ph.unp!r},{ph.kn!r},{ph.ks!r},{ph.normalAdhesion!r},"
                 f"{ph.shearAdhesion!r}\n")
print("bearing spheres", nbearing, "dt", repr(O.dt))
y0 = O.bodies[top].state.pos[1] + (O.iter * O.dt * 0.0125 if args.bond_by_step else 0.0)
O.bodies[top].state.vel = (0, -0.0125, 0)

ranges = []
for part in filter(None, args.dump.split(",")):
    a, b = part.split("-")
    ranges.append((int(a), int(b)))
fc = open(args.out + "_curve.csv", "w")
fc.write("step,t_s,v_m,P_N,P_bottom_N,broken_bonds,real\n")
fk = open(args.out + "_contacts.csv", "w")
fk.write("step,i,j,un,unp,Fn,Fs,cohesive,fresh\n")


pmax = [0.0]  # the highest recorded P
break_row = {pair: -1 for pair in pairs}  # first recorded row (steps completed) a bond was gone


def mark_breaks(done):
    for pair, k in break_row.items():
        if k >= 0:
            continue
        if not O.interactions.has(*pair):
            break_row[pair] = done
            continue
        inter = O.interactions[pair]
        if not inter.isReal or inter.phys.cohesionBroken:
            break_row[pair] = done


def broken():
    n = 0
    for inter in O.interactions:
        if inter.isReal and inter.phys.cohesionBroken is False:
            n += 1
    return nbonds - n


def record():
    done = O.iter + 1  # steps completed (the PyRunner runs after Newton of step O.iter)
    if done <= args.dense_until or done % args.every == 0:
        P = O.forces.f(top)[1]
        pmax[0] = max(pmax[0], P)
        Pb = -O.forces.f(bottom)[1]
        v = y0 - O.bodies[top].state.pos[1]
        nreal = sum(1 for _ in O.interactions)
        nb = broken()
        if nb > sum(k >= 0 for k in break_row.values()):
            mark_breaks(done)
        fc.write(f"{done},{done * O.dt!r},{v!r},{P!r},{Pb!r},{nb},{nreal}\n")
    if any(a <= done <= b for a, b in ranges):
        ytop = O.bodies[top].state.pos[1] - O.bodies[top].shape.radius
        for inter in O.interactions:
            if not inter.isReal:
                continue
            i, j = inter.id1, inter.id2
            pi, pj = O.bodies[i].state.pos, O.bodies[j].state.pos
            near = lambda p: abs(p[0]) < args.dump_x and ytop - p[1] < args.dump_y  # noqa: E731
            if not (near(pi) or near(pj)):
                continue
            ph = inter.phys
            fk.write(f"{done},{i},{j},{inter.geom.penetrationDepth!r},{ph.unp!r},"
                     f"{ph.normalForce.norm() * (1 if inter.geom.penetrationDepth >= ph.unp else -1)!r},"
                     f"{ph.shearForce.norm()!r},{int(not ph.cohesionBroken)},"
                     f"{int(inter.iterMadeReal == O.iter)}\n")


def past_peak():
    P = O.forces.f(top)[1]
    return args.stop_fraction > 0 and broken() > 0 and P < args.stop_fraction * pmax[0]


if args.stop_fraction > 0:
    left = args.steps
    while left > 0:
        n = min(1000, left)
        O.run(n, True)
        left -= n
        if past_peak():
            break
else:
    O.run(args.steps, True)
fc.close()
fk.close()
with open(args.out + "_breaks.csv", "w") as fb:
    fb.write("i,j,x_m,y_m,break_row_step\n")
    for (i, j), k in break_row.items():
        pi, pj = O.bodies[i].state.pos, O.bodies[j].state.pos
        fb.write(f"{i},{j},{0.5 * (pi[0] + pj[0])!r},{0.5 * (pi[1] + pj[1])!r},{k}\n")
print("done", O.iter, "steps, dt", repr(O.dt), "broken", broken())
