"""Which package versions made a result (recorded with every results file and study record)."""

import sys


def versions():
    """Versions of the packages that decide a result's numbers: propnoise, numpy, scipy,
    OpenMDAO (and Dymos when it is loaded)."""
    import numpy as np
    import openmdao
    import scipy

    import propnoise

    out = {"propnoise": propnoise.__version__, "numpy": np.__version__,
           "scipy": scipy.__version__, "openmdao": openmdao.__version__}
    if "dymos" in sys.modules:
        out["dymos"] = getattr(sys.modules["dymos"], "__version__", None)
    return out
