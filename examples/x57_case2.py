"""X-57 cruise propeller, optimization case 2 of the paper: efficiency versus sideline OASPL.

Case 2: also diameter (0.75 m to --diameter-max, default 2.25 m) and rotation rate; 0 to -5 dB in 11 points.
Run with --diameter-max 3.0 for the paper's larger-diameter variant (results/x57_case2_dmax3/),
and --compare results/x57_case2_dmax3 to draw both fronts on one figure.

The first point is the unconstrained optimum (its OASPL is the reference); every later point
is warm-started from the previous one. Results go to results/x57_case2/results.json (rewritten
after every point; --resume continues a killed sweep), one SqliteRecorder file per point, and
PNG figures.

    python examples/x57_case2.py [--points N] [--final-delta DB] [--output DIR]
                                 [--optimizer SLSQP|SNOPT|IPOPT] [--resume] [--no-plots]
"""

import sys

from propnoise.cases.sweep import main

if __name__ == "__main__":
    sys.exit(main(case=2))
