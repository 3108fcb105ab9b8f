"""The axial BEMT in one component: inflow solve, loads, thrust, torque, power, efficiency."""

import numpy as np
import openmdao.api as om

from propnoise._dual import Dual
from propnoise.bemt._common import (
    add_station_inputs,
    declare_section_options,
    loss_dependent_inputs,
    section_kwargs,
    station_inputs,
    station_sparsity,
)
from propnoise.bemt.inflow_comp import declare_solver_options
from propnoise.bemt.kernels import (
    NODE_FIELDS,
    STATION_FIELDS,
    StationInputs,
    blade_loads,
    check_station_inputs,
    integrate_loads,
    residual_and_loads,
    solve_inflow,
)
from propnoise.bemt.power_efficiency_comp import efficiency_partials, power_and_efficiency
from propnoise.options import INTEGRATION_METHODS, declare_choice, declare_sizes

#: Station outputs (num_nodes, num_radial) and rotor outputs (num_nodes,) of BEMTComp.
STATION_OUTPUTS = ("phi", "alpha", "cl", "cd", "Np", "Tp")
ROTOR_OUTPUTS = ("thrust", "torque", "power", "efficiency")


class _SectionMemo:
    """The airfoil with a memory of one evaluation (the protocol's ``evaluate`` only).

    ``compute`` evaluates the sections at the converged ``phi`` while recording (always a
    fresh evaluation), remembering the coefficients with a copy of the component's whole
    input vector and of ``alpha``; ``compute_partials``' dual pass evaluates the sections
    again at the same ``alpha`` and at ``Re``, ``Mach`` computed from the same inputs (the
    dual arithmetic may round them differently, in the last bit), and gets the remembered
    coefficients back -- only if the input vector and ``alpha`` are equal element by element
    to the remembered ones. Any other call (other inputs, another ``phi``, complex step) is
    evaluated afresh, so a reuse cannot be stale.
    """

    def __init__(self, airfoil):
        self.airfoil = airfoil
        self._recording = None      # the input vector while compute evaluates
        self._lookup = None         # the input vector while compute_partials evaluates
        self._key = self._alpha = self._coef = None

    def record(self, input_vector):
        self._recording = input_vector

    def lookup(self, input_vector):
        self._lookup = input_vector

    def stop(self):
        self._recording = self._lookup = None

    def evaluate(self, alpha, Re, Mach):
        if self._lookup is not None and self._key is not None:
            if (np.array_equal(self._lookup, self._key) and self._alpha.shape == alpha.shape
                    and np.array_equal(self._alpha, alpha)):
                return self._coef
        coef = self.airfoil.evaluate(alpha, Re, Mach)
        if self._recording is not None:
            real = all(isinstance(x, np.ndarray) and x.dtype == np.float64
                       for x in (self._recording, alpha, Re, Mach))
            self._key = self._recording.copy() if real else None
            self._alpha, self._coef = (alpha.copy(), coef) if real else (None, None)
        return coef


