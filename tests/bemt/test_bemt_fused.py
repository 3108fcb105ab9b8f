"""BEMTComp (the axial BEMT in one component, BEMTGroup(fused=True)) against the four parts.

The parts (InflowComp -> LoadsComp -> ThrustTorqueComp -> PowerEfficiencyComp, each checked
on its own by complex step elsewhere) are the independent reference: the fused component must
give the same outputs bit for bit and the same totals to rounding, and nothing it keeps
between calls (the warm-start phi, any cached section evaluation) may leak into a result at
other inputs.
"""

import numpy as np
import openmdao.api as om
import pytest
from bemt_cases import AIRFOIL, x57_problem
from openmdao.utils.assert_utils import assert_check_partials

from propnoise.bemt import BEMTComp, BEMTGroup, BEMTMatrixFreeComp

OUTPUTS = ["phi", "alpha", "cl", "cd", "Np", "Tp", "thrust", "torque", "power", "efficiency"]
WRT = ["radii", "dradii", "chord", "theta", "Rhub", "Rtip", "v", "omega", "rho", "mu", "c0"]
OPTIONS = [dict(), dict(integration="trapezoid"), dict(hub_loss=False),
           dict(tip_loss=False, hub_loss=False, integration="trapezoid")]


def _problems(variants, **opts):
    """Two-node X-57 problems, one per dict of group options in ``variants``, run."""
    out = []
    for variant in variants:
        p = x57_problem(num_nodes=2, **variant, **opts)
        p["v"] = [77.2, 35.0]
        p["omega"] = [236.0, 190.0]
        p.run_model()
        out.append(p)
    return out


def _pair(**opts):
    return _problems([dict(fused=True), dict(fused=False)], **opts)


def _assert_same_outputs_and_totals(p, ref, rtol):
    """Outputs bit for bit; every total within ``rtol`` of the largest entry of ``ref``'s."""
    for name in OUTPUTS:
        np.testing.assert_array_equal(p[name], ref[name], err_msg=name)
    J1 = p.compute_totals(of=OUTPUTS, wrt=WRT)
    for key, val in ref.compute_totals(of=OUTPUTS, wrt=WRT).items():
        scale = max(np.max(np.abs(val)), 1e-300)
        assert np.max(np.abs(J1[key] - val)) <= rtol * scale, key


@pytest.mark.parametrize("opts", OPTIONS)
def test_fused_outputs_are_the_parts_bit_for_bit_and_totals_agree(opts):
    _assert_same_outputs_and_totals(*_pair(**opts), rtol=1e-12)


@pytest.mark.parametrize("cls", [BEMTComp, BEMTMatrixFreeComp])
@pytest.mark.parametrize("opts", OPTIONS)
def test_bemt_comp_partials_complex_step(opts, cls):
    """Sparse partials, and the matrix-free products (forward and reverse), by complex step."""
    rng = np.random.default_rng(5)
    n, nr = 2, 5
    p = om.Problem(reports=False)
    p.model.add_subsystem("c", cls(num_nodes=n, num_radial=nr, num_blades=3, airfoil=AIRFOIL,
                                   **opts))
    p.setup(force_alloc_complex=True)
    p["c.Rhub"], p["c.Rtip"] = [0.15, 0.2], [0.75, 0.8]
    frac = (np.arange(nr) + 0.5) / nr
    p["c.radii"] = p["c.Rhub"][:, None] + (p["c.Rtip"] - p["c.Rhub"])[:, None] * frac
    p["c.dradii"] = rng.uniform(0.1, 0.14, (n, nr))
    p["c.chord"] = rng.uniform(0.06, 0.14, (n, nr))
    p["c.theta"] = np.deg2rad(60.0 - 35.0 * frac) + rng.uniform(-0.05, 0.05, (n, nr))
    p["c.v"], p["c.omega"] = [70.0, 30.0], [240.0, 180.0]
    p.run_model()
    data = p.check_partials(method="cs", out_stream=None)
    assert_check_partials(data, atol=1e-8, rtol=1e-8)
    if cls is BEMTMatrixFreeComp:  # both directions of the products were checked
        assert {"J_fwd", "J_rev"} <= set(data["c"][("thrust", "chord")])


