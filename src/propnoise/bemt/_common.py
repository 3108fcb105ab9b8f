"""Options and sparsity helpers shared by the BEMT components."""

import numpy as np

from propnoise.errors import check_positive_option


def declare_size_options(options, radial=True):
    """Declare ``num_nodes`` (and ``num_radial``) options."""
    options.declare("num_nodes", default=1, types=int, desc="number of operating points")
    if radial:
        options.declare("num_radial", default=15, types=int, desc="number of blade elements")


def declare_section_options(options):
    """Declare the options that define the section physics."""
    options.declare("num_blades", default=3, types=int, desc="number of blades B")
    options.declare("airfoil", default=None, recordable=False,
                    desc="object with evaluate(alpha, Re, Mach) -> AirfoilCoefficients")
    options.declare("tip_loss", default=True, types=bool, desc="apply Prandtl's tip loss")
    options.declare("hub_loss", default=True, types=bool, desc="apply Prandtl's hub loss")


def validate_options(options, section=True):
    """Setup-time checks (``ValueError`` for bad options)."""
    check_positive_option("num_nodes", options["num_nodes"])
    if "num_radial" in options:
        check_positive_option("num_radial", options["num_radial"])
    if section:
        check_positive_option("num_blades", options["num_blades"])
        af = options["airfoil"]
        if af is None or not callable(getattr(af, "evaluate", None)):
            raise ValueError("option 'airfoil' must be an object with an "
                             f"evaluate(alpha, Re, Mach) method; got {af!r}")


def station_sparsity(num_nodes, num_radial):
    """(rows, cols) of d(station quantity)/d(station input) and /d(per-node input)."""
    size = num_nodes * num_radial
    diag = np.arange(size)
    node_cols = np.repeat(np.arange(num_nodes), num_radial)
    return diag, node_cols


def broadcast_inputs(inputs, names_station, names_node, shape):
    """Dict of the named inputs, per-node ones broadcast to the station ``shape``."""
    out = {name: inputs[name] for name in names_station}
    for name in names_node:
        out[name] = np.broadcast_to(inputs[name][:, None], shape)
    return out
