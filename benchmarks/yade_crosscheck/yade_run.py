"""Run the reference scene of the YADE cross-check in YADE itself (benchmark tool, not CI).

Builds /work/shared/reference/yade-d07-seed2/specimen.csv in YADE 2023.02a with the settings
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
        --steps 363000 --every 100 --out /tmp/yade_ref
"""

import argparse
import csv
import math
import sys

from yade import O, utils  # noqa: F401  (the yade launcher provides these)
from yade.wrapper import (Bo1_Sphere_Aabb, CohFrictMat, ForceResetter, Ig2_Sphere_Sphere_ScGeom6D,
                          InsertionSortCollider, InteractionLoop,
                          Ip2_CohFrictMat_CohFrictMat_CohFrictPhys,
                          Law2_ScGeom6D_CohFrictPhys_CohesionMoment, NewtonIntegrator, PyRunner)

ap = argparse.ArgumentParser()
ap.add_argument("--reference", default="/work/shared/reference/yade-d07-seed2")
ap.add_argument("--steps", type=int, default=363000)
ap.add_argument("--every", type=int, default=100)
ap.add_argument("--dense-until", type=int, default=0, help="record every step up to this")
ap.add_argument("--dump", default="", help="comma list of step ranges a-b for contact dumps")
ap.add_argument("--dump-x", type=float, default=0.004, help="|x| window of dumped spheres (m)")
ap.add_argument("--dump-y", type=float, default=0.004, help="distance below the top (m)")
ap.add_argument("--out", default="/tmp/yade_ref")
ap.add_argument("--damping", type=float, default=0.08, help="NewtonIntegrator damping")
ap.add_argument("--bond-by-step", action="store_true",
                help="make the bonds by running step 0 with unp = 0, then set unp (as the reference)")
ap.add_argument("--reverse-bonds", action="store_true",
                help="create the bonds in reverse order (round-off-level perturbation)")
ap.add_argument("--blocked", default="zXY", help="blockedDOFs of the spheres")
args = ap.parse_args(sys.argv[1:])

rows = list(csv.DictReader(open(args.reference + "/specimen.csv")))
mat = O.materials.append(CohFrictMat(young=15e9, poisson=0.2, frictionAngle=math.radians(18),
                                     density=2600, normalCohesion=25e6, shearCohesion=140e6,
                                     isCohesive=True, fragile=True, momentRotationLaw=False,
                                     label="concrete"))
lmat = O.materials.append(CohFrictMat(young=150e9, poisson=0.2, frictionAngle=math.radians(18),
                                      density=2600, isCohesive=False, momentRotationLaw=False,
                                      label="loader"))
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
        b = utils.sphere(pos, float(row["r_m"]), material=mat)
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
O.dt = 0.5 * utils.PWaveTimeStep()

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
        Pb = -O.forces.f(bottom)[1]
        v = y0 - O.bodies[top].state.pos[1]
        nreal = sum(1 for _ in O.interactions)
        fc.write(f"{done},{done * O.dt!r},{v!r},{P!r},{Pb!r},{broken()},{nreal}\n")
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


O.run(args.steps, True)
fc.close()
fk.close()
print("done", O.iter, "steps, dt", repr(O.dt), "broken", broken())
