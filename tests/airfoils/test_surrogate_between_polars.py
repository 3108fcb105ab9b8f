"""Between two tabulated Reynolds numbers the fit must interpolate, not oscillate.

Reference: the XFOIL polars themselves. At the geometric mid-point of every pair of adjacent
tabulated Reynolds numbers, for attached-flow angles both polars cover, the fitted cl and cd
must lie inside the envelope of the two neighbouring polars (with a small margin). A fit that
overshoots between data lines makes an optimizer avoid (or seek) chords whose Reynolds number
falls there, which is how this defect was found.
"""

import numpy as np

from propnoise.airfoils.polar_file import read_polar_file
from propnoise.airfoils.table_airfoil import _resolve_polar

CL_MARGIN = 0.03
CD_MARGIN = 0.10  # relative


def test_fit_stays_within_the_neighbouring_polars(mh117_incompressible):
    table = read_polar_file(_resolve_polar("mh117"))
    alpha_deg = np.arange(-2.0, 8.01, 0.5)  # attached flow at every tabulated Re
    failures = []
    for k in range(len(table.reynolds) - 1):
        re_lo, re_hi = table.reynolds[k], table.reynolds[k + 1]
        a = np.radians(alpha_deg)
        cl_lo = np.interp(a, table.alpha[k], table.cl[k])
        cl_hi = np.interp(a, table.alpha[k + 1], table.cl[k + 1])
        cd_lo = np.interp(a, table.alpha[k], table.cd[k])
        cd_hi = np.interp(a, table.alpha[k + 1], table.cd[k + 1])
        re_mid = np.sqrt(re_lo * re_hi)
        r = mh117_incompressible.evaluate(a, np.full(a.shape, re_mid), np.zeros(a.shape))
        cl_bad = ((r.cl < np.minimum(cl_lo, cl_hi) - CL_MARGIN)
                  | (r.cl > np.maximum(cl_lo, cl_hi) + CL_MARGIN))
        cd_bad = ((r.cd < np.minimum(cd_lo, cd_hi) * (1 - CD_MARGIN))
                  | (r.cd > np.maximum(cd_lo, cd_hi) * (1 + CD_MARGIN)))
        for i in np.flatnonzero(cl_bad | cd_bad):
            failures.append(
                f"Re {re_mid:.3g} alpha {alpha_deg[i]:+.1f} deg: cl {r.cl[i]:.3f} "
                f"(polars {cl_lo[i]:.3f}, {cl_hi[i]:.3f}), cd {r.cd[i]:.4f} "
                f"(polars {cd_lo[i]:.4f}, {cd_hi[i]:.4f})")
    assert not failures, f"{len(failures)} points outside the envelope:\n" + "\n".join(
        failures[:15])
