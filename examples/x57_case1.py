"""X-57 cruise propeller, optimization case 1 of the paper: efficiency versus sideline OASPL.

Case 1: chord and twist only, fixed D = 1.5 m and 236 rad/s; 0 to -1 dB in 11 points.

The first point is the unconstrained optimum (its OASPL is the reference); every later point
is warm-started from the previous one. Results go to results/x57_case1/results.json (rewritten
after every point; --resume continues a killed sweep), one SqliteRecorder file per point, and
PNG figures.

    python examples/x57_case1.py [--points N] [--final-delta DB] [--output DIR]
                                 [--optimizer SLSQP|SNOPT|IPOPT] [--resume] [--no-plots]
"""

import sys

from propnoise.cases.sweep import main

if __name__ == "__main__":
    sys.exit(main(case=1))
