"""propnoise.acoustics: compact F1A tonal noise on a rotating lifting line, and its metrics."""

from .a_weighting import a_weighting_db
from .acoustic_pressure_comp import AcousticPressureComp
from .blade_loads_comp import BladeLoadsComp
from .f1a_dipole_comp import F1ADipoleComp
from .f1a_group import F1AGroup
from .f1a_kernels import f1a_pressure, observer_times, solve_emission_times
from .f1a_monopole_comp import F1AMonopoleComp
from .harmonics_comp import HarmonicsComp
from .lifting_line_comp import LiftingLineComp
from .oaspl_comp import OASPLComp, oaspl

__all__ = ["AcousticPressureComp", "BladeLoadsComp", "F1ADipoleComp", "F1AGroup",
           "F1AMonopoleComp", "HarmonicsComp", "LiftingLineComp", "OASPLComp",
           "a_weighting_db", "f1a_pressure", "oaspl", "observer_times", "solve_emission_times"]
