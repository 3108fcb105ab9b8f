"""Airfoils from polar tables (XFOIL data), extended past stall and fitted smoothly.

``load_airfoil("mh117")`` is the usual entry point.
"""

from importlib import resources
from pathlib import Path

import numpy as np

from propnoise.airfoils.geometry import area_coefficient, max_thickness
from propnoise.airfoils.polar_file import read_polar_file, read_selig_coordinates
from propnoise.airfoils.protocol import AirfoilCoefficients, validate_airfoil_inputs
from propnoise.airfoils.surrogate import DEFAULT_SETTINGS, load_or_fit_grid
from propnoise.airfoils.viterna import cd_max_from_aspect_ratio

#: Blade aspect ratio behind the default CDmax = 1.11 + 0.018 * 10 = 1.29.
DEFAULT_ASPECT_RATIO = 10.0

_LN10 = np.log(10.0)
_TWO_PI = 2.0 * np.pi


def airfoil_data_dirs():
    """Folders searched for named airfoils: the installed package's ``propnoise/data/airfoils``
    (wheel installs) and the source tree's ``data/airfoils`` (editable installs, checkouts)."""
    dirs = []
    try:
        packaged = Path(str(resources.files("propnoise") / "data" / "airfoils"))
        dirs.append(packaged)
    except (ModuleNotFoundError, TypeError):  # pragma: no cover - zipped installs
        pass
    dirs.append(Path(__file__).resolve().parents[3] / "data" / "airfoils")
    return [d for d in dirs if d.is_dir()]


def _resolve_polar(name_or_path):
    text = str(name_or_path)
    looks_like_path = isinstance(name_or_path, Path) or any(s in text for s in "/\\.")
    if looks_like_path:
        path = Path(name_or_path)
        if path.suffix == ".dat":
            path = path.with_suffix(".polar")
        if not path.is_file():
            raise ValueError(f"airfoil polar file '{path}' does not exist")
        return path
    for folder in airfoil_data_dirs():
        candidate = folder / f"{text}.polar"
        if candidate.is_file():
            return candidate
    available = sorted({p.stem for d in airfoil_data_dirs() for p in d.glob("*.polar")})
    raise ValueError(f"no airfoil named '{text}' (looked for '{text}.polar' in "
                     f"{[str(d) for d in airfoil_data_dirs()]}; available: {available})")


def load_airfoil(name_or_path="mh117", *, cd_max=None, aspect_ratio=None, compressibility=True,
                 cache_dir=None):
    """Load a table airfoil: XFOIL polars extended to ±180 deg and fitted smoothly.

    Parameters
    ----------
    name_or_path : str or Path
        A name in the data folder (``"mh117"``) or the path of a polar file (``*.polar``; a
        ``*.dat`` path means the ``.polar`` beside it). The coordinates are ``<stem>.dat``
        beside the polar, or the file named by its ``# coordinates:`` header line.
    cd_max : float, optional
        Drag coefficient at 90 deg for the Viterna–Janetzke extension.
    aspect_ratio : float, optional
        Blade aspect ratio giving ``cd_max = 1.11 + 0.018 * aspect_ratio``. Give at most one of
        ``cd_max`` and ``aspect_ratio``; with neither, aspect ratio 10 (cd_max = 1.29).
    compressibility : bool
        Apply the Prandtl–Glauert factor ``1/sqrt(1 - M**2)`` to lift.
    cache_dir : str or Path, optional
        Where the fitted surrogate is cached; default ``$PROPNOISE_CACHE_DIR`` or the user
        cache folder (see :func:`propnoise.airfoils.surrogate.default_cache_dir`).

    Returns
    -------
    TableAirfoil

    Raises
    ------
    ValueError
        Unknown name, missing or malformed polar/coordinate file (the message names the file
        and line), or inconsistent options.
    """
    if cd_max is not None and aspect_ratio is not None:
        raise ValueError("give at most one of cd_max and aspect_ratio")
    if cd_max is None:
        cd_max = cd_max_from_aspect_ratio(DEFAULT_ASPECT_RATIO if aspect_ratio is None
                                          else aspect_ratio)
    elif not (np.isfinite(cd_max) and cd_max > 0):
        raise ValueError(f"cd_max must be finite and > 0; got {cd_max!r}")
    polar_path = _resolve_polar(name_or_path)
    return TableAirfoil(polar_path, cd_max=float(cd_max), compressibility=compressibility,
                        cache_dir=cache_dir)


