"""The surrogate's evaluator: a bicubic Hermite interpolant on a uniform (alpha, log10 Re) grid.

:mod:`propnoise.airfoils.surrogate` fits and samples the grid nodes (values, both first
derivatives and the cross derivative); this module turns them into per-cell polynomial
coefficients and evaluates them (values and first derivatives, complex-step safe). C1 across
cells; its derivatives are exact for what it evaluates.
"""

import numpy as np

# Hermite basis: p(t) = [1 t t^2 t^3] M [p0 p1 p0' p1']^T on a unit cell.
_HERMITE = np.array([[1.0, 0.0, 0.0, 0.0],
                     [0.0, 0.0, 1.0, 0.0],
                     [-3.0, 3.0, -2.0, -1.0],
                     [2.0, -2.0, 1.0, 1.0]])
_POWERS = np.arange(4.0)


class HermiteGrid:
    """Bicubic Hermite interpolant of two outputs on a uniform (alpha, log10 Re) grid.

    Parameters
    ----------
    alpha0, alpha_step : float
        First node and spacing in alpha, rad.
    y0, y_step : float
        First node and spacing in log10(Re).
    nodes : ndarray, (2, num_alpha, num_y, 4)
        Per output (cl, log cd) and node: value, d/dalpha, d/dy, d2/dalpha dy.
    """

    def __init__(self, alpha0, alpha_step, y0, y_step, nodes):
        self.alpha0, self.alpha_step = float(alpha0), float(alpha_step)
        self.y0, self.y_step = float(y0), float(y_step)
        self.nodes = nodes
        n_out, na, ny, _ = nodes.shape
        self.num_alpha, self.num_y = na, ny
        self.y_max = self.y0 + (ny - 1) * self.y_step
        # Scale derivatives to the unit cell and assemble the 4x4 coefficient matrix per cell:
        # G = [[f00, f01, fu00, fu01], [f10, f11, fu10, fu11], [ft00, ...], [ft10, ...]].
        f = nodes[..., 0]
        ft = nodes[..., 1] * self.alpha_step
        fu = nodes[..., 2] * self.y_step
        ftu = nodes[..., 3] * self.alpha_step * self.y_step
        G = np.empty((n_out, na - 1, ny - 1, 4, 4))
        for r, (arr_v, arr_t) in enumerate(((f, ft), (fu, ftu))):
            # columns 0, 1: values at u = 0, 1 (r = 0); columns 2, 3: their u-derivatives
            # (r = 1); rows 0, 1: at t = 0, 1; rows 2, 3: the t-derivatives there.
            c0 = 2 * r
            G[..., 0, c0] = arr_v[:, :-1, :-1]
            G[..., 0, c0 + 1] = arr_v[:, :-1, 1:]
            G[..., 1, c0] = arr_v[:, 1:, :-1]
            G[..., 1, c0 + 1] = arr_v[:, 1:, 1:]
            G[..., 2, c0] = arr_t[:, :-1, :-1]
            G[..., 2, c0 + 1] = arr_t[:, :-1, 1:]
            G[..., 3, c0] = arr_t[:, 1:, :-1]
            G[..., 3, c0 + 1] = arr_t[:, 1:, 1:]
        coef = _HERMITE @ G @ _HERMITE.T          # (n_out, na-1, ny-1, 4_t, 4_u)
        # Polynomial coefficients of the value and of its two derivatives (degree-reduced,
        # zero-padded), so that one Horner pass in u and one in t yield all three at once.
        k = np.arange(1.0, 4.0)
        coef_du = np.zeros_like(coef)
        coef_du[..., :, :3] = coef[..., :, 1:] * k
        coef_dt = np.zeros_like(coef)
        coef_dt[..., :3, :] = coef[..., 1:, :] * k[:, None]
        # Derivative kinds carry the 1/step factors, so they come out per rad and per decade.
        kinds = np.concatenate([coef, coef_du / self.y_step, coef_dt / self.alpha_step], axis=0)
        # One row per cell, laid out (u power, t power, kind): a single gather fetches all a
        # point needs; transposed to put the points innermost, both Horner passes below are
        # long, unbroadcast loops (measured faster than any (n, kind, 4)-shaped variant).
        self.num_out = n_out
        self.num_kinds = 3 * n_out
        self.coef = np.ascontiguousarray(
            kinds.transpose(1, 2, 4, 3, 0).reshape((na - 1) * (ny - 1), 16 * 3 * n_out))
        # The same table as (cell, u power, (t power, kind)), for fixed_y_evaluator.
        self._coef_by_u_power = self.coef.reshape(-1, 4, 4 * self.num_kinds)

    def evaluate_rows(self, alpha, y):
        """Values and derivatives at flat arrays ``alpha`` (rad) and ``y`` (log10 Re).

        ``alpha`` must lie in [-pi, pi] and ``y`` in the grid's range (callers wrap and clamp).
        Complex inputs are fine: cells come from the real parts, the polynomials are evaluated
        with the complex local coordinates.

        Returns
        -------
        ndarray, (3 * num_out, n)
            Rows: the outputs, their d/dy (per unit log10 Re), their d/dalpha (per rad).
        """
        s = (alpha - self.alpha0) * (1.0 / self.alpha_step)
        v = (y - self.y0) * (1.0 / self.y_step)
        i = np.floor(np.real(s)).astype(np.intp)
        j = np.floor(np.real(v)).astype(np.intp)
        np.minimum(np.maximum(i, 0, out=i), self.num_alpha - 2, out=i)
        np.minimum(np.maximum(j, 0, out=j), self.num_y - 2, out=j)
        t = s - i
        u = v - j
        k = self.num_kinds
        m = 4 * k
        C = self.coef.take(i * (self.num_y - 1) + j, axis=0).T    # (16 * kinds, n) view
        P = C[3 * m:] * u
        P += C[2 * m:3 * m]
        P *= u
        P += C[m:2 * m]
        P *= u
        P += C[:m]                                                # (4_t * kinds, n)
        R = P[3 * k:] * t
        R += P[2 * k:3 * k]
        R *= t
        R += P[k:2 * k]
        R *= t
        R += P[:k]
        return R

    def fixed_y_evaluator(self, y):
        """Evaluator of all rows along alpha at fixed ``y`` (a solver's sweep in alpha).

        ``y`` (log10 Re) is a flat real array of m stations inside the grid's range (callers
        clamp). The cell index and the powers of the local coordinate in y are computed here
        once; the returned ``rows(alpha)`` takes real ``alpha`` of shape (m,) or (k, m) (any
        angle: wrapped modulo 2 pi onto the grid) and returns an array of shape
        ``alpha.shape + (1, 3 * num_out)``: per point the rows of :meth:`evaluate_rows` (the
        outputs, their d/dy, their d/dalpha), with one gather and two small matrix products.
        The same interpolant as :meth:`evaluate_rows` (summed in another order: equal to
        rounding). Real inputs only.
        """
        v = (y - self.y0) * (1.0 / self.y_step)                     # >= 0 (y >= y0)
        j = v.astype(np.intp)                                       # floor
        np.minimum(j, self.num_y - 2, out=j)
        upow = ((v - j)[:, None] ** _POWERS)[:, None, :]            # (m, 1, 4_u)
        kinds = self.num_kinds
        table = self._coef_by_u_power
        alpha0, inv_step = self.alpha0, 1.0 / self.alpha_step
        period = 2.0 * np.pi * inv_step
        ny1, i_max = self.num_y - 1, self.num_alpha - 2
        clip = period >= i_max + 1      # the grid ends short of alpha0 + 2 pi

        def rows(alpha):
            s = np.mod((alpha - alpha0) * inv_step, period)          # in [0, period]
            i = s.astype(np.intp)                                   # floor (s >= 0)
            if clip:
                np.minimum(i, i_max, out=i)
            t = s - i
            i *= ny1
            i += j
            # Contract u, then t: (1, 4) @ (4, 4 * kinds) and (1, 4) @ (4, kinds) per point.
            P = upow @ table.take(i, axis=0, mode="clip")
            P = P.reshape(P.shape[:-2] + (4, kinds))
            return (t[..., None, None] ** _POWERS) @ P

        return rows
