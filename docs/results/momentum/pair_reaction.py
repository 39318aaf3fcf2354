"""What the walls would carry if a body's load were the reaction of the pair terms the fluid feels (issue 29,
criterion 2), with the fluid's offset-free corrected gradient (fluid-mps/METHOD.md, step 7), in still water.

    .venv/bin/python docs/results/momentum/pair_reaction.py SNAPSHOT [--spacing 0.01] [--width 0.2]

SNAPSHOT: a particle snapshot (RUN/snapshots/step_*.h5) of a still tank of the given width, walls at x = 0 and
x = width. For each fluid particle i the gradient is C_i^-1 sum_j (p_j - p_i) w_ij r_ij / r_ij^2; the part of
-V_i grad p_i that its solid neighbours j contribute is the force the solid would exert on it, and minus its sum
the load the solid would receive. Prints those loads per wall beside rho g H^2 / 2 and the water's weight.
"""
import argparse

import h5py
import numpy as np

RHO, G = 1000.0, 9.81
DRY = 2  # Particles::free_surface of a dry solid particle: not in the stencil


def weight(r: np.ndarray, re: float) -> np.ndarray:
    return np.where(r < re, re / (0.85 * r + 0.15 * re) - 1.0, 0.0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("snapshot")
    parser.add_argument("--spacing", type=float, default=0.01)
    parser.add_argument("--width", type=float, default=0.2)
    args = parser.parse_args()
    l0, re = args.spacing, 2.1 * args.spacing
    with h5py.File(args.snapshot, "r") as f:
        x, kind, p, flag = f["position"][()], f["kind"][()], f["pressure"][()], f["free_surface"][()]
    fluid = np.flatnonzero(kind == 0)
    volume = l0 * l0
    loads = {"left wall": np.zeros(2), "right wall": np.zeros(2), "floor": np.zeros(2)}
    for i in fluid:
        d = x - x[i]
        r = np.hypot(d[:, 0], d[:, 1])
        near = np.flatnonzero((r > 0) & (r < re) & (flag != DRY))
        dn, w = d[near], weight(r[near], re) / r[near] ** 2
        moment = np.einsum("k,ka,kb->ab", w, dn, dn)
        inverse = np.linalg.inv(moment)
        for j, dj, wj in zip(near, dn, w):
            if kind[j] == 0:
                continue
            on_fluid = -volume * inverse @ ((p[j] - p[i]) * wj * dj)
            side = "left wall" if x[j, 0] < 0.0 else "right wall" if x[j, 0] > args.width else "floor"
            loads[side] -= on_fluid  # the reaction: what the solid receives
    depth = x[fluid, 1].max() + 0.5 * l0
    print(f"water: depth {depth:.4f} m, weight {len(fluid) * RHO * volume * G:.1f} N/m; "
          f"rho g H^2 / 2 = {RHO * G * depth ** 2 / 2:.1f} N/m on each side wall")
    for side, load in loads.items():
        print(f"{side}: the pair terms' reaction ({load[0]:+.1f}, {load[1]:+.1f}) N/m")


if __name__ == "__main__":
    main()
