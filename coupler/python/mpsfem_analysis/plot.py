"""`./mpsfem plot RUN [--out DIR]`: the figures of a run's output folder (default DIR = RUN/plots).

Reads RUN/case.toml (the copy `./mpsfem run` makes), RUN/fluid.h5, RUN/snapshots/ and, for a coupled run,
RUN/interface.h5. Writes what the run has data for:

- pressure_histories.png: one panel per pressure probe, stacked in the case's order (paper Figs. 11-13).
- peak_pressures.csv / .png: the average peak pressure per probe over impact periods (paper Fig. 14), with
  std and count. Impact periods (needs [wavemaker]): the record from t_s = t_r + x_lead / c_g + T is cut
  into whole wave periods T, where t_r = ramp_periods T is the paddle's fade-in, x_lead the smallest x of the
  pressure probes and c_g the group speed: t_r + x_lead / c_g is when the fully faded-in wave reaches the
  plate, and one more period skips that first arrival. The cuts are placed half a period from the phase
  (modulo T, in T/50 bins, over t >= t_s) where the largest pressure over all probes is highest on average, so
  that each impact lies in the middle of its period (the phase where it is lowest is the suction after an impact
  on a plate, and on a probe that is dry between impacts any phase is as low as another); the first cut is the
  first such phase at or after t_s, and only complete periods count. Per period and probe the maximum pressure is taken; mean, sample std and count per probe.
- snapshots.png: particle snapshots coloured by pressure (every fluid particle a dot, wall and dummy
  particles grey, velocity arrows on a subsample), at the snapshots nearest the given times, or else the
  snapshot nearest the largest pressure on the impact probe (p6) after t_s and its two neighbours; zoomed on
  the first [[bodies]] plate when there is one. In a coupled run the structure's nodes are drawn too, displaced
  as at the nearest window end and magnified by a power of ten (written in the legend).
- gauges.png: level probes' elevation eta = level - d, with the linear (Biesel) and second-order Stokes
  elevation at the gauge when there is a [wavemaker] (wave_analysis.PistonWave: eta = H/2 cos(k x - w t)
  faded in with the paddle's ramp, the fade travelling at c_g).
- displacement.png: the displacement (u, v) of each body's node nearest its middle, from interface.h5.

No filtering is applied to any pressure or elevation (figure titles and the CSV header say so).
"""

from __future__ import annotations

import csv
import math
import tomllib
from pathlib import Path

import h5py
import numpy as np

from mpsfem_launch.run import say

from .wave_analysis import PistonWave, wave_from_case

NO_FILTERING = "no filtering"
FILTER_NOTE = f"{NO_FILTERING} (raw probe samples)"


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def read_case(run: Path) -> dict:
    file = run / "case.toml"
    if not file.exists():
        return {}
    with open(file, "rb") as f:
        return tomllib.load(f)


def read_probes(run: Path) -> dict[str, np.ndarray]:
    with h5py.File(run / "fluid.h5", "r", swmr=True) as f:
        return {name: f["probes"][name][()] for name in f["probes"]} if "probes" in f else {}


def probe_kinds(case: dict, probes: dict[str, np.ndarray]) -> tuple[list[dict], list[dict]]:
    """(pressure probes, level probes) as the case lists them, restricted to those in fluid.h5."""
    listed = [p for p in case.get("probes", []) if p.get("name") in probes]
    return [p for p in listed if p["type"] == "pressure"], [p for p in listed if p["type"] == "level"]


# ----------------------------------------------------------------------------------------------------------
# Impact periods and peak pressures.