class BEMTComp(om.ExplicitComponent):
    """The axial BEMT chain of :class:`propnoise.bemt.BEMTGroup` as one explicit component.

    ``compute`` does, with the same kernels and in the same order, what
    :class:`InflowComp` -> :class:`LoadsComp` -> :class:`ThrustTorqueComp` ->
    :class:`PowerEfficiencyComp` do (so the outputs are the same numbers, bit for bit): Ning's
    residual solved for ``phi`` by :func:`propnoise.bemt.kernels.solve_inflow` (bracketing +
    safeguarded Newton, guaranteed convergence, warm-started from the last ``phi``), then
    ``alpha``, ``cl``, ``cd``, ``Np``, ``Tp``, ``thrust``, ``torque``, ``power`` and
    ``efficiency``. The partials are exact: one dual-number pass gives the residual's and
    the loads' derivatives wrt ``phi`` and every input at the converged ``phi``, and the
    implicit function theorem (``dphi/dx = -(dR/dx) / (dR/dphi)``, station by station: the
    residual of a station depends on its own ``phi`` only) chains them to the outputs.

    One component instead of four removes most of OpenMDAO's per-component cost (the point
    of it: see ``benchmarks/bench_bemt.py``); ``BEMTGroup(fused=True)`` uses it (the default,
    ``fused=False``, keeps the four parts). The partials are those of the explicit map
    inputs -> outputs, taken at the root of the current inputs (compute's solution when the
    inputs have not changed since, else solved again), whatever a parent solver left in the
    output ``phi``.

    Options: those of :class:`BEMTGroup` for the axial model (``num_nodes``, ``num_radial``,
    ``num_blades``, ``airfoil``, ``tip_loss``, ``hub_loss``, ``integration``,
    ``num_bracket_points``, ``xtol``). Inputs: the station inputs of
    :func:`propnoise.bemt._common.add_station_inputs` and ``dradii``; outputs ``phi``,
    ``alpha``, ``cl``, ``cd``, ``Np``, ``Tp`` (num_nodes, num_radial) and ``thrust``,
    ``torque``, ``power``, ``efficiency`` (num_nodes,); every variable carries its ``desc``.
    Bad inputs raise :class:`propnoise.errors.InputRangeError` as the parts do.
    """

    def initialize(self):
        declare_sizes(self.options, "num_nodes", "num_radial")
        declare_section_options(self.options)
        declare_choice(self.options, "integration", INTEGRATION_METHODS,
                       desc="spanwise integration of thrust and torque")
        declare_solver_options(self.options)

    def setup(self):
        opt = self.options
        n, nr = opt["num_nodes"], opt["num_radial"]
        self._shape = (n, nr)
        self._section_opts = section_kwargs(opt)
        self._memo = _SectionMemo(opt["airfoil"])
        self._root = None
        self._memo_opts = dict(self._section_opts, airfoil=self._memo)
        add_station_inputs(self, n, nr)
        self.add_input("dradii", val=0.5 / nr * np.ones((n, nr)), units="m",
                       desc="radial length of each blade element (rectangle rule)")
        self.add_output("phi", val=0.3 * np.ones((n, nr)), units="rad",
                        desc="inflow angle from the rotor plane at each element")
        self.add_output("alpha", val=np.zeros((n, nr)), units="rad",
                        desc="angle of attack theta - phi")
        self.add_output("cl", val=np.zeros((n, nr)), desc="section lift coefficient")
        self.add_output("cd", val=np.zeros((n, nr)), desc="section drag coefficient")
        self.add_output("Np", val=np.zeros((n, nr)), units="N/m",
                        desc="load per unit span per blade along the thrust axis "
                             "(positive propulsive)")
        self.add_output("Tp", val=np.zeros((n, nr)), units="N/m",
                        desc="load per unit span per blade in the rotor plane (positive "
                             "opposing rotation)")
        self.add_output("thrust", val=np.zeros(n), units="N",
                        desc="rotor thrust along the flight direction")
        self.add_output("torque", val=np.zeros(n), units="N*m",
                        desc="shaft torque absorbed by the rotor")
        self.add_output("power", val=np.ones(n), units="W",
                        desc="shaft power torque * omega (negative when windmilling)")
        self.add_output("efficiency", val=np.ones(n),
                        desc="propulsive efficiency T v / P for T >= 0; T v / (P - 2 T v), "
                             "in [-1, 0), for T < 0 (brake and windmill)")

        nodes = np.arange(n)
        # Seed order of the dual pass: phi, the station fields, the node fields that enter.
        self._wrt = STATION_FIELDS + loss_dependent_inputs(opt, NODE_FIELDS)
        # Rotor totals depend, besides through the loads, directly on the quadrature's
        # inputs: radii, dradii (rectangle) or radii, Rhub, Rtip (trapezoid).
        self._trapezoid = opt["integration"] == "trapezoid"
        direct = ("Rhub", "Rtip") if self._trapezoid else ("dradii",)
        self._rotor_wrt = self._wrt + tuple(k for k in direct if k not in self._wrt)
        # The rotor blocks' column order: station-shaped inputs, then per-node inputs.
        self._station_names = STATION_FIELDS + (() if self._trapezoid else ("dradii",))
        self._node_names = tuple(k for k in self._rotor_wrt if k not in self._station_names)
        self._declare_partials(n, nr, nodes)

    def _declare_partials(self, n, nr, nodes):
        """Declare the sparse partials (per station, and per node for the rotor outputs)."""
        diag, node_cols = station_sparsity(n, nr)
        for name in self._wrt:
            cols = diag if name in STATION_FIELDS else node_cols
            self.declare_partials(STATION_OUTPUTS, name, rows=diag, cols=cols)
        for name in self._rotor_wrt:
            if name in self._station_names:
                self.declare_partials(ROTOR_OUTPUTS, name, rows=node_cols, cols=diag)
            else:
                self.declare_partials(ROTOR_OUTPUTS, name, rows=nodes, cols=nodes)

    def compute(self, inputs, outputs):
        opt = self.options
        stations = station_inputs(inputs)
        check_station_inputs(stations, where=self.msginfo)
        phi = solve_inflow(stations, **self._section_opts,
                           num_bracket_points=opt["num_bracket_points"], xtol=opt["xtol"],
                           guess=outputs["phi"], where=self.msginfo)
        outputs["phi"] = phi
        # The root at these inputs, for compute_partials (a parent Newton solver may move the
        # output phi off the root before linearizing).
        x = inputs.asarray()
        self._root = (x.copy(), phi.copy()) if x.dtype == np.float64 else None
        self._memo.record(inputs.asarray())
        try:
            res = blade_loads(phi, stations, **self._memo_opts)
        finally:
            self._memo.stop()
        for name in ("alpha", "cl", "cd", "Np", "Tp"):
            outputs[name] = res[name]
        thrust, torque = integrate_loads(res["Np"], res["Tp"], inputs["radii"],
                                         inputs["dradii"], inputs["Rhub"], inputs["Rtip"],
                                         opt["num_blades"], opt["integration"])
        outputs["thrust"], outputs["torque"] = thrust, torque
        outputs["power"], outputs["efficiency"] = power_and_efficiency(
            thrust, torque, inputs["v"], inputs["omega"], where=self.msginfo)

    def _root_phi(self, inputs):
        """The inflow angle solved at ``inputs`` (the partials are those of the explicit map
        inputs -> outputs, so they are evaluated at its root, whatever the output ``phi``
        holds): compute's solution if the inputs have not changed since, else solved again."""
        root = self._root
        if root is not None and np.array_equal(root[0], inputs.asarray()):
            return root[1]
        opt = self.options
        stations = station_inputs(inputs)
        check_station_inputs(stations, where=self.msginfo)
        return solve_inflow(stations, **self._section_opts,
                            num_bracket_points=opt["num_bracket_points"], xtol=opt["xtol"],
                            guess=self._outputs["phi"], where=self.msginfo)

    def _seeded(self, inputs):
        """``phi`` and the station inputs as duals of the station shape (as
        :func:`propnoise.bemt._common.seeded_station_inputs`, in one allocation): slot 0
        ``phi``, then ``self._wrt`` in order."""
        n, nr = self._shape
        names = ("phi",) + self._wrt
        k = len(names)
        grads = np.zeros((k, k, n, nr))
        slots = np.arange(k)
        grads[slots, slots] = 1.0
        node = np.empty((len(NODE_FIELDS), n, nr))
        for i, name in enumerate(NODE_FIELDS):
            node[i] = inputs[name][:, None]
        vals = dict(zip(NODE_FIELDS, node, strict=True))
        vals.update((name, inputs[name]) for name in STATION_FIELDS)
        vals["phi"] = self._root_phi(inputs)
        for i, name in enumerate(names):
            vals[name] = Dual(vals[name], grads[i])
        return vals["phi"], StationInputs(*(vals[k] for k in STATION_FIELDS + NODE_FIELDS))

    def _blocks(self, inputs):
        """The exact partials as three dense blocks (the nonzeros of the sparse Jacobian).

        ``station`` (6, len(self._wrt), n, nr): each of :data:`STATION_OUTPUTS` wrt
        ``self._wrt`` at the same station; ``rotor_station`` (4, len(self._station_names),
        n, nr): each of :data:`ROTOR_OUTPUTS` of a node wrt the station inputs of its
        stations; ``rotor_node`` (4, len(self._node_names), n): wrt the per-node inputs.
        """
        n, nr = self._shape
        m = n * nr
        B = self.options["num_blades"]
        wrt = self._wrt
        k = len(wrt)
        phi, stations = self._seeded(inputs)
        self._memo.lookup(inputs.asarray())
        try:
            R, loads = residual_and_loads(phi, stations, **self._memo_opts)
        finally:
            self._memo.stop()
        gR = R.g.reshape(k + 1, m)
        # Implicit function theorem, station by station: dphi/dx = -(dR/dx) / (dR/dphi).
        dphi = gR[1:] / -gR[0]
        station = np.empty((len(STATION_OUTPUTS), k, m))
        station[0] = dphi
        station[1] = -dphi
        station[1, STATION_FIELDS.index("theta")] += 1.0
        for row, out in enumerate(("cl", "cd", "Np", "Tp"), start=2):
            g = loads[out].g.reshape(k + 1, m)
            station[row] = g[1:] + g[0] * dphi

        # Rotor totals. thrust = sum_j aT_j Np_j, torque = sum_j aQ_j Tp_j per node, plus the
        # direct dependence of the quadrature on radii, dradii (rectangle) or radii, Rhub,
        # Rtip (trapezoid).
        Np, Tp = loads["Np"].v, loads["Tp"].v
        r, dr = inputs["radii"], inputs["dradii"]
        Rhub, Rtip = inputs["Rhub"], inputs["Rtip"]
        if self._trapezoid:
            x = np.concatenate([Rhub[:, None], r, Rtip[:, None]], axis=1)
            w = 0.5 * (x[:, 2:] - x[:, :-2])
            aT, aQ = B * w, B * w * r
            y = np.zeros((2, n, nr + 2))
            y[0, :, 1:-1], y[1, :, 1:-1] = Np, Tp * r
            d_radii = 0.5 * B * (y[:, :, :-2] - y[:, :, 2:])
            d_radii[1] += B * w * Tp
            # Rows thrust, torque; d/dRhub = -B y_1 / 2, d/dRtip = B y_n / 2.
            node_direct = {"Rhub": -0.5 * B * y[:, :, 1], "Rtip": 0.5 * B * y[:, :, -2]}
            station_direct = {"radii": d_radii.reshape(2, m)}
        else:
            aT, aQ = B * dr, B * r * dr
            zeros = np.zeros(m)
            station_direct = {"radii": np.stack([zeros, (B * Tp * dr).reshape(-1)]),
                              "dradii": np.stack([(B * Np).reshape(-1), (B * Tp * r).reshape(-1)])}
            node_direct = {}
        # (2, k, m): d(thrust, torque)/dx through the loads, station by station.
        dTQ = np.stack([aT.reshape(-1) * station[4], aQ.reshape(-1) * station[5]])
        ks = len(STATION_FIELDS)
        station_names, node_names = self._station_names, self._node_names
        rotor_station = np.zeros((4, len(station_names), m))
        rotor_station[:2, :ks] = dTQ[:, :ks]
        for name, val in station_direct.items():
            rotor_station[:2, station_names.index(name)] += val
        rotor_node = np.zeros((4, len(node_names), n))
        rotor_node[:2, :k - ks] = dTQ[:, ks:].reshape(2, k - ks, n, nr).sum(axis=-1)
        for name, val in node_direct.items():
            rotor_node[:2, node_names.index(name)] += val

        T, Q = integrate_loads(Np, Tp, r, dr, Rhub, Rtip, B, self.options["integration"])
        v, om_ = inputs["v"], inputs["omega"]
        de = efficiency_partials(T, Q, v, om_)
        eT, eQ = de["thrust"], de["torque"]
        # Power = Q omega, efficiency(T, Q, v, omega): per-node factors (repeated over the
        # stations of each node for station inputs).
        rep = np.repeat
        rotor_station[2] = rep(om_, nr) * rotor_station[1]
        rotor_station[3] = rep(eT, nr) * rotor_station[0] + rep(eQ, nr) * rotor_station[1]
        rotor_node[2] = om_ * rotor_node[1]
        rotor_node[3] = eT * rotor_node[0] + eQ * rotor_node[1]
        i_om, i_v = node_names.index("omega"), node_names.index("v")
        rotor_node[2, i_om] += Q
        rotor_node[3, i_om] += de["omega"]
        rotor_node[3, i_v] += de["v"]
        return (station.reshape(len(STATION_OUTPUTS), k, n, nr),
                rotor_station.reshape(4, len(station_names), n, nr), rotor_node)

    def compute_partials(self, inputs, partials):
        station, rotor_station, rotor_node = self._blocks(inputs)
        m = self._shape[0] * self._shape[1]
        for row, out in enumerate(STATION_OUTPUTS):
            for slot, name in enumerate(self._wrt):
                partials[out, name] = station[row, slot].reshape(m)
        for row, out in enumerate(ROTOR_OUTPUTS):
            for slot, name in enumerate(self._station_names):
                partials[out, name] = rotor_station[row, slot].reshape(m)
            for slot, name in enumerate(self._node_names):
                partials[out, name] = rotor_node[row, slot]


