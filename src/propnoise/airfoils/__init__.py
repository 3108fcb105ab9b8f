"""Airfoil section models: the protocol BEMT calls, an analytic airfoil, and table airfoils
(MH117 XFOIL polars with a Viterna–Janetzke extension and a smooth SMT-based surrogate)."""

from propnoise.airfoils.protocol import Airfoil, AirfoilCoefficients, validate_airfoil_inputs
from propnoise.airfoils.analytic import AnalyticAirfoil
from propnoise.airfoils.table_airfoil import TableAirfoil, airfoil_data_dirs, load_airfoil
from propnoise.airfoils.viterna import cd_max_from_aspect_ratio, extend_polar, viterna_extension
from propnoise.airfoils.viterna_comp import ViternaComp
from propnoise.airfoils.geometry import area_coefficient

__all__ = ["Airfoil", "AirfoilCoefficients", "validate_airfoil_inputs", "AnalyticAirfoil",
           "TableAirfoil", "airfoil_data_dirs", "load_airfoil", "cd_max_from_aspect_ratio",
           "extend_polar", "viterna_extension", "ViternaComp", "area_coefficient"]
