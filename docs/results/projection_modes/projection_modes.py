"""The step-to-step amplification of the default scheme's approximate projection, on a square lattice in a closed tank.

One step maps the pressure error e (of the unknowns: interior fluid and wet solid particles) to (I - M) e with
M = L^-1 D G: G the moment-corrected gradient over 2.1 l0 (METHOD.md, step 7), D the velocity divergence over 2.1 l0
and L the Laplacian over 4 l0 with the wall rows (step 6). An eigenvalue of M near 2 is a mode that flips sign every
step and barely decays. The tank: 16 x 14 fluid particles, the top row on the free surface (Dirichlet), 3 solid layers
on the sides and below (a wall row sees the fluid in front of it). Variants: the gradient the free-surface particles
move by, and the 4 l0 neighbourhood's missing weight (n0 - n, the air above the surface) added to a fluid row's
diagonal as a coupling to the atmospheric pressure, times a factor.

    .venv/bin/python docs/results/projection_modes/projection_modes.py [--out docs/results/projection_modes/modes.md]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

WIDTH, HEIGHT, LAYERS = 16, 14, 3
R_WIDE, R_SHORT = 4.0, 2.1


def weight(r, re):
    return np.where(r < re, re / (0.85 * r + 0.15 * re) - 1.0, 0.0)  # fluid-mps/include/mpsfem/fluid/kernel.hpp


def lattice_sum(re, power=0):
    reach = int(re) + 1
    return sum(float(weight(np.hypot(i, j), re)) * (i * i + j * j) ** (power / 2)
               for i in range(-reach, reach + 1) for j in range(-reach, reach + 1) if (i, j) != (0, 0))


class Tank:
    def __init__(self):
        points, kinds = [], []
        for j in range(-LAYERS, HEIGHT):
            for i in range(-LAYERS, WIDTH + LAYERS):
                solid = j < 0 or i < 0 or i >= WIDTH
                points.append((i, j))
                kinds.append("solid" if solid else "surface" if j == HEIGHT - 1 else "fluid")
        self.p = np.array(points, float)
        self.kind = np.array(kinds)
        self.solid = self.kind == "solid"
        self.diff = self.p[None, :, :] - self.p[:, None, :]
        self.dist = np.hypot(self.diff[..., 0], self.diff[..., 1])
        self.facing = np.zeros_like(self.p)
        for a in np.flatnonzero(self.solid):  # away from the solid's own neighbours
            near = (self.dist[a] < R_SHORT) & (self.dist[a] > 0) & self.solid
            f = -(self.diff[a, near] * weight(self.dist[a, near], R_SHORT)[:, None]).sum(0)
            size = np.linalg.norm(f)
            self.facing[a] = f / size if size > 0 else 0.0  # deep in a corner: faces nothing

    def neighbours(self, a, re):
        return np.flatnonzero((self.dist[a] < re) & (self.dist[a] > 0))

    def in_stencil(self, a, b):
        if self.solid[a] == self.solid[b]:
            return not self.solid[a]
        s, f = (a, b) if self.solid[a] else (b, a)
        return float((self.p[f] - self.p[s]) @ self.facing[s]) > 0


def amplification(tank: Tank, surface_gradient: str, air: float) -> np.ndarray:
    n0_wide, n0_short = lattice_sum(R_WIDE), lattice_sum(R_SHORT)
    scale = 4.0 / (n0_wide * lattice_sum(R_WIDE, 2) / n0_wide)  # 2d / (n0 lambda)
    wet = lambda a: not tank.solid[a] or any(tank.in_stencil(a, b) for b in tank.neighbours(a, R_WIDE) if not tank.solid[b])
    unknowns = [a for a in range(len(tank.p)) if tank.kind[a] != "surface" and wet(a)]
    at = {a: k for k, a in enumerate(unknowns)}
    lap = np.zeros((len(unknowns), len(unknowns)))
    for a in unknowns:
        for b in tank.neighbours(a, R_WIDE):
            if not tank.in_stencil(a, b) or (tank.solid[b] and b not in at):
                continue
            c = scale * float(weight(tank.dist[a, b], R_WIDE))
            lap[at[a], at[a]] -= c
            if b in at:
                lap[at[a], at[b]] += c
        if not tank.solid[a]:
            missing = n0_wide - float(weight(tank.dist[a, tank.neighbours(a, R_WIDE)], R_WIDE).sum())
            lap[at[a], at[a]] -= air * scale * max(0.0, missing)
    moving = [a for a in range(len(tank.p)) if not tank.solid[a]]
    row = {a: 2 * k for k, a in enumerate(moving)}
    grad = np.zeros((2 * len(moving), len(unknowns)))
    for a in moving:
        near = [b for b in tank.neighbours(a, R_SHORT) if tank.in_stencil(a, b) and (not tank.solid[b] or b in at)]
        moment = sum(float(weight(tank.dist[a, b], R_SHORT)) * np.outer(tank.diff[a, b], tank.diff[a, b])
                     / tank.dist[a, b] ** 2 for b in near)
        inverse = np.linalg.inv(moment)
        if tank.kind[a] == "surface":
            inverse = {"corrected": inverse, "plain": 2.0 / n0_short * np.eye(2), "half": 0.5 * inverse,
                       "zero": 0.0 * inverse, "average": inverse}[surface_gradient]
        for b in near:
            g = inverse @ (float(weight(tank.dist[a, b], R_SHORT)) * tank.diff[a, b] / tank.dist[a, b] ** 2)
            if b in at:
                grad[row[a]:row[a] + 2, at[b]] += g
            if a in at:
                grad[row[a]:row[a] + 2, at[a]] -= g
    if surface_gradient == "average":  # a surface particle moves with its interior neighbours' mean gradient
        for a in moving:
            if tank.kind[a] != "surface":
                continue
            near = [b for b in tank.neighbours(a, R_SHORT) if tank.kind[b] == "fluid"]
            w = np.array([float(weight(tank.dist[a, b], R_SHORT)) for b in near])
            grad[row[a]:row[a] + 2] = sum(wb * grad[row[b]:row[b] + 2] for wb, b in zip(w, near)) / w.sum()
    div = np.zeros((len(unknowns), 2 * len(moving)))
    for a in unknowns:
        if tank.solid[a]:
            continue
        for b in tank.neighbours(a, R_SHORT):
            if not tank.in_stencil(a, b):
                continue
            c = 2.0 / n0_short * float(weight(tank.dist[a, b], R_SHORT)) * tank.diff[a, b] / tank.dist[a, b] ** 2
            if b in row:
                div[at[a], row[b]:row[b] + 2] += c
            div[at[a], row[a]:row[a] + 2] -= c
    values, vectors = np.linalg.eig(np.linalg.solve(lap, div @ grad))
    top = int(np.argmax(values.real))
    mode = vectors[:, top].real
    fluid = [at[a] for a in unknowns if not tank.solid[a]]
    spread = float(np.std(mode[fluid]) / np.abs(np.mean(mode[fluid])))
    return np.sort(values.real)[::-1], spread


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, help="write the table (markdown) here too")
    args = parser.parse_args()
    tank = Tank()
    lines = ["| free-surface particles' gradient | air deficit on the diagonal | largest eigenvalues of M | "
             "(1 - largest) per step | top mode's spread over the fluid (std / mean) |", "|---|---|---|---|---|"]
    for surface_gradient, air in (("corrected", 0.0), ("plain", 0.0), ("half", 0.0), ("average", 0.0), ("zero", 0.0),
                                  ("corrected", 0.5), ("corrected", 1.0)):
        values, spread = amplification(tank, surface_gradient, air)
        lines.append(f"| {surface_gradient} | {air:g} | {', '.join(f'{v:.3f}' for v in values[:3])} | "
                     f"{1 - values[0]:+.2f} | {spread:.2f} |")
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
