"""propnoise.atmosphere: the ISA troposphere (altitude -> rho, c0, mu) as a kernel and a component."""

from propnoise.atmosphere.isa import ISAState, isa_troposphere
from propnoise.atmosphere.isa_atmosphere_comp import ISAAtmosphereComp

__all__ = ["ISAState", "isa_troposphere", "ISAAtmosphereComp"]