class TableAirfoil:
    """Airfoil protocol implementation backed by a polar table.

    Use :func:`load_airfoil` to build one. The model (see :mod:`propnoise.airfoils.surrogate`)
    is a C1 bicubic Hermite interpolant of an SMT RMTB fit of ``cl`` and ``log(cd)`` over
    ``(alpha, log10 Re)``, after a Viterna–Janetzke extension of each polar to ±180 deg.

    * ``alpha`` outside [-pi, pi) is wrapped (the model is periodic in the angle).
    * ``Re`` outside the table's range is clamped to it: the coefficients are held constant
      in log Re beyond the first and last tabulated Reynolds numbers, and ``d/dRe`` is zero
      there (continuous values, a kink in the Re slope at the table ends).
    * Prandtl–Glauert, when on, divides ``cl`` (and its alpha and Re derivatives) by
      ``sqrt(1 - M**2)``; ``cd`` is not corrected, so ``dcd_dMach`` is zero.
    * ``evaluate`` is complex-step safe in alpha, Re and Mach (cells are chosen from the real
      parts; the cubic patches are evaluated with the complex coordinates), so models built on
      it can check their partials with ``method="cs"``.
    * The model is C1 everywhere (value and first derivatives continuous across cells and where
      the Viterna extension meets the data); its derivatives are exact for what it evaluates.

    Accuracy of the MH117 model against the converged XFOIL points it was fitted to (tested in
    ``tests/airfoils/test_table_airfoil.py``): below the cl-max angle, |cl error| <= 0.02 at
    every Reynolds number and cd within 4 % for Re >= 2e5 (6 % at Re = 1e5, where XFOIL's own
    results jump between laminar-bubble states); over the whole converged range, for
    Re >= 5e5, |cl error| <= 0.02 and cd within 4 %. Typical (rms) cd errors are about 1 %.

    Cost: the first fit takes a few seconds (SMT RMTB + sampling), then loads from the cache in
    about 0.15 s; one evaluation of 300 points with all derivatives about 0.1-0.15 ms
    (``benchmarks/bench_airfoil.py``). The cell coefficient table takes about 33 MB.

    Attributes
    ----------
    name : str
        Airfoil name (the polar file's stem).
    area_coefficient : float
        Section area over chord squared, from the coordinates (shoelace formula).
    thickness : float
        Maximum thickness over chord, from the coordinates.
    cd_max : float
        Drag coefficient at 90 deg used by the extension.
    reynolds_range : tuple of float
        Smallest and largest tabulated Reynolds numbers.
    table : PolarTable
        The data read.
    cache_info : dict
        Where the fit is cached and whether it came from the cache.
    """

    def __init__(self, polar_path, cd_max, compressibility=True, cache_dir=None,
                 settings=None):
        self.table = read_polar_file(polar_path)
        coords_name = self.table.header.get("coordinates", f"{Path(polar_path).stem}.dat")
        coords_path = Path(polar_path).parent / coords_name
        _, xy = read_selig_coordinates(coords_path)
        self.name = Path(polar_path).stem
        self.coordinates_path = coords_path
        self.coordinates = xy
        self.area_coefficient = float(area_coefficient(xy))
        self.thickness = float(max_thickness(xy))
        self.cd_max = cd_max
        self.compressibility = bool(compressibility)
        unknown = sorted(set(settings or {}) - set(DEFAULT_SETTINGS))
        if unknown:   # a misspelt setting would silently fit with the default
            raise ValueError(f"unknown airfoil fit setting(s) {unknown}; known: "
                             f"{sorted(DEFAULT_SETTINGS)}")
        self.settings = dict(DEFAULT_SETTINGS, **(settings or {}))
        self.reynolds_range = (float(self.table.reynolds[0]), float(self.table.reynolds[-1]))
        self._grid, self.cache_info = load_or_fit_grid(self.table, cd_max, self.settings,
                                                       cache_dir, self.name)

    def __repr__(self):
        return (f"TableAirfoil({self.name!r}, Re {self.reynolds_range[0]:.3g}.."
                f"{self.reynolds_range[1]:.3g}, cd_max={self.cd_max:g}, "
                f"compressibility={self.compressibility})")

    def evaluate(self, alpha, Re, Mach):
        """Section coefficients and derivatives (see :class:`AirfoilCoefficients`).

        Parameters
        ----------
        alpha : array_like
            Angle of attack, rad (any value; wrapped into [-pi, pi)).
        Re : array_like
            Chord Reynolds number, > 0.
        Mach : array_like
            Section Mach number, 0 <= Mach < 1.

        Raises
        ------
        propnoise.errors.InputRangeError
            Non-finite alpha, Re <= 0, Mach outside [0, 1) (or non-finite Re, Mach).
        """
        alpha, Re, Mach = np.asarray(alpha), np.asarray(Re), np.asarray(Mach)
        if not (alpha.shape == Re.shape == Mach.shape):
            alpha, Re, Mach = np.broadcast_arrays(alpha, Re, Mach)
        shape = alpha.shape
        a = alpha.ravel()
        re_flat = Re.ravel()
        m = Mach.ravel()
        if a.size == 0:
            empty = np.zeros(shape, dtype=np.result_type(a, re_flat, m, float))
            return AirfoilCoefficients(*(empty.copy() for _ in range(8)))
        ar, rer, mr = np.real(a), np.real(re_flat), np.real(m)
        # Scalar tests of the extremes on the fast path (NaN fails every comparison); the
        # shared validator words the error.
        a_min, a_max = ar.min(), ar.max()
        re_min, re_max = rer.min(), rer.max()
        m_min, m_max = mr.min(), mr.max()
        if not (-np.inf < a_min and a_max < np.inf and 0.0 < re_min and re_max < np.inf
                and 0.0 <= m_min and m_max < 1.0):
            validate_airfoil_inputs(alpha, Re, Mach, f"{self.name}.evaluate")
        if a_min < -np.pi or a_max >= np.pi:
            a = a - _TWO_PI * np.floor((ar + np.pi) / _TWO_PI)

        g = self._grid
        y = np.log10(re_flat)
        all_inside = np.log10(re_min) > g.y0 and np.log10(re_max) < g.y_max
        if not all_inside:
            yr = np.real(y)
            inside = (yr > g.y0) & (yr < g.y_max)
            y = np.where(yr <= g.y0, g.y0, np.where(yr >= g.y_max, g.y_max, y))
        R = g.evaluate_rows(a, y)
        cl, log_cd, dcl_dy, dlogcd_dy, dcl_da, dlogcd_da = R

        cd = np.exp(log_cd)
        dy_dre = (1.0 / _LN10) / re_flat
        if not all_inside:
            dy_dre = dy_dre * inside            # held constant beyond the table's Re range
        dcl_dre = dcl_dy * dy_dre
        dcd_dre = cd * dlogcd_dy * dy_dre
        dcd_da = cd * dlogcd_da
        if self.compressibility:
            inv_beta = 1.0 / np.sqrt(1.0 - m * m)
            cl = cl * inv_beta
            dcl_dm = cl * (m * inv_beta * inv_beta)
            dcl_da = dcl_da * inv_beta
            dcl_dre = dcl_dre * inv_beta
        else:
            dcl_dm = np.zeros_like(cl * m)
        dcd_dm = np.zeros_like(dcl_dm)
        return AirfoilCoefficients(
            cl=cl.reshape(shape), cd=cd.reshape(shape),
            dcl_dalpha=dcl_da.reshape(shape), dcd_dalpha=dcd_da.reshape(shape),
            dcl_dRe=dcl_dre.reshape(shape), dcd_dRe=dcd_dre.reshape(shape),
            dcl_dMach=dcl_dm.reshape(shape), dcd_dMach=dcd_dm.reshape(shape))
