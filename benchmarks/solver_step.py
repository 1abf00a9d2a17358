"""Milliseconds per step of one specimen, and where a one-thread step spends them.

The specimen (a file, or ``lattice-20k``: the 20k lattice disc of solver_throughput.py) is
loaded with the material of ``--config`` (default: the defaults) under velocity control,
stepped ``--warm`` steps, then ``--blocks`` blocks of ``--steps`` steps are timed (wall);
the median block gives ms per step and particle-steps per second.
``--split`` also times, on one thread, the parts of a step from the live state (the law of
every block with its crossing interactions, then damping and leapfrog of every block, then
rigid clusters: the step kernel fuses each block's law and integration, the split cannot),
so a change to one kernel shows where it lands.

    python benchmarks/solver_step.py SPECIMEN.h5|lattice-20k [--threads 1] [--config FILE]
        [--warm 1000] [--blocks 5] [--steps 1000] [--split]

Timing a scene in a frozen state (the integration called with dt = 0, say) hides the
cost of a data-dependent branch: the split here steps the real state.
"""

import argparse
import statistics
import time
from pathlib import Path

import numba
import yaml

from ctdem.config import validate_config
from ctdem.dem._kernels_integrate import integrate_block, integrate_clusters
from ctdem.dem._kernels_law import compute_forces
from ctdem.dem._kernels_loading import top_velocity
from ctdem.dem._kernels_step import _reduce_step
from ctdem.dem.driver import prepare
from ctdem.dem.layout import (
    ISC_STEP,
    PRM_BAND_HALF,
    PRM_DAMPING,
    PRM_FIRST_ORDER,
    PRM_YADE_COMPAT,
    SC_DT,
    SC_T,
)
from ctdem.dem.scene import load_specimen, materials_from_config
from ctdem.dem.synthetic import lattice_disc


def split_step(st, nsteps):
    """Mean seconds per step of the law (all blocks), the integration and the clusters."""
    p, it, s, sc, prm, c = st.p, st.inter, st.scene, st.sc, st.prm, st.c
    blocks = [it[k] for k in ("p_first", "x_start", "x_k", "x_slot", "in_start", "in_end")]
    slots = [it[k] for k in ("out_fx", "out_fy", "out_tq", "in_fx", "in_fy", "in_tq")]
    t_law = t_int = t_cl = 0.0
    for _ in range(nsteps):
        dt = sc[SC_DT]
        step = st.isc[ISC_STEP]
        st.acc[:] = 0.0
        t0 = time.perf_counter()
        compute_forces(st.nchunk, *blocks, it["i"], it["j"], it["state"], it["bond"], it["u0"],
                       it["kn"], it["ks"], it["tanphi"], it["an"], it["as_"], it["fn"],
                       it["fsx"], it["fsy"], it["cnx"], it["cny"], p["x"], p["y"], p["vx"],
                       p["vy"], p["w"], s.r, st.bonds["break_step"], st.bonds["break_mode"], dt,
                       step, prm[PRM_BAND_HALF], prm[PRM_YADE_COMPAT] != 0.0, st.acc, *slots,
                       p["fx"], p["fy"], p["tq"])
        t1 = time.perf_counter()
        v = top_velocity(sc, prm, p["x"], s.cmod_left, s.cmod_right, dt)
        t2 = time.perf_counter()
        for blk in range(st.nchunk):
            integrate_block(blk, st.nchunk, s.kind, p["x"], p["y"], p["th"], p["vx"], p["vy"],
                            p["w"], s.m, s.inertia, p["fx"], p["fy"], p["tq"], p["xref"],
                            p["yref"], dt, prm[PRM_DAMPING], prm[PRM_BAND_HALF], v,
                            prm[PRM_YADE_COMPAT] != 0.0, st.acc)
        t3 = time.perf_counter()
        st.cl_out[:] = 0.0
        if s.n_clusters:
            integrate_clusters(st.m_start, st.m_list, st.lx, st.ly, c["cx"], c["cy"], c["cth"],
                               c["cvx"], c["cvy"], c["cw"], s.cl_m, s.cl_inertia, p["x"],
                               p["y"], p["th"], p["vx"], p["vy"], p["w"], p["fx"], p["fy"],
                               p["tq"], dt, prm[PRM_DAMPING], prm[PRM_FIRST_ORDER] != 0.0,
                               prm[PRM_BAND_HALF], prm[PRM_YADE_COMPAT] != 0.0, st.cl_out)
        t4 = time.perf_counter()
        _reduce_step(sc, st.acc, st.cl_out)
        sc[SC_T] += dt
        st.isc[ISC_STEP] = step + 1
        t_law += t1 - t0
        t_int += t3 - t2
        t_cl += t4 - t3
    return t_law / nsteps, t_int / nsteps, t_cl / nsteps


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("specimen")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--config", default=None, help="YAML with a material section")
    ap.add_argument("--warm", type=int, default=1000)
    ap.add_argument("--blocks", type=int, default=5)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--split", action="store_true")
    args = ap.parse_args()
    numba.set_num_threads(args.threads)
    material = yaml.safe_load(Path(args.config).read_text())["material"] if args.config else {}
    cfg = validate_config({"material": material,
                           "dem": {"control": "velocity", "velocity_m_s": 0.02,
                                   "parallel_min_particles": 0 if args.threads > 1 else 10 ** 9}})
    if args.specimen == "lattice-20k":
        scene = lattice_disc(0.15, 0.5e-3, materials_from_config(cfg["material"]), jitter=0.02)
    else:
        scene = load_specimen(args.specimen, cfg["material"])
    st = prepare(scene, cfg)
    st.run(args.warm)
    walls = []
    for _ in range(args.blocks):
        start = time.perf_counter()
        st.run(args.steps)
        walls.append((time.perf_counter() - start) / args.steps)
    per_step = statistics.median(walls)
    print(f"{args.specimen}: {scene.n} particles, {scene.n_clusters} clusters, "
          f"{st.inter['i'].size} interactions, {args.threads} thread(s): "
          f"{1e3 * per_step:.3f} ms/step, {scene.n / per_step / 1e6:.2f}e6 particle-steps/s "
          f"(median of {args.blocks} x {args.steps} steps)")
    if args.split:
        law, integ, clusters = split_step(st, args.steps)
        print(f"one thread, live state: law {1e3 * law:.3f} ms/step "
              f"({1e9 * law / st.inter['i'].size:.1f} ns per interaction), damping + leapfrog "
              f"{1e3 * integ:.3f} ms/step ({1e9 * integ / scene.n:.1f} ns per particle), "
              f"clusters {1e3 * clusters:.3f} ms/step")


if __name__ == "__main__":
    main()