def _fresh(values):
    p = x57_problem(num_nodes=1, fused=True)
    for k, val in values.items():
        p[k] = val
    p.run_model()
    return p


@pytest.mark.parametrize("name,scale", [("v", 0.6), ("omega", 1.2), ("chord", 1.3),
                                        ("theta", 0.9), ("rho", 0.8), ("Rtip", 1.05)])
def test_no_stale_values_after_an_input_change(name, scale):
    """Change one input between calls: outputs and totals are those of a new problem at the
    new inputs (nothing computed at the old inputs is reused)."""
    design, outs = ["chord", "theta", "omega", "v", "Rhub", "Rtip"], OUTPUTS
    p = x57_problem(num_nodes=1, fused=True)
    p.run_model()
    p.compute_totals(of=outs, wrt=design)
    old = {k: p[k].copy() for k in outs}
    new_value = p[name] * scale
    p[name] = new_value
    p.run_model()
    J = p.compute_totals(of=outs, wrt=design)
    ref = _fresh({name: new_value})
    J_ref = ref.compute_totals(of=outs, wrt=design)
    assert not np.allclose(p["thrust"], old["thrust"], rtol=1e-6)
    for k in outs:
        # The warm start may move the root by rounding only (xtol 1e-12 rad).
        np.testing.assert_allclose(p[k], ref[k], rtol=1e-10, atol=1e-12, err_msg=k)
    for key, val in J_ref.items():
        np.testing.assert_allclose(J[key], val, rtol=1e-8, atol=1e-10, err_msg=str(key))


def test_totals_without_rerun_follow_the_outputs():
    """compute_totals twice at the same point gives the same numbers (nothing accumulates)."""
    p = x57_problem(num_nodes=1, fused=True)
    p.run_model()
    J1 = p.compute_totals(of=["thrust", "efficiency"], wrt=["theta", "v"])
    J2 = p.compute_totals(of=["thrust", "efficiency"], wrt=["theta", "v"])
    for key in J1:
        np.testing.assert_array_equal(J1[key], J2[key])


def test_group_default_is_the_four_parts_and_one_component_on_request():
    p = om.Problem(reports=False)
    p.model.add_subsystem("a", BEMTGroup(num_radial=4, num_blades=2, airfoil=AIRFOIL,
                                         fused=True))
    p.model.add_subsystem("b", BEMTGroup(num_radial=4, num_blades=2, airfoil=AIRFOIL))
    p.setup()
    assert [s.name for s in p.model.a.system_iter(recurse=False)] == ["bemt"]
    assert isinstance(p.model.a.bemt, BEMTComp)
    assert [s.name for s in p.model.b.system_iter(recurse=False)] == [
        "inflow", "loads", "thrust_torque", "power_efficiency"]


class _CountingAirfoil:
    """The test airfoil, counting evaluate calls."""

    def __init__(self, airfoil):
        self.airfoil, self.calls = airfoil, 0

    def evaluate(self, alpha, Re, Mach):
        self.calls += 1
        return self.airfoil.evaluate(alpha, Re, Mach)


