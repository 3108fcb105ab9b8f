#!/usr/bin/env python3
"""Regenerate the MH117 polars in ``data/airfoils/mh117.polar`` by running XFOIL.

ONLY FOR REGENERATING DATA. Running propnoise never needs XFOIL; this script does. It needs
XFOIL 6.99 (Debian/Ubuntu package ``xfoil``) and, because XFOIL opens an X display even with
plotting switched off, ``xvfb-run`` (package ``xvfb``)::

    sudo apt-get install xfoil xvfb
    python scripts/generate_mh117_polars.py            # writes data/airfoils/mh117.polar

What it does, for each Reynolds number of the grid (Ncrit 9, Mach 0, XFOIL's own repaneling):

* sweeps alpha upward from 0 deg to ``--alpha-max`` and, in a fresh XFOIL session, downward
  from 0 deg to ``--alpha-min`` (starting from attached flow at 0 deg both ways, each point
  from the previous solution, is what lets XFOIL converge far into stall);
* keeps only the points XFOIL itself accumulated into its polar, i.e. the converged ones.
  Points whose viscous iteration did not converge within the iteration limit are dropped,
  never filled in; their number is written into the file header for each Reynolds number.

The output is one whitespace-separated table with a ``#`` header recording the XFOIL version,
Ncrit, Mach, iteration limit, the Reynolds grid, the date and the command line. Its columns are
``Re alpha_deg cl cd cdp cm xtr_top xtr_bot``, sorted by Re and then alpha.
"""

import argparse
import concurrent.futures
import datetime
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
DEFAULT_COORDS = REPO / "data" / "airfoils" / "mh117.dat"
DEFAULT_OUTPUT = REPO / "data" / "airfoils" / "mh117.polar"
# Dense enough in log Re that the smooth fit has data on both sides of every interval it
# interpolates (with 7 levels, 2e5..5e5 was a 0.4-decade gap and the fit oscillated there).
DEFAULT_RE = [1e5, 1.25e5, 1.5e5, 2e5, 3e5, 4e5, 5e5, 7e5, 1e6, 1.5e6, 2e6, 2.5e6, 3e6]
COLUMNS = ["Re", "alpha_deg", "cl", "cd", "cdp", "cm", "xtr_top", "xtr_bot"]


def xfoil_commands(coords, re_number, ncrit, mach, iter_limit, alpha_end, step, polar):
    """The keystrokes of one XFOIL session: a sweep from alpha = 0 to ``alpha_end``."""
    lines = [
        # No "PLOP / G F": switching graphics off makes the Debian build of XFOIL 6.99 die
        # with SIGFPE at the first operating point, so the plot window goes to xvfb instead.
        f"LOAD {coords}",
        "PANE",                          # XFOIL's default repaneling (160 panels)
        "OPER",
        f"VISC {re_number:.6g}",
        f"MACH {mach:g}",
        "VPAR", f"N {ncrit:g}", "",
        f"ITER {iter_limit:d}",
        "PACC", polar, "",
        f"ASEQ 0 {alpha_end:g} {step:g}",
        "PACC",
        "", "QUIT",
    ]
    return "\n".join(lines) + "\n"


def read_xfoil_polar(path):
    """Rows (alpha, CL, CD, CDp, CM, Top_Xtr, Bot_Xtr) of an XFOIL polar save file."""
    text = Path(path).read_text().splitlines()
    for i, line in enumerate(text):
        if line.strip().startswith("------"):
            header = text[i - 1].split()
            body = [ln.split() for ln in text[i + 1:] if ln.strip()]
            break
    else:
        return np.zeros((0, 7)), ""
    want = ["alpha", "CL", "CD", "CDp", "CM", "Top_Xtr", "Bot_Xtr"]
    idx = [header.index(w) for w in want]
    rows = np.array([[float(r[j]) for j in idx] for r in body]) if body else np.zeros((0, 7))
    version = ""
    for line in text[:5]:
        m = re.search(r"XFOIL\s+Version\s+([0-9.]+)", line)
        if m:
            version = m.group(1)
    return rows, version


