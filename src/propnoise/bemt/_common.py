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


def section_kwargs(options):
    """The section-physics options as keyword arguments of the kernels and components."""
    return dict(num_blades=options["num_blades"], airfoil=options["airfoil"],
                tip_loss=options["tip_loss"], hub_loss=options["hub_loss"])


def loss_dependent_inputs(options, names):
    """``names`` without ``Rhub``/``Rtip`` when their loss is off (they then enter nowhere)."""
    off = {"Rhub": not options["hub_loss"], "Rtip": not options["tip_loss"]}
    return tuple(k for k in names if not off.get(k, False))


def add_station_inputs(comp, num_nodes, num_radial):
    """Declare the geometry and operating-point inputs shared by the section components.

    ``radii``, ``chord`` [m], ``theta`` [rad] of shape (num_nodes, num_radial); ``Rhub``,
    ``Rtip`` [m], ``v`` [m/s], ``omega`` [rad/s], ``rho`` [kg/m**3], ``mu`` [Pa*s], ``c0`` [m/s]
    of shape (num_nodes,). Defaults are an X-57-like blade in cruise.
    """
    n, nr = num_nodes, num_radial
    comp.add_input("radii", val=np.linspace(0.2, 0.7, nr) * np.ones((n, 1)), units="m")
    comp.add_input("chord", val=0.1 * np.ones((n, nr)), units="m")
    comp.add_input("theta", val=0.5 * np.ones((n, nr)), units="rad")
    comp.add_input("Rhub", val=0.15 * np.ones(n), units="m")
    comp.add_input("Rtip", val=0.75 * np.ones(n), units="m")
    comp.add_input("v", val=50.0 * np.ones(n), units="m/s")
    comp.add_input("omega", val=200.0 * np.ones(n), units="rad/s")
    comp.add_input("rho", val=1.225 * np.ones(n), units="kg/m**3")
    comp.add_input("mu", val=1.81e-5 * np.ones(n), units="Pa*s")
    comp.add_input("c0", val=340.0 * np.ones(n), units="m/s")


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
