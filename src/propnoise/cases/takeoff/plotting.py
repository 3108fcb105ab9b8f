"""Figures of the take-off front, drawn from results.json (matplotlib, the ``plot`` extra).

``python -m propnoise.cases.takeoff.plotting results/x57_takeoff --output docs/figures`` redraws
them: the trajectory (altitude and rotation rate versus range) of the most efficient and the
quietest design, LA(t) at the microphones, the front, and a ground map of SEL for both designs.
"""

import json
import sys
from pathlib import Path

import numpy as np

from propnoise.cases import x57
from propnoise.cases.takeoff import noise_group as ng
from propnoise.cases.takeoff import trajectory

PREFIX = "takeoff_"


def _converged(data):
    return [p for p in data["points"] if p.get("success") and p.get("efficiency") is not None]


def pick_designs(data):
    """(most efficient, quietest) converged points: the lowest mission energy and the lowest
    centreline LAmax."""
    pts = _converged(data)
    if not pts:
        raise ValueError("no converged point to plot")
    best = min(pts, key=lambda p: p["mission_energy_j"])
    quiet = min(pts, key=lambda p: p["lamax_constrained_db"])
    return best, quiet


def noise_from_record(record, microphones, *, num_segments, order=3, airfoil=None,
                      area_coefficient=None, out_ptau=None, num_times=16, ground=None,
                      incidence=None, broadband=False):
    """Re-evaluate the noise of a recorded point at other microphones (e.g. a ground grid) or
    with another model: the record's blade and trajectory nodes, the same flyover acoustics.
    ``ground`` and ``incidence`` default to the record's; ``broadband`` adds the tones +
    broadband total (a map of the broadband at every grid point would cost a minute per
    design). Returns ``lamax``, ``sel``, ``la``, ``reception_time`` (and with ``broadband``
    ``lamax_total``, ``sel_total``, ``la_total``) per microphone, both propellers."""
    from propnoise.cases.takeoff import problem as P

    if airfoil is None:
        airfoil = x57.default_airfoil()
    if area_coefficient is None:
        area_coefficient = getattr(airfoil, "area_coefficient", None) or \
            x57.default_airfoil().area_coefficient
    gd = trajectory.climb_transcription(num_segments, order).grid_data
    if out_ptau is None:
        out_ptau = ng.noise_grid_ptau(trajectory.RUNWAY_LENGTH_M, trajectory.X_FINAL_M)
    if incidence is None:
        incidence = bool(record.get("incidence", False))
    if ground is None:
        ground = record.get("ground", "rigid")
    sub = P.noise_problem(gd, out_ptau, microphones, airfoil=airfoil,
                          area_coefficient=area_coefficient,
                          num_radial=len(record["chord_m"]), num_times=num_times, mode="fwd",
                          ground=ground, incidence=incidence, broadband=broadband)
    t = np.asarray(record["time_s"])
    t_nodes = t[0] + 0.5 * (gd.node_ptau + 1.0) * (t[-1] - t[0])
    pos, vel = np.asarray(record["position_m"]), np.asarray(record["velocity_m_s"])
    values = {"time": t, "x": pos[:, 0], "h": pos[:, 2], "v": np.linalg.norm(vel, axis=1),
              "gamma": np.asarray(record["gamma_rad"]), "omega": np.asarray(record["omega_rad_s"])}
    if incidence:
        values["CL"] = np.asarray(record["CL"])
    for name, series in values.items():
        sub.set_val(f"{name}_in", np.interp(t_nodes, t, series))
    sub.set_val("chord", np.asarray(record["chord_m"]))
    sub.set_val("theta", np.asarray(record["theta_rad"]))
    sub.run_model()
    names = ("lamax", "sel", "la", "reception_time") + (
        ("lamax_total", "sel_total", "la_total") if broadband else ())
    return {k: sub.get_val(k).copy() for k in names}