def test_section_memo_is_used_and_never_stale():
    """compute_partials reuses compute's section evaluation at the converged phi (one
    airfoil call saved), and evaluates afresh once any input of the component changed since
    compute (phi is then solved again at the new inputs): its partials then equal those of a
    component without the memo in that state."""
    af = _CountingAirfoil(AIRFOIL)
    p = x57_problem(num_nodes=1, airfoil=af, fused=True)
    ref = x57_problem(num_nodes=1, fused=True)
    p.run_model()
    ref.run_model()
    comp, plain = p.model.bemt.bemt, ref.model.bemt.bemt
    plain._memo_opts = plain._section_opts        # no memo: always evaluated

    def check(label):
        # compute_partials only assigns partials[of, wrt]: a dict records them.
        got, want = {}, {}
        comp.compute_partials(comp._inputs, got)
        plain.compute_partials(plain._inputs, want)
        assert got.keys() == want.keys() and len(got) > 50
        for key, val in want.items():
            np.testing.assert_allclose(got[key], val, rtol=1e-12, atol=1e-14,
                                       err_msg=f"{label}: {key}")

    before = af.calls
    check("memo")
    assert af.calls == before              # the memo was used
    for name, scale in (("rho", 0.9), ("Rtip", 1.02), ("theta", 1.05), ("v", 0.8),
                        ("dradii", 1.1)):
        for c in (comp, plain):
            c._inputs[name] = c._inputs[name] * scale
        before = af.calls
        check(name)
        assert af.calls > before, name       # phi solved again, sections evaluated afresh


def test_partials_are_taken_at_the_root_of_the_current_inputs():
    """Inputs changed (or the output phi moved, as a parent Newton solver may do) since
    compute: compute_partials still differentiates the explicit map at the current inputs,
    i.e. at their root, as a component that ran compute there."""
    p, ref = x57_problem(num_nodes=1, fused=True), x57_problem(num_nodes=1, fused=True)
    p.run_model()
    ref["v"] = ref["v"] * 0.7
    ref.run_model()
    comp, fresh = p.model.bemt.bemt, ref.model.bemt.bemt
    comp._inputs["v"] = fresh._inputs["v"]
    comp._outputs["phi"] = comp._outputs["phi"] + 0.01      # off the root
    got, want = {}, {}
    comp.compute_partials(comp._inputs, got)
    fresh.compute_partials(fresh._inputs, want)
    for key, val in want.items():
        np.testing.assert_allclose(got[key], val, rtol=1e-9, atol=1e-12, err_msg=str(key))


# --- BEMTMatrixFreeComp (BEMTGroup(fused=True, matrix_free=True)) ---------------------------

@pytest.mark.parametrize("mode", ["fwd", "rev"])
@pytest.mark.parametrize("opts", OPTIONS)
def test_matrix_free_totals_equal_the_sparse_partials(mode, opts):
    """The Jacobian-vector products (both modes) give the totals of the sparse partials."""
    free, sparse = _problems([dict(fused=True, matrix_free=True), dict(fused=True)],
                             mode=mode, **opts)
    assert isinstance(free.model.bemt.bemt, BEMTMatrixFreeComp)
    assert free.model.bemt.bemt.matrix_free and not sparse.model.bemt.bemt.matrix_free
    _assert_same_outputs_and_totals(free, sparse, rtol=1e-13)


def test_matrix_free_products_follow_an_input_change():
    """The cached partials are recomputed once the inputs change (never stale)."""
    design = ["chord", "theta", "omega", "v", "Rhub", "Rtip"]
    p = x57_problem(num_nodes=1, fused=True, matrix_free=True)
    p.run_model()
    p.compute_totals(of=["thrust", "efficiency"], wrt=design)
    p["v"] = p["v"] * 0.6
    p.run_model()
    J = p.compute_totals(of=["thrust", "efficiency"], wrt=design)
    ref = x57_problem(num_nodes=1, fused=True)
    ref["v"] = p["v"]
    ref.run_model()
    J_ref = ref.compute_totals(of=["thrust", "efficiency"], wrt=design)
    for key, val in J_ref.items():
        np.testing.assert_allclose(J[key], val, rtol=1e-8, atol=1e-10, err_msg=str(key))


def test_matrix_free_needs_fused():
    p = om.Problem(reports=False)
    p.model.add_subsystem("b", BEMTGroup(num_radial=4, num_blades=2, airfoil=AIRFOIL,
                                         matrix_free=True))
    with pytest.raises(ValueError, match="'matrix_free' needs fused=True"):
        p.setup()
