"""propnoise: propeller aerodynamics (BEMT) and tonal noise (compact F1A) as OpenMDAO components."""

__version__ = "0.1.0"
