"""propnoise: propeller aerodynamics (BEMT) and tonal noise (compact F1A) as OpenMDAO components."""

__version__ = "0.1.0"

__all__ = ["PropellerNoiseGroup", "__version__"]


def __getattr__(name):
    # Lazy so that `import propnoise` does not import OpenMDAO and every discipline.
    if name == "PropellerNoiseGroup":
        from propnoise.propeller import PropellerNoiseGroup

        return PropellerNoiseGroup
    raise AttributeError(f"module 'propnoise' has no attribute {name!r}")
