"""Blade element momentum theory (Ning's guaranteed-convergence method) as OpenMDAO components.

Public: :class:`BEMTGroup`, :class:`MeshComp`, :class:`BEMTComp` (the axial model in one
component, ``BEMTGroup(fused=True)``; :class:`BEMTMatrixFreeComp`, the same with
Jacobian-vector products, ``matrix_free=True``), and the parts :class:`InflowComp`,
:class:`LoadsComp`, :class:`ThrustTorqueComp`, :class:`PowerEfficiencyComp`, and for a
propeller at incidence (``num_azimuths`` > 1) :class:`HubInflowComp` and
:class:`RotorLoadsComp` (their kernels are in :mod:`propnoise.bemt.azimuth`). Plain-numpy
kernels are in :mod:`propnoise.bemt.kernels` (station inputs bundled as
:class:`propnoise.bemt.kernels.StationInputs`).
"""

from propnoise.bemt.bemt_comp import BEMTComp, BEMTMatrixFreeComp
from propnoise.bemt.bemt_group import BEMTGroup
from propnoise.bemt.hub_inflow_comp import HubInflowComp
from propnoise.bemt.inflow_comp import InflowComp
from propnoise.bemt.kernels import BEMTConvergenceError
from propnoise.bemt.loads_comp import LoadsComp
from propnoise.bemt.mesh_comp import MeshComp
from propnoise.bemt.power_efficiency_comp import PowerEfficiencyComp
from propnoise.bemt.rotor_loads_comp import RotorLoadsComp
from propnoise.bemt.thrust_torque_comp import ThrustTorqueComp

__all__ = ["BEMTGroup", "BEMTComp", "BEMTMatrixFreeComp", "MeshComp", "InflowComp",
           "LoadsComp", "ThrustTorqueComp", "PowerEfficiencyComp", "BEMTConvergenceError",
           "HubInflowComp", "RotorLoadsComp"]