def run_sweep(xfoil, xvfb, coords, re_number, alpha_end, step, args):
    """One fresh XFOIL session sweeping from 0 deg to ``alpha_end``; converged rows only."""
    with tempfile.TemporaryDirectory(prefix="xf") as tmp:
        shutil.copy(coords, Path(tmp) / "foil.dat")
        cmds = xfoil_commands("foil.dat", re_number, args.ncrit, args.mach, args.iter,
                              alpha_end, step, "sweep.pol")
        # XFOIL occasionally loops forever deep in stall at low Re; its polar file already
        # holds every point converged before that, so on a timeout the session is killed
        # (whole process group: xvfb-run, Xvfb, xfoil) and the rest of the sweep is dropped.
        proc = subprocess.Popen([xvfb, "-a", xfoil], stdin=subprocess.PIPE,
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                cwd=tmp, start_new_session=True)
        stopped = ""
        try:
            out, _ = proc.communicate(cmds, timeout=args.timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            out, _ = proc.communicate()
            stopped = f"hung and was killed after {args.timeout:g} s"
        if "SIGFPE" in out:
            # XFOIL can also die (SIGFPE) deep in stall. As with a hang, the points it had
            # converged are in its polar file and kept; the rest of the sweep is dropped and
            # the header says so, so the truncation is never silent.
            stopped = "crashed (SIGFPE)"
        rows, version = read_xfoil_polar(Path(tmp) / "sweep.pol")
        return rows, version, stopped


def run_one(xfoil, xvfb, coords, re_number, args):
    """Both sweeps outward from 0 deg (each from a fresh start), merged and sorted."""
    pos, version, pos_to = run_sweep(xfoil, xvfb, coords, re_number, args.alpha_max, args.step,
                                     args)
    neg, _, neg_to = run_sweep(xfoil, xvfb, coords, re_number, args.alpha_min, -args.step, args)
    neg = neg[neg[:, 0] < -1e-9]           # alpha = 0 comes from the upward sweep
    rows = np.vstack([neg, pos])
    rows = rows[np.argsort(rows[:, 0])]
    keep = np.concatenate([[True], np.diff(rows[:, 0]) > 1e-9])
    rows = rows[keep]
    requested = np.concatenate([np.arange(0.0, args.alpha_max + 1e-9, args.step),
                                -np.arange(args.step, -args.alpha_min + 1e-9, args.step)])
    missing = [float(a) for a in np.sort(requested)
               if not np.any(np.abs(rows[:, 0] - a) < 1e-6)]
    timeouts = [f"{s} sweep, where XFOIL {t}" for s, t in (("upward", pos_to),
                                                           ("downward", neg_to)) if t]
    return rows, version, missing, timeouts


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--coords", type=Path, default=DEFAULT_COORDS)
    p.add_argument("--output", type=Path, default=DEFAULT_OUTPUT)
    p.add_argument("--re", type=float, nargs="+", default=DEFAULT_RE)
    p.add_argument("--ncrit", type=float, default=9.0)
    p.add_argument("--mach", type=float, default=0.0)
    p.add_argument("--iter", type=int, default=200, help="XFOIL viscous iteration limit")
    p.add_argument("--alpha-min", type=float, default=-10.0)
    p.add_argument("--alpha-max", type=float, default=22.0)
    p.add_argument("--step", type=float, default=0.25)
    p.add_argument("--timeout", type=float, default=60.0,
                   help="seconds after which a hung XFOIL session is killed")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                   help="Reynolds numbers run at once (each is an independent XFOIL session)")
    args = p.parse_args(argv)

    xfoil, xvfb = shutil.which("xfoil"), shutil.which("xvfb-run")
    if xfoil is None or xvfb is None:
        sys.exit("This script needs XFOIL and xvfb-run (apt-get install xfoil xvfb); it is only "
                 "for regenerating data/airfoils/mh117.polar - propnoise itself never runs XFOIL.")

    blocks, versions, dropped, timed_out = [], set(), {}, {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        results = list(pool.map(lambda r: run_one(xfoil, xvfb, args.coords.resolve(), r, args),
                                args.re))
    for re_number, (rows, version, missing, timeouts) in zip(args.re, results):
        if timeouts:
            print(f"Re = {re_number:.3g}: XFOIL stopped early in the {' and the '.join(timeouts)};"
                  " the points after that are dropped")
        timed_out[re_number] = timeouts
        versions.add(version)
        dropped[re_number] = missing
        print(f"Re = {re_number:.3g}: {len(rows)} converged points, {len(missing)} unconverged "
              f"dropped,"
              f" alpha {rows[:, 0].min():.2f}..{rows[:, 0].max():.2f} deg")
        blocks.append(np.column_stack([np.full(len(rows), re_number), rows]))

    command = "python " + " ".join(shlex.quote(a) for a in
                                   [os.path.relpath(__file__, REPO)] + sys.argv[1:])
    header = [
        f"{args.coords.stem.upper()} polars computed by XFOIL (scripts/generate_mh117_polars.py)",
        f"coordinates: {args.coords.name}",
        f"xfoil_version: {','.join(sorted(v for v in versions if v)) or 'unknown'}",
        f"ncrit: {args.ncrit:g}",
        f"mach: {args.mach:g}",
        f"iter_limit: {args.iter}",
        "paneling: XFOIL PANE default",
        f"alpha_sweep_deg: 0 -> {args.alpha_max:g} and 0 -> {args.alpha_min:g} in steps of"
        f" {args.step:g}, each sweep a fresh XFOIL session",
        "reynolds: " + " ".join(f"{r:.6g}" for r in args.re),
        *[f"unconverged_dropped_at_Re_{r:.6g}: {len(m)} points, alpha_deg = "
          + (" ".join(f"{a:g}" for a in m) or "none")
          + (f" (stopped early in the {' and the '.join(timed_out[r])})"
             if timed_out[r] else "")
          for r, m in dropped.items()],
        f"date: {datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')}",
        f"command: {command}",
        "Only converged XFOIL points are listed; unconverged ones were dropped, never filled in.",
        "columns: " + " ".join(COLUMNS),
    ]
    data = np.vstack(blocks)
    with open(args.output, "w") as f:
        for line in header:
            f.write(f"# {line}\n")
        for r in data:
            f.write(f"{r[0]:10.4e} {r[1]:8.3f} {r[2]:8.4f} {r[3]:9.5f} {r[4]:9.5f} {r[5]:8.4f}"
                    f" {r[6]:7.4f} {r[7]:7.4f}\n")
    print(f"wrote {args.output} ({len(data)} points)")


if __name__ == "__main__":
    main()