class BEMTMatrixFreeComp(BEMTComp):
    """:class:`BEMTComp` with its exact partials applied as Jacobian-vector products.

    The same component (options, variables, outputs bit for bit, the same exact partials),
    but OpenMDAO calls :meth:`compute_jacvec_product` instead of storing about a hundred
    sparse sub-Jacobians at every linearization: the partials are computed once per input
    vector (:meth:`BEMTComp._blocks`, kept until the inputs change) and each product is a
    few array operations. This roughly halves the cost of ``compute_totals`` for a model of
    one or a few nodes with few seeds, the case of a driver's gradient
    (``benchmarks/bench_bemt.py --group-only``). ``BEMTGroup(fused=True,
    matrix_free=True)`` uses it.

    When not to use it: a parent ``DirectSolver`` needs an assembled Jacobian and builds it
    from one product per column (slow for many nodes), and OpenMDAO's total-derivative
    coloring cannot see the per-station sparsity (a matrix-free component is dense to it).
    Use :class:`BEMTComp` there.
    """

    def _declare_partials(self, n, nr, nodes):
        # Matrix free: nothing stored. Which inputs each output depends on (for OpenMDAO's
        # relevance graph) is "all of them", as for any matrix-free component.
        self._cached = None
        self._layout = None

    def compute_partials(self, inputs, partials):
        """Nothing to store (the products are taken in :meth:`compute_jacvec_product`)."""

    def _vector_layout(self):
        """Offsets of every variable in the component's flat input and output vectors (the
        order OpenMDAO lays them out: the order they were added), and the rows and columns
        of the nonzeros of :meth:`BEMTComp._blocks` (raveled in that order) in them."""
        n, nr = self._shape
        offsets, sizes = {}, {}
        for iotype in ("input", "output"):
            meta = self.get_io_metadata(iotypes=iotype, metadata_keys=["size"])
            start = 0
            for name, m in meta.items():
                offsets[iotype, name], sizes[iotype, name] = start, m["size"]
                start += m["size"]
            sizes[iotype] = start
        station = np.arange(n * nr).reshape(n, nr)
        node = np.repeat(np.arange(n)[:, None], nr, axis=1)
        rows, cols = [], []

        def add(row, col):
            row, col = np.broadcast_arrays(row, col)
            rows.append(row.ravel())
            cols.append(col.ravel())

        for out in STATION_OUTPUTS:
            for name in self._wrt:
                local = station if name in STATION_FIELDS else node
                add(offsets["output", out] + station, offsets["input", name] + local)
        for out in ROTOR_OUTPUTS:
            for name in self._station_names:
                add(offsets["output", out] + node, offsets["input", name] + station)
        for out in ROTOR_OUTPUTS:
            for name in self._node_names:
                add(offsets["output", out] + np.arange(n), offsets["input", name] + np.arange(n))
        # The loops run in the raveled order of the blocks: station (o, k, i, j), then
        # rotor_station (o, k, i, j), then rotor_node (o, k, i).
        return dict(rows=np.concatenate(rows), cols=np.concatenate(cols), offsets=offsets,
                    sizes=sizes)

    def _cached_data(self, inputs):
        """The nonzeros of the Jacobian at ``inputs`` (computed once per input vector)."""
        x = inputs.asarray()
        cached = self._cached
        if cached is None or x.dtype != cached[0].dtype or not np.array_equal(cached[0], x):
            data = np.concatenate([b.ravel() for b in self._blocks(inputs)])
            cached = self._cached = (x.copy(), data)
        return cached[1]

    def _scope_mask(self, vector, iotype, names):
        """1 on the entries of the variables of ``vector`` in scope (OpenMDAO restricts a
        product to the variables relevant to the current seed), 0 elsewhere."""
        layout = self._layout
        mask = np.zeros(layout["sizes"][iotype])
        for name in names:
            if name in vector:
                start = layout["offsets"][iotype, name]
                mask[start:start + layout["sizes"][iotype, name]] = 1.0
        return mask

    def compute_jacvec_product(self, inputs, d_inputs, d_outputs, mode):
        if self._layout is None:
            self._layout = self._vector_layout()
        layout = self._layout
        data = self._cached_data(inputs)
        rows, cols = layout["rows"], layout["cols"]
        if mode == "fwd":
            x = d_inputs.asarray() * self._scope_mask(d_inputs, "input", self._rotor_wrt)
            y = np.bincount(rows, weights=data * x[cols], minlength=layout["sizes"]["output"])
            d_outputs.iadd(y * self._scope_mask(d_outputs, "output",
                                                 STATION_OUTPUTS + ROTOR_OUTPUTS))
            return
        y = d_outputs.asarray()
        g = np.bincount(cols, weights=data * y[rows], minlength=layout["sizes"]["input"])
        d_inputs.iadd(g * self._scope_mask(d_inputs, "input", self._rotor_wrt))
