"""F1AGroup's public interface (issue 4, item 1) and its observer-time window (item 3)."""

import numpy as np
import openmdao.api as om
import pytest

from propnoise.acoustics import F1AGroup

NN, NR, NB, NO, NT = 2, 4, 3, 2, 10

INPUTS = {  # promoted name: (shape, units)
    "radii": ((NN, NR), "m"), "dradii": ((NN, NR), "m"), "chord": ((NN, NR), "m"),
    "Np": ((NN, NR), "N/m"), "Tp": ((NN, NR), "N/m"), "omega": ((NN,), "rad/s"),
    "v": ((NN,), "m/s"), "c0": ((NN,), "m/s"), "rho": ((NN,), "kg/m**3"),
    "observer_position": ((NN, NO, 3), "m"),
}
OUTPUTS = {
    "t": ((NN, NO, NT), "s"), "p_thickness": ((NN, NO, NT), "Pa"),
    "p_loading": ((NN, NO, NT), "Pa"), "p": ((NN, NO, NT), "Pa"), "oaspl": ((NN, NO), None),
    "spl_harmonics": ((NN, NO, (NT - 1) // 2), None), "oaspl_a": ((NN, NO), None),
}


def _problem(observer_motion):
    prob = om.Problem()
    prob.model.add_subsystem("f1a", F1AGroup(num_nodes=NN, num_radial=NR, num_blades=NB,
                                             num_observers=NO, num_times=NT,
                                             observer_motion=observer_motion,
                                             area_coefficient=0.06), promotes=["*"])
    prob.setup()
    prob.set_val("radii", np.tile(np.linspace(0.2, 0.6, NR), (NN, 1)))
    prob.set_val("chord", 0.08)
    prob.set_val("omega", [180.0, 260.0])
    prob.set_val("v", [0.0, 40.0])
    prob.set_val("observer_position", np.array([[0.0, 0.0, -8.0], [3.0, 4.0, 1.0]])[None]
                 .repeat(NN, axis=0))
    prob.run_model()
    return prob


@pytest.mark.parametrize("observer_motion", ["with_hub", "stationary"])
def test_promoted_interface_names_shapes_units(observer_motion):
    prob = _problem(observer_motion)
    ins = {m["prom_name"]: m for _, m in prob.model.f1a.list_inputs(
        out_stream=None, prom_name=True, shape=True, units=True)}
    outs = {m["prom_name"]: m for _, m in prob.model.f1a.list_outputs(
        out_stream=None, prom_name=True, shape=True, units=True)}
    public_out = {k: v for k, v in outs.items() if "." not in k}
    # promoted inputs fed from outside (t, p, ... are inputs fed by the group's own outputs)
    public_in = {k: v for k, v in ins.items() if "." not in k and k not in public_out}
    assert set(public_in) == set(INPUTS)
    assert set(public_out) == set(OUTPUTS)
    for table, meta in ((INPUTS, public_in), (OUTPUTS, public_out)):
        for name, (shape, units) in table.items():
            assert meta[name]["shape"] == shape, name
            assert meta[name]["units"] == units, name


@pytest.mark.parametrize("observer_motion", ["with_hub", "stationary"])
def test_time_grid_is_one_blade_passage_without_endpoint(observer_motion):
    prob = _problem(observer_motion)
    t = prob.get_val("t")
    omega = prob.get_val("omega")
    period = 2.0 * np.pi / (NB * omega)
    expected = period[:, None, None] * np.arange(NT)[None, None, :] / NT
    np.testing.assert_allclose(t, np.broadcast_to(expected, t.shape), rtol=1e-15, atol=0)
    assert np.all(np.isfinite(prob.get_val("p"))) and np.ptp(prob.get_val("p")) > 0


def test_total_pressure_is_thickness_plus_loading_and_oaspl_its_level():
    prob = _problem("with_hub")
    p = prob.get_val("p")
    np.testing.assert_allclose(p, prob.get_val("p_thickness") + prob.get_val("p_loading"),
                               rtol=1e-15, atol=0)
    dev = p - p.mean(axis=-1, keepdims=True)
    np.testing.assert_allclose(prob.get_val("oaspl"),
                               10 * np.log10(np.mean(dev**2, axis=-1) / 20e-6**2), rtol=1e-13)