def impact_periods(series: list[np.ndarray], wave: PistonWave, x_lead: float, bins: int = 50) -> list[tuple[float, float]]:
    """The impact periods of the module docstring: [(t0, t1)], complete periods only."""
    period = wave.period
    start = wave.full_amplitude_from(x_lead) + period
    t = series[0][:, 0]
    # Series of runs with their own (Courant-limited) steps are read at the first one's times.
    top = np.max(np.column_stack([np.interp(t, s[:, 0], s[:, 1]) for s in series]), axis=1)
    late = t >= start
    if not np.any(late):
        return []
    phase = np.mod(t[late] - start, period)
    index = np.minimum((phase / period * bins).astype(int), bins - 1)
    count = np.bincount(index, minlength=bins)
    total = np.bincount(index, weights=top[late], minlength=bins)
    mean = np.where(count > 0, total / np.maximum(count, 1), -np.inf)
    offset = np.mod((int(np.argmax(mean)) + 0.5) / bins * period + 0.5 * period, period)
    cuts = []
    t0 = start + offset
    while t0 + period <= t[-1] + 1e-9:
        cuts.append((t0, t0 + period))
        t0 += period
    return cuts


def peak_pressures(series: dict[str, np.ndarray], periods: list[tuple[float, float]]) -> dict[str, np.ndarray]:
    """Per probe, the maximum pressure in each period."""
    out = {}
    for name, s in series.items():
        peaks = []
        for t0, t1 in periods:
            inside = (s[:, 0] >= t0) & (s[:, 0] < t1)
            peaks.append(float(np.max(s[inside, 1])) if np.any(inside) else float("nan"))
        out[name] = np.array(peaks)
    return out


def _write_peaks(file: Path, probes: list[dict], peaks: dict[str, np.ndarray], periods, wave: PistonWave) -> list[dict]:
    rows = []
    with open(file, "w", newline="") as f:
        f.write(f"# average peak pressure per impact period [Pa]; {FILTER_NOTE}\n")
        f.write(f"# periods: {len(periods)} of T = {wave.period:g} s from t = {periods[0][0]:.4f} s to "
                f"{periods[-1][1]:.4f} s (skipped: the ramp and the first full arrival; cuts half a period from the impacts)\n"
                if periods else "# periods: none complete after the ramp and the first arrival\n")
        w = csv.writer(f)
        w.writerow(["probe", "x", "y", "mean_peak_Pa", "std_peak_Pa", "count"])
        for p in probes:
            v = peaks[p["name"]]
            v = v[np.isfinite(v)]
            mean = float(np.mean(v)) if len(v) else float("nan")
            std = float(np.std(v, ddof=1)) if len(v) > 1 else float("nan")
            rows.append({"probe": p["name"], "x": p["at"][0], "y": p["at"][1], "mean": mean, "std": std, "count": len(v)})
            w.writerow([p["name"], p["at"][0], p["at"][1], f"{mean:.6g}", f"{std:.6g}", len(v)])
    return rows


# ----------------------------------------------------------------------------------------------------------
# Figures.

def _pressure_histories(file: Path, probes: list[dict], data: dict[str, np.ndarray], periods) -> None:
    plt = _plt()
    n = len(probes)
    fig, axes = plt.subplots(n, 1, figsize=(9, 1.2 + 1.1 * n), sharex=True, squeeze=False)
    for ax, p in zip(axes[:, 0], probes):
        s = data[p["name"]]
        ax.plot(s[:, 0], s[:, 1] / 1000, lw=0.6)
        for t0, _ in periods:
            ax.axvline(t0, color="0.7", lw=0.4)
        ax.set_ylabel(f"{p['name']}\n[kPa]", fontsize=8)
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"probe pressures ({FILTER_NOTE}; grey lines: impact-period cuts)", fontsize=9)
    fig.tight_layout()
    fig.savefig(file, dpi=120)
    plt.close(fig)


def _peak_plot(file: Path, rows: list[dict]) -> None:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3.8))
    x = [r["x"] for r in rows]
    ax.errorbar(x, [r["mean"] / 1000 for r in rows], yerr=[(r["std"] if math.isfinite(r["std"]) else 0) / 1000 for r in rows],
                fmt="o-", capsize=3)
    for r in rows:
        ax.annotate(r["probe"], (r["x"], r["mean"] / 1000), fontsize=7, xytext=(2, 4), textcoords="offset points")
    count = rows[0]["count"] if rows else 0
    ax.set(xlabel="probe x [m]", ylabel="mean peak pressure [kPa]",
           title=f"average peak pressure over {count} impact periods (error bars: std; {FILTER_NOTE})")
    ax.title.set_fontsize(8)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(file, dpi=120)
    plt.close(fig)


