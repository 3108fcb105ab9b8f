"""Airfoil section models: the protocol BEMT calls, an analytic airfoil, and (MH117) tables."""

from propnoise.airfoils.protocol import Airfoil, AirfoilCoefficients, validate_airfoil_inputs
from propnoise.airfoils.analytic import AnalyticAirfoil

__all__ = ["Airfoil", "AirfoilCoefficients", "validate_airfoil_inputs", "AnalyticAirfoil"]
