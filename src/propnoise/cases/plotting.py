"""Figures of the X-57 sweeps (the paper's Figs. 3-10), written as PNG files.

matplotlib is imported only when a figure is drawn, and only its object-oriented API
(``matplotlib.figure.Figure``, which renders through Agg) is used, so the library neither
requires matplotlib nor changes a user's pyplot backend.

Command line::

    python -m propnoise.cases.plotting RESULTS_DIR [OTHER_DIR ...] [--output DIR]
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np


def _figure(ncols=1, width=6.0, height=4.2):
    try:
        from matplotlib.figure import Figure
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("the figures need matplotlib: pip install 'propnoise[plot]'") from exc
    fig = Figure(figsize=(width * ncols, height), constrained_layout=True)
    axes = [fig.add_subplot(1, ncols, i + 1) for i in range(ncols)]
    return fig, axes


def _label(rec, first):
    if first:
        return "no OASPL constraint"
    return f"ΔOASPL = {rec['delta_target_db']:+.2f} dB"


def _colors(n):
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    return [cmap(x) for x in np.linspace(0.0, 0.9, max(n, 1))]


def _good(points):
    return [p for p in points if p.get("radii_m") is not None and p.get("efficiency") is not None]


def _case_title(data):
    return f"X-57 case {data['case']}"


def plot_radial(data, quantity, path):
    """Distribution versus radius for every point: quantity in {"chord", "twist", "loads"}."""
    points = _good(data["points"])
    if quantity == "loads":
        fig, axes = _figure(ncols=2)
        keys = [("np_n_per_m", "axial load Np, N/m"), ("tp_n_per_m", "circumferential load Tp, N/m")]
    else:
        fig, axes = _figure()
        keys = [("chord_m", "chord, cm") if quantity == "chord" else ("theta_rad", "twist, deg")]
    colors = _colors(len(points))
    for ax, (key, ylabel) in zip(axes, keys):
        for i, (rec, color) in enumerate(zip(points, colors)):
            r = np.asarray(rec["radii_m"]) * 100.0
            y = np.asarray(rec[key], dtype=float)
            if key == "chord_m":
                y = y * 100.0
            elif key == "theta_rad":
                y = np.rad2deg(y)
            style = "-" if rec["success"] else ":"
            ax.plot(r, y, style, color="k" if i == 0 else color, marker="o", ms=3,
                    label=_label(rec, i == 0) + ("" if rec["success"] else " (failed)"))
        ax.set_xlabel("radius, cm")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    axes[-1].legend(fontsize=7, ncol=2)
    fig.suptitle(_case_title(data))
    fig.savefig(path, dpi=120)
    return path


def _front(data):
    pts = [p for p in data["points"] if p.get("efficiency") is not None]
    ok = [p for p in pts if p["success"]]
    bad = [p for p in pts if not p["success"]]
    return ok, bad


def plot_efficiency_front(fronts, path, show_limit=True, absolute=False):
    """Efficiency versus achieved ΔOASPL; ``fronts`` is a list of (label, results dict).

    With ``show_limit`` the ideal actuator-disk efficiency at each front's diameter is drawn
    as a dashed line (no propeller of that size can be above it). With ``absolute`` a second
    panel shows efficiency versus the absolute OASPL (each front's ΔOASPL is measured from its
    own unconstrained optimum, as in the paper).
    """
    from propnoise.cases import x57

    fig, axes = _figure(ncols=2 if absolute else 1)
    ax = axes[0]
    for label, data in fronts:
        ok, bad = _front(data)
        line = ax.plot([p["delta_oaspl_db"] for p in ok], [100 * p["efficiency"] for p in ok],
                       "o-", label=label)
        color = line[0].get_color()
        d = _front_diameter(data)
        if show_limit and d:
            rho = x57.atmosphere_at_altitude()[0]
            eta = x57.actuator_disk_efficiency(x57.THRUST_N, x57.FLIGHT_SPEED_M_S, rho, d)
            for a in axes:
                a.axhline(100 * eta, ls="--", lw=1, color=color,
                          label=f"actuator-disk limit, D = {d:.2f} m: {100 * eta:.1f}%")
        if bad:
            ax.plot([p["delta_oaspl_db"] for p in bad], [100 * p["efficiency"] for p in bad],
                    "x", color=color, label=f"{label}: not converged")
        if absolute:
            axes[1].plot([p["oaspl_db"] for p in ok], [100 * p["efficiency"] for p in ok], "o-",
                         color=color, label=label)
    ax.set_xlabel("ΔOASPL, dB (re the unconstrained optimum)")
    if absolute:
        axes[1].set_xlabel("OASPL, dB re 20 µPa (rotor plane, 10 m)")
        axes[1].legend(fontsize=8)
    for a in axes:
        a.set_ylabel("efficiency, %")
        a.invert_xaxis()
        a.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=120)
    return path


def plot_omega(data, path):
    """Rotation rate versus ΔOASPL (case 2, the paper's Fig. 6)."""
    fig, (ax,) = _figure()
    ok, bad = _front(data)
    ax.plot([p["delta_oaspl_db"] for p in ok], [p["omega_rad_s"] for p in ok], "o-")
    if bad:
        ax.plot([p["delta_oaspl_db"] for p in bad], [p["omega_rad_s"] for p in bad], "x",
                label="not converged")
        ax.legend()
    ax.set_xlabel("ΔOASPL, dB")
    ax.set_ylabel("rotation rate, rad/s")
    ax.invert_xaxis()
    ax.grid(True, alpha=0.3)
    ax.set_title(_case_title(data))
    fig.savefig(path, dpi=120)
    return path


def _front_diameter(data):
    ds = [p["diameter_m"] for p in data["points"] if p.get("diameter_m") is not None]
    return max(ds) if ds else None


def _front_label(data):
    d = _front_diameter(data)
    return f"case {data['case']}, D = {d:.2f} m" if d else _case_title(data)


def plot_sweep(data, output_dir, compare=()):
    """All figures of one sweep into ``output_dir``; returns the list of files written.

    ``compare`` lists other results folders (or results dicts) drawn on an extra
    efficiency-front figure, e.g. case 2 with D_max = 3 m next to D_max = 2.25 m.
    """
    out = Path(output_dir)
    out.mkdir(parents=True, exist_ok=True)
    stem = f"x57_case{data['case']}"
    files = [plot_radial(data, "chord", out / f"{stem}_chord.png"),
             plot_radial(data, "twist", out / f"{stem}_twist.png"),
             plot_radial(data, "loads", out / f"{stem}_loads.png"),
             plot_efficiency_front([(_front_label(data), data)], out / f"{stem}_efficiency.png")]
    if data["case"] == 2:
        files.append(plot_omega(data, out / f"{stem}_omega.png"))
    others = [load_results(c) if not isinstance(c, dict) else c for c in compare]
    if others:
        fronts = [(_front_label(d), d) for d in [data] + others]
        files.append(plot_efficiency_front(fronts, out / f"{stem}_fronts.png", absolute=True))
    return files


def load_results(path):
    """Read ``results.json`` from a folder or a file path."""
    path = Path(path)
    if path.is_dir():
        path = path / "results.json"
    with open(path) as f:
        return json.load(f)


def main(argv=None):
    p = argparse.ArgumentParser(description="Draw the figures of X-57 sweep results.")
    p.add_argument("results", type=Path, nargs="+",
                   help="results folder(s); the first is plotted, the others are compared")
    p.add_argument("--output", type=Path, default=None, help="figure folder (default: the first)")
    args = p.parse_args(argv)
    data = load_results(args.results[0])
    out = args.output or (args.results[0] if args.results[0].is_dir() else args.results[0].parent)
    for f in plot_sweep(data, out, compare=args.results[1:]):
        print(f)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