def snapshot_times(run: Path) -> list[tuple[float, Path]]:
    out = []
    for file in sorted((run / "snapshots").glob("step_*.h5")):
        with h5py.File(file, "r") as f:
            out.append((float(f.attrs["time"]), file))
    return sorted(out)


def choose_snapshots(snaps: list[tuple[float, Path]], times: list[float] | None, impact: np.ndarray | None,
                     after: float) -> list[tuple[float, Path]]:
    if not snaps:
        return []
    t = np.array([s[0] for s in snaps])
    if times:
        picked = sorted({int(np.argmin(np.abs(t - v))) for v in times})
    elif impact is not None and len(impact):
        late = impact[impact[:, 0] >= after] if np.any(impact[:, 0] >= after) else impact
        t_star = float(late[np.argmax(late[:, 1]), 0])
        i = int(np.argmin(np.abs(t - t_star)))
        picked = sorted({max(i - 1, 0), i, min(i + 1, len(t) - 1)})
    else:
        picked = sorted({0, len(t) // 2, len(t) - 1})
    return [snaps[i] for i in picked]


def _view(case: dict) -> tuple[tuple[float, float], tuple[float, float]]:
    """The region a snapshot panel shows: around the first body, or else the whole tank with its walls."""
    bodies = case.get("bodies", [])
    if not bodies:
        margin = 3.0 * float(case.get("fluid", {}).get("spacing", 0.0))  # the wall and dummy layers
        tank = case.get("tank", {})
        return (-margin, float(tank.get("width", 1.0)) + margin), (-margin, float(tank.get("height", 1.0)) + margin)
    b = bodies[0]
    (x0, y0), (x1, y1) = b["start"], b["end"]
    return (min(x0, x1) - 0.4, max(x0, x1) + 0.4), (min(y0, y1) - 0.35, max(y0, y1) + 0.15)


def displaced_bodies(record: dict, times: list[float]) -> tuple[list[list[np.ndarray]], float]:
    """Per time, each body's nodes displaced as at the nearest window end, the displacement magnified so that its
    largest over the times is one tenth of the view's height (0.05 m); and the magnification."""
    windows = [int(np.argmin(np.abs(record["t"] - t))) for t in times]
    translation = record["displacement"][..., :2]  # (u, v); a beam's third entry is its rotation
    largest = max(float(np.max(np.abs(translation[w]))) for w in windows)
    scale = 10 ** math.floor(math.log10(0.05 / largest)) if largest > 0 else 1.0
    nodes, body = record["nodes"], record["body"]
    lines = []
    for w in windows:
        moved = nodes + scale * translation[w]
        lines.append([moved[np.flatnonzero(body == b)] for b in np.unique(body)])
    return lines, scale


def _snapshots(file: Path, chosen: list[tuple[float, Path]], case: dict, bodies: dict | None = None,
               arrows: int = 400) -> None:
    """One panel per snapshot, all on one pressure colour scale (0.5th to 99.5th percentile of the fluid particles
    shown, so that a single spiking particle does not wash the others out) and one arrow scale (a key gives 1 m/s).
    With a coupled run's body displacements (read_body_displacements), each flexible body's nodes are drawn
    displaced as at the nearest window end, magnified (a plate's millimetres would not show at the panel's scale)."""
    plt = _plt()
    view = _view(case)
    n = len(chosen)
    frames = []
    for time, snap in chosen:
        with h5py.File(snap, "r") as f:
            pos, vel, p, kind = f["position"][()], f["velocity"][()], f["pressure"][()], f["kind"][()]
        inside = (pos[:, 0] >= view[0][0]) & (pos[:, 0] <= view[0][1]) & (pos[:, 1] >= view[1][0]) & (pos[:, 1] <= view[1][1])
        frames.append((time, pos, vel, p, inside & (kind == 0), inside & (kind != 0)))
    shown = np.concatenate([p[fluid] for _, _, _, p, fluid, _ in frames]) / 1000
    low, high = np.percentile(shown, [0.5, 99.5]) if len(shown) else (0.0, 1.0)
    width, height = view[0][1] - view[0][0], view[1][1] - view[1][0]
    per_mps = 0.04 * width  # the arrow length of 1 m/s, in plot units (m)
    lines, scale = displaced_bodies(bodies, [time for time, _ in chosen]) if bodies else ([[]] * n, 1.0)
    panel = 0.9 + 8.3 * height / width  # the axes take about 8.3 of the figure's 10 inches: no empty band
    fig, axes = plt.subplots(n, 1, figsize=(10, 0.6 + panel * n), squeeze=False)
    spacing = float(case.get("fluid", {}).get("spacing", 0.01 * width))
    size = (0.8 * spacing / width * 8.3 * 72) ** 2  # a marker about a particle wide (points^2)
    for ax, (time, pos, vel, p, fluid, solid), centrelines in zip(axes[:, 0], frames, lines):
        ax.scatter(pos[solid, 0], pos[solid, 1], s=size, c="0.6", lw=0)
        sc = ax.scatter(pos[fluid, 0], pos[fluid, 1], s=size, c=p[fluid] / 1000, cmap="jet", lw=0, vmin=low, vmax=high)
        fig.colorbar(sc, ax=ax, label="p [kPa]", pad=0.01, extend="both")
        idx = np.flatnonzero(fluid)
        if len(idx):
            sub = idx[:: max(1, len(idx) // arrows)]
            q = ax.quiver(pos[sub, 0], pos[sub, 1], vel[sub, 0], vel[sub, 1], angles="xy", scale_units="xy",
                          scale=1.0 / per_mps, width=0.0015, color="k")
            ax.quiverkey(q, 0.9, 1.04, 1.0, "1 m/s", labelpos="E", fontproperties={"size": 7})
        for k, line in enumerate(centrelines):
            ax.plot(line[:, 0], line[:, 1], color="m", lw=1.2,
                    label=f"structure nodes, displacement x {scale:g}" if k == 0 else None)
        if centrelines:
            ax.legend(fontsize=7, loc="lower right")
        ax.set_aspect("equal")
        ax.set_xlim(*view[0])
        ax.set_ylim(*view[1])
        ax.set_title(f"t = {time:.3f} s (particle pressures, {NO_FILTERING}; arrows: velocity, subsampled)",
                     fontsize=8)
        ax.set_ylabel("y [m]")
    axes[-1, 0].set_xlabel("x [m]")
    fig.tight_layout()
    fig.savefig(file, dpi=120)
    plt.close(fig)


def _gauges(file: Path, levels: list[dict], data: dict[str, np.ndarray], wave: PistonWave | None, depth: float) -> None:
    plt = _plt()
    n = len(levels)
    fig, axes = plt.subplots(n, 1, figsize=(9, 1.2 + 1.6 * n), sharex=True, squeeze=False)
    for ax, p in zip(axes[:, 0], levels):
        s = data[p["name"]]
        ax.plot(s[:, 0], s[:, 1] - depth, lw=0.7, label="MPS")
        if wave is not None:
            t = np.linspace(0.0, float(s[-1, 0]), max(2000, int(s[-1, 0] * 200)))
            ax.plot(t, wave.linear(float(p["x"]), t), "--", lw=0.8, label="linear (Biesel)")
            ax.plot(t, wave.stokes(float(p["x"]), t), ":", lw=0.8, label="Stokes 2nd order")
        ax.set_ylabel(f"{p['name']}\neta [m]", fontsize=8)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=7, loc="upper left")
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"free-surface elevation above the still water ({FILTER_NOTE})", fontsize=9)
    fig.tight_layout()
    fig.savefig(file, dpi=120)
    plt.close(fig)


def read_body_displacements(interface: Path) -> dict | None:
    """From a coupled run's interface.h5, at the accepted window ends: t [s], displacement (windows x nodes x dofs:
    u, v and, for a beam, the rotation),
    node positions, node body index and body names; None when the recording has no structure results."""
    with h5py.File(interface, "r", swmr=True) as f:
        if "structure/result/displacement" not in f:
            return None
        windows = f["windows/tick"].shape[0]
        t = f["structure/result/tick"][:windows] * float(f.attrs["seconds_per_tick"])
        d = f["structure/result/displacement"][:windows]
        nodes, body = f["structure/nodes/position"][()], f["structure/nodes/body"][()]
        names = f.attrs.get("bodies", b"")
    names = (names.decode() if isinstance(names, bytes) else str(names)).split(",")
    return {"t": t, "displacement": d, "nodes": nodes, "body": body, "names": names}


def middle_node(nodes: np.ndarray, body: np.ndarray, b: int) -> int:
    """The node of body b nearest the mean of its nodes."""
    mine = np.flatnonzero(body == b)
    return int(mine[np.argmin(np.linalg.norm(nodes[mine] - nodes[mine].mean(axis=0), axis=1))])


def _displacement(file: Path, interface: Path) -> bool:
    record = read_body_displacements(interface)
    if record is None:
        return False
    t, d, nodes, body, names = (record[k] for k in ("t", "displacement", "nodes", "body", "names"))
    plt = _plt()
    fig, axes = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    for b in np.unique(body):
        node = middle_node(nodes, body, b)
        label = f"{names[b] if b < len(names) else b} node {node} at x = {nodes[node, 0]:.3f} m"
        axes[0].plot(t, d[:, node, 0], label=label)
        axes[1].plot(t, d[:, node, 1], label=label)
    axes[0].set_ylabel("u [m]")
    axes[1].set_ylabel("v [m]")
    axes[1].set_xlabel("t [s]")
    axes[0].legend(fontsize=7)
    axes[0].set_title("mid-body displacement (structure results at window ends)", fontsize=9)
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(file, dpi=120)
    plt.close(fig)
    return True


def plot_run(run: Path, out: Path | None = None, times: list[float] | None = None, impact_probe: str = "p6") -> int:
    if not (run / "fluid.h5").exists() and not (run / "interface.h5").exists():
        say(f"plot: {run}: no fluid.h5 or interface.h5 (not a run folder?)")
        return 2
    out = out or run / "plots"
    out.mkdir(parents=True, exist_ok=True)
    case = read_case(run)
    wave = wave_from_case(case)
    written = []
    data = read_probes(run) if (run / "fluid.h5").exists() else {}
    pressures, levels = probe_kinds(case, data)
    periods: list[tuple[float, float]] = []
    after = 0.0
    if pressures:
        if wave is not None:
            x_lead = min(float(p["at"][0]) for p in pressures)
            after = wave.full_amplitude_from(x_lead) + wave.period
            periods = impact_periods([data[p["name"]] for p in pressures], wave, x_lead)
        _pressure_histories(out / "pressure_histories.png", pressures, data, periods)
        written.append("pressure_histories.png")
        if wave is not None:
            peaks = peak_pressures({p["name"]: data[p["name"]] for p in pressures}, periods)
            rows = _write_peaks(out / "peak_pressures.csv", pressures, peaks, periods, wave)
            written.append("peak_pressures.csv")
            if periods:
                _peak_plot(out / "peak_pressures.png", rows)
                written.append("peak_pressures.png")
    snaps = snapshot_times(run) if (run / "snapshots").is_dir() else []
    if snaps:
        chosen = choose_snapshots(snaps, times, data.get(impact_probe), after)
        bodies = read_body_displacements(run / "interface.h5") if (run / "interface.h5").exists() else None
        _snapshots(out / "snapshots.png", chosen, case, bodies)
        written.append("snapshots.png")
    if levels:
        depth = wave.depth if wave is not None else 0.0
        _gauges(out / "gauges.png", levels, data, wave, depth)
        written.append("gauges.png")
    if (run / "interface.h5").exists() and _displacement(out / "displacement.png", run / "interface.h5"):
        written.append("displacement.png")
    say(f"plot: wrote {', '.join(written) or 'nothing'} in {out}")
    return 0