def plot_front(data, out_dir, *, airfoil=None, num_segments=None, map_spacing=300.0,
               map_nodes=100, prefix=PREFIX, settings_dir=None):
    """Draw the figures into ``out_dir`` (file names start with ``prefix``); returns the file
    paths. ``num_segments`` defaults to the ``sweep_settings.json`` of ``settings_dir``
    (default ``out_dir``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    if num_segments is None:
        settings = Path(settings_dir or out_dir) / "sweep_settings.json"
        num_segments = (json.loads(settings.read_text()).get("num_segments", 5)
                        if settings.exists() else 5)
    best, quiet = pick_designs(data)
    pair = [(best, "most efficient", "C0"), (quiet, "quietest", "C3")]
    files = []

    # 1. trajectory and rotation rate
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for p, label, c in pair:
        pos = np.asarray(p["position_m"])
        ax1.plot(pos[:, 0], pos[:, 2], "-o", ms=3, color=c,
                 label=f"{label}: LAmax {p['lamax_constrained_db']:.1f} dB(A)")
        ax2.plot(pos[:, 0], p["omega_rad_s"], "-o", ms=3, color=c, label=label)
    x = np.linspace(trajectory.RUNWAY_LENGTH_M, trajectory.X_FINAL_M, 2)
    ax1.plot(x, trajectory.SCREEN_HEIGHT_M + trajectory.MIN_CLIMB_GRADIENT
             * (x - trajectory.RUNWAY_LENGTH_M), "k:", lw=1, label="3.3 % gradient")
    for mx, _my, _ in ng.MICROPHONES.values():
        ax1.axvline(mx, color="0.7", lw=0.8)
    ax1.set_ylabel("altitude, m")
    ax1.legend(fontsize=8)
    ax1.set_title("Climb-out from the runway end (600 m) to 4 km; grey: microphone stations")
    ax2.set_ylabel("rotation rate, rad/s")
    ax2.set_xlabel("range from brake release, m")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    files.append(out_dir / f"{prefix}trajectory.png")
    fig.savefig(files[-1], dpi=120)
    plt.close(fig)

    # 2. LA(t) at the microphones
    names = best["microphone_names"]
    fig, axes = plt.subplots(1, len(names), figsize=(11, 3.6), sharey=True)
    for p, label, c in pair:
        hist = p["noise_history"]
        tr, la = np.asarray(hist["reception_time_s"]), np.asarray(hist["la_dba"])
        for j, ax in enumerate(np.atleast_1d(axes)):
            ax.plot(tr[:, j], la[:, j], color=c, label=f"{label} (LAmax "
                    f"{p['lamax_db'][names[j]]:.1f}, SEL {p['sel_db'][names[j]]:.1f})")
    top = max(max(p["lamax_db"].values()) for p, _, _ in pair)
    for j, ax in enumerate(np.atleast_1d(axes)):
        # far up- and downrange the microphone is near the rotor axis, where the tones of a
        # rotor in axial flow vanish; levels 50 dB below the peak are not shown
        ax.set_ylim(top - 50.0, top + 5.0)
        ax.set_title(names[j], fontsize=9)
        ax.set_xlabel("reception time, s")
        ax.legend(fontsize=7)
    np.atleast_1d(axes)[0].set_ylabel("LA, dB(A)")
    fig.tight_layout()
    files.append(out_dir / f"{prefix}la_history.png")
    fig.savefig(files[-1], dpi=120)
    plt.close(fig)

    # 3. the front
    pts = sorted(_converged(data), key=lambda p: p["lamax_constrained_db"])
    lam = [p["lamax_constrained_db"] for p in pts]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8))
    ax1.plot(lam, [100 * p["efficiency"] for p in pts], "o-")
    ax1.set_xlabel("LAmax at the centreline microphone, dB(A)")
    ax1.set_ylabel("cruise efficiency, %")
    ax2.plot(lam, [p["mission_energy_j"] / 1e6 for p in pts], "o-", label="mission")
    ax2b = ax2.twinx()
    ax2b.plot(lam, [p["climb_energy_j"] / 1e6 for p in pts], "s--", color="C1",
              label="climb-out")
    ax2.set_xlabel("LAmax at the centreline microphone, dB(A)")
    ax2.set_ylabel("mission shaft energy, MJ")
    ax2b.set_ylabel("climb-out shaft energy, MJ", color="C1")
    ax1.set_title("Front: cruise efficiency")
    ax2.set_title("Front: energy (objective)")
    fig.tight_layout()
    files.append(out_dir / f"{prefix}front.png")
    fig.savefig(files[-1], dpi=120)
    plt.close(fig)

    # 4. ground map of SEL
    xs = np.arange(1000.0, trajectory.X_FINAL_M + 1.0, map_spacing)
    ys = np.arange(-900.0, 900.0 + 1.0, map_spacing)
    gx, gy = np.meshgrid(xs, ys)
    mics = np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, 1.2)], axis=1)
    # nodes every ~34 m: the overhead peak under the track is narrow (the tones of a rotor in
    # axial flow vanish on its axis), so coarser nodes alias the SEL along the centreline
    grid = np.linspace(-1.0, 1.0, map_nodes)
    maps = [noise_from_record(p, mics, num_segments=num_segments, airfoil=airfoil,
                              out_ptau=grid)["sel"].reshape(gx.shape) for p, _, _ in pair]
    lo = np.floor(min(m.min() for m in maps))
    hi = np.ceil(max(m.max() for m in maps))
    levels = np.arange(lo, hi + 1.0, 2.0)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, m, (_p, label, _) in zip(axes, maps, pair, strict=True):
        cs = ax.contourf(gx, gy, m, levels=levels, cmap="viridis")
        ax.contour(gx, gy, m, levels=levels, colors="k", linewidths=0.3)
        for mx, my, _ in ng.MICROPHONES.values():
            ax.plot(mx, my, "w^", ms=6)
        ax.set_title(f"SEL (tones), {label} design", fontsize=10)
        ax.set_xlabel("x from brake release, m")
    axes[0].set_ylabel("y (left), m")
    fig.colorbar(cs, ax=axes, label="SEL, dB(A)")
    files.append(out_dir / f"{prefix}ground_map.png")
    fig.savefig(files[-1], dpi=120)
    plt.close(fig)
    if "la_total_dba" in best["noise_history"]:
        files += plot_heard(pair, out_dir, plt, prefix)
    return files


def plot_heard(pair, out_dir, plt, prefix=PREFIX):
    """LA(t) tones vs total at the centreline microphone (both designs), and the one-third-
    octave spectrogram of the total there (band x reception time) for each design."""
    from propnoise.cases.takeoff.problem import CENTRELINE

    files = []
    c = CENTRELINE
    name = pair[0][0]["microphone_names"][c]
    fig, ax = plt.subplots(figsize=(7, 4))
    for p, label, col in pair:
        h = p["noise_history"]
        tr = np.asarray(h["reception_time_s"])[:, c]
        ax.plot(tr, np.asarray(h["la_dba"])[:, c], "--", color=col,
                label=f"{label}, tones (LAmax {p['lamax_db'][name]:.1f})")
        ax.plot(tr, np.asarray(h["la_total_dba"])[:, c], "-", color=col,
                label=f"{label}, tones + broadband (LAmax {p['lamax_total_db'][name]:.1f})")
    top = max(max(p["lamax_total_db"].values()) for p, _, _ in pair)
    ax.set_ylim(top - 45.0, top + 5.0)
    ax.set_xlabel("reception time, s")
    ax.set_ylabel("LA, dB(A)")
    ax.set_title(f"{name}: what is heard (two propellers)", fontsize=10)
    ax.legend(fontsize=7)
    fig.tight_layout()
    files.append(Path(out_dir) / f"{prefix}la_total_history.png")
    fig.savefig(files[-1], dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(1, len(pair), figsize=(11, 4), sharey=True)
    spls = [np.asarray(p["noise_history"]["spl_total_centreline_db"]) for p, _, _ in pair]
    hi = np.ceil(max(s.max() for s in spls))
    for ax, (p, label, _), spl in zip(np.atleast_1d(axes), pair, spls, strict=True):
        h = p["noise_history"]
        tr = np.asarray(h["reception_time_s"])[:, c]
        f = np.asarray(h["band_hz"], dtype=float)
        keep = (tr > tr[np.argmax(spl.max(axis=1))] - 25.0) & \
            (tr < tr[np.argmax(spl.max(axis=1))] + 25.0)
        mesh = ax.pcolormesh(tr[keep], f, spl[keep].T, shading="nearest", cmap="magma",
                             vmin=hi - 60.0, vmax=hi)
        ax.set_yscale("log")
        ax.set_xlabel("reception time, s")
        ax.set_title(f"{label}: one-third-octave SPL, {name}", fontsize=9)
    np.atleast_1d(axes)[0].set_ylabel("band centre, Hz")
    fig.colorbar(mesh, ax=axes, label="band SPL (tones + broadband), dB")
    files.append(Path(out_dir) / f"{prefix}spectrogram.png")
    fig.savefig(files[-1], dpi=120)
    plt.close(fig)
    return files


def main(argv=None):
    import argparse

    parser = argparse.ArgumentParser(description="redraw the take-off figures")
    parser.add_argument("results", help="folder holding results.json")
    parser.add_argument("--output", default=None, help="figure folder (default: results)")
    args = parser.parse_args(argv)
    data = json.loads((Path(args.results) / "results.json").read_text())
    settings = json.loads((Path(args.results) / "sweep_settings.json").read_text())
    airfoil = x57.analytic_mh117_fit()[0] if settings.get("airfoil") == "analytic" else None
    for f in plot_front(data, args.output or args.results, airfoil=airfoil,
                        num_segments=settings.get("num_segments", 5)):
        print(f)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
