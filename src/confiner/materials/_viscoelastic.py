r"""Finite-strain viscoelasticity: any hyperelastic law with a Prony series on its
isochoric part (Simo 1987; Holzapfel, *Nonlinear Solid Mechanics*, 2000, sec. 6.10).

The model
---------
The base law :math:`W_0(F)` is the **instantaneous** (glassy, short-time) response:
its moduli are those of a sudden deformation from the relaxed state (the convention of
Abaqus' ``*VISCOELASTIC`` and of the standard linear solid's E_0). Its isochoric part
is the base law at the volume-preserving part of F,

.. math::
    W_{iso}(F) = W_0(\bar F), \qquad \bar F = J^{-1/3} F, \qquad
    \bar S(\bar C) = \bar F^{-1} P_0(\bar F)
    \quad\text{(the fictitious second Piola-Kirchhoff stress)},

so that :math:`2\,\partial W_{iso}/\partial C = J^{-2/3}\,\mathrm{DEV}[\bar S]` with
:math:`\mathrm{DEV}[X] = X - \tfrac13 (X:C)\, C^{-1}`. Only this part relaxes, with the
normalised relaxation function

.. math::
    g(t) = g_\infty + \sum_i g_i\, e^{-t/\tau_i}, \qquad g(0) = 1, \quad
    g_\infty = 1 - \sum_i g_i > 0,

(fractions ``g_i`` of the instantaneous isochoric modulus, times ``tau_i`` in units of
the time scale t_s), through the convolution of Simo (1987):

.. math::
    S(t) = \underbrace{S_0(C) - S_{iso}(C)}_{\text{volumetric, elastic}}
    + g_\infty S_{iso}(C) + J^{-2/3} \mathrm{DEV}\Big[\sum_i \bar h_i(t)\Big],
    \qquad
    \bar h_i(t) = \int_0^t g_i\, e^{-(t-s)/\tau_i}\, \frac{d\bar S}{ds}\, ds.

The volume stays elastic (the cell is nearly incompressible): the viscous stresses are
deviatoric in the current configuration. In small strain this is the linear
viscoelastic solid of shear relaxation modulus G(t) = mu g(t) and constant bulk
modulus K; one term is the standard linear solid (SLS).

Time integration
----------------
Over a step :math:`[t_n, t_{n+1}]` of duration dt, with :math:`\bar S` linear in time
(exact for a piecewise-linear strain history in small strain), the convolution gives
the exponential recurrence

.. math::
    \bar h_i^{n+1} = e_i\, \bar h_i^n + g_i \gamma_i (\bar S_{n+1} - \bar S_n), \qquad
    e_i = e^{-dt/\tau_i}, \quad \gamma_i = \frac{\tau_i}{dt} (1 - e_i).

With the history :math:`(\bar h_i^n, \bar S_n)` frozen, the stress at the end of the
step is the derivative of the **incremental potential**

.. math::
    W_{n+1}(F) = W_0(F) + a\, W_0(\bar F) + \tfrac12 \bar H : (\bar C - I),
    \qquad a = \sum_i g_i (\gamma_i - 1), \qquad
    \bar H = \sum_i \big(e_i \bar h_i^n - g_i \gamma_i \bar S_n\big),

a function of F alone with a constant symmetric history stress :math:`\bar H`: since
:math:`2\,\partial(\tfrac12 \bar H:\bar C)/\partial C = J^{-2/3}\mathrm{DEV}[\bar H]`,
:math:`2\,\partial W_{n+1}/\partial C = S_0 - \sum_i g_i S_{iso} + J^{-2/3}
\mathrm{DEV}[\sum_i \bar h_i^{n+1}]`, the stress above. Newton therefore keeps a
symmetric tangent (:class:`ViscoelasticStep`), and :meth:`Viscoelastic.updated_state`
applies the same recurrence once the step is accepted. The limits: dt -> 0 gives
e_i = gamma_i = 1, a = 0 (from the relaxed state, the base law itself: the
instantaneous response); dt = inf gives e_i = gamma_i = 0, a = -sum g_i, H = 0, the
relaxed law :math:`W_0 - (1 - g_\infty) W_{iso}` (:attr:`Viscoelastic.relaxed`), whatever
the history.

The relaxed law keeps the base law's bulk response and g_inf times its isochoric
part; at small strain its shear modulus is g_inf mu and its bulk modulus K, so its
Young's modulus is E_inf = 9 K g_inf mu / (3 K + g_inf mu) (not g_inf E_0: the bulk
modulus does not relax).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from confiner.materials._base import Array, Hyperelastic
from confiner.materials._tensor import det3, inv3


def _exp_factors(dt: float, times: Array) -> tuple[Array, Array]:
    """e_i = exp(-dt/tau_i) and gamma_i = tau_i/dt (1 - e_i), stable for dt -> 0 and inf."""
    if not dt >= 0.0:
        raise ValueError(f"a step duration must be >= 0, got {dt!r}")
    x = dt / times
    e = np.exp(-x)
    with np.errstate(divide="ignore", invalid="ignore"):
        gamma = np.where(x > 0.0, -np.expm1(-x) / x, 1.0)
    return e, np.where(np.isinf(x), 0.0, gamma)


def _isochoric(F: Array) -> tuple[Array, Array, Array]:
    """J, J^(-1/3) (1 where J <= 0) and F_bar = J^(-1/3) F (I where J <= 0)."""
    J = det3(F)
    valid = J > 0.0
    scale = np.where(valid, np.cbrt(np.where(valid, J, 1.0)) ** -1.0, 1.0)
    F_bar = np.where(valid[..., None, None], scale[..., None, None] * F, np.eye(3))
    return J, scale, F_bar


def _sym(X: Array) -> Array:
    return 0.5 * (X + np.swapaxes(X, -1, -2))


def fictitious_stress(base: Hyperelastic, F: Array) -> Array:
    r"""The base law's second Piola-Kirchhoff stress at the isochoric F_bar = J^(-1/3) F,
    :math:`\bar S = \bar F^{-1} P_0(\bar F)`, symmetrised; shape ``(..., 3, 3)``."""
    _, _, F_bar = _isochoric(F)
    F_bar_inv, _ = inv3(F_bar)
    return _sym(np.matmul(F_bar_inv, base.stress(F_bar)))


@dataclass(frozen=True)
class ViscoelasticStep:
    r"""The incremental potential of one step (history frozen), a hyperelastic law:
    :math:`W(F) = W_0(F) + a\, W_0(J^{-1/3}F) + \tfrac12 \bar H : (J^{-2/3} C - I)`
    (see :mod:`confiner.materials._viscoelastic`).

    Parameters
    ----------
    base : Hyperelastic
        The instantaneous law W_0 (stresses in E_gel).
    weight : float
        a = sum_i g_i (gamma_i - 1), in [-sum g_i, 0].
    history : ndarray, shape (..., 3, 3)
        The symmetric history stress H_bar (E_gel), broadcast against F.
    """

    base: Hyperelastic
    weight: float
    history: Array = field(default_factory=lambda: np.zeros((3, 3)))

    def scaled(self, factor: float) -> ViscoelasticStep:
        """Every modulus (and the history stress) times ``factor``."""
        return ViscoelasticStep(self.base.scaled(factor), self.weight, factor * self.history)

    def energy(self, F: Array) -> Array:
        """The step's potential; +inf where J <= 0."""
        J, scale, F_bar = _isochoric(F)
        C = np.einsum("...kI,...kJ->...IJ", F, F)
        H = self.history
        history = 0.5 * (scale**2 * np.einsum("...IJ,...IJ->...", H, C) - np.trace(H, 0, -2, -1))
        W = self.base.energy(F) + self.weight * self.base.energy(F_bar) + history
        return np.where(J > 0.0, W, np.inf)

    def stress(self, F: Array) -> Array:
        r"""First Piola-Kirchhoff stress
        :math:`P_0(F) + a J^{-1/3}[\bar P - \tfrac13 (\bar P:F) F^{-T}]
        + J^{-2/3}[F \bar H - \tfrac13 (\bar H:C) F^{-T}]`, :math:`\bar P = P_0(\bar F)`."""
        _, scale, F_bar = _isochoric(F)
        F_inv, _ = inv3(F)
        F_inv_t = np.swapaxes(F_inv, -1, -2)
        s1, s2 = scale[..., None, None], (scale**2)[..., None, None]
        P_bar = self.base.stress(F_bar)
        P_bar_F = np.einsum("...iJ,...iJ->...", P_bar, F)[..., None, None]
        FH = np.matmul(F, self.history)
        H_C = np.einsum("...iJ,...iJ->...", FH, F)[..., None, None]
        iso = s1 * (P_bar - P_bar_F / 3.0 * F_inv_t)
        return self.base.stress(F) + self.weight * iso + s2 * (FH - H_C / 3.0 * F_inv_t)

    def tangent(self, F: Array) -> Array:
        """dP/dF (closed form, symmetric in (iJ) <-> (kL))."""
        return self._tangent_block(F, _ALL).reshape(*F.shape[:-2], 3, 3, 3, 3)

    def tangent_components(self, F: Array, rows: Array, cols: Array) -> Array:
        """Tangent entries A[(i,J),(k,L)] for the component list (rows[p], cols[p]),
        shape (..., C, C): the values of :meth:`tangent` on the active components.

        Where F vanishes outside those components and (2, 2) (the 2D kinematics), only
        that block of every term is computed; otherwise the full tangent is indexed.
        """
        active = (3 * np.asarray(rows) + np.asarray(cols)).astype(np.intp)
        block = np.union1d(active, [8]).astype(np.intp)
        outside = np.setdiff1d(_ALL, block)
        flat = F.reshape(*F.shape[:-2], 9)
        if np.any(flat[..., outside] != 0.0):
            A = self._tangent_block(F, _ALL)
            return A[..., active[:, None], active[None, :]]
        where = np.searchsorted(block, active)
        return self._tangent_block(F, block)[..., where[:, None], where[None, :]]

    def _base_tangent(self, F: Array, idx: NDArray[np.intp]) -> Array:
        if len(idx) < 9 and hasattr(self.base, "tangent_components"):
            return self.base.tangent_components(F, idx // 3, idx % 3)
        A = self.base.tangent(F).reshape(*F.shape[:-2], 9, 9)
        return A if len(idx) == 9 else A[..., idx[:, None], idx[None, :]]

    def _tangent_block(self, F: Array, idx: NDArray[np.intp]) -> Array:
        """The tangent as a matrix over the flat components ``idx`` (3 i + J) of F;
        exact where F, and so every tensor below, vanishes outside ``idx``."""
        _, scale, F_bar = _isochoric(F)
        F_inv, _ = inv3(F)
        rows, cols = idx // 3, idx % 3
        f = F[..., rows, cols]
        fit = F_inv[..., cols, rows]  # F^-T
        s1 = scale[..., None, None]
        s2 = s1**2

        def outer(x: Array, y: Array) -> Array:
            return x[..., :, None] * y[..., None, :]

        # F^-1_Li F^-1_Jk at [(i, J), (k, L)]
        cross = F_inv[..., cols[None, :], rows[:, None]] * F_inv[..., cols[:, None], rows[None, :]]
        fit_fit = outer(fit, fit)
        # The isochoric part a W_0(F_bar): D A_bar D + P_bar : d2 F_bar / dF dF.
        A_bar = self._base_tangent(F_bar, idx)
        p = self.base.stress(F_bar)[..., rows, cols]
        p_f = np.sum(p * f, axis=-1)[..., None, None]
        f_A = np.matmul(f[..., None, :], A_bar)[..., 0, :]
        A_f = np.matmul(A_bar, f[..., :, None])[..., 0]
        f_A_f = np.sum(f_A * f, axis=-1)[..., None, None]
        iso = s2 * (A_bar - (outer(fit, f_A) + outer(A_f, fit)) / 3.0 + f_A_f / 9.0 * fit_fit)
        iso += s1 * (p_f * (fit_fit / 9.0 + cross / 3.0) - (outer(fit, p) + outer(p, fit)) / 3.0)
        # The history part H_bar : (J^(-2/3) C - I) / 2; delta_ik H_LJ at [(i, J), (k, L)].
        H = np.broadcast_to(self.history, F.shape)
        fh = np.matmul(F, H)[..., rows, cols]
        h_c = np.sum(fh * f, axis=-1)[..., None, None]
        same_row = rows[:, None] == rows[None, :]
        delta_H = np.where(same_row, H[..., cols[None, :], cols[:, None]], 0.0)
        history = s2 * (
            delta_H
            - 2.0 / 3.0 * (outer(fh, fit) + outer(fit, fh))
            + h_c * (2.0 / 9.0 * fit_fit + cross / 3.0)
        )
        return self._base_tangent(F, idx) + self.weight * iso + history


#: Every flat component 3 i + J of a 3x3 tensor.
_ALL: NDArray[np.intp] = np.arange(9, dtype=np.intp)


def _number_tuple(name: str, values: Sequence[float]) -> tuple[float, ...]:
    out = tuple(float(v) for v in values)
    if not all(np.isfinite(out)):
        raise ValueError(f"{name} must be finite numbers, got {list(values)!r}")
    return out


@dataclass(frozen=True)
class Viscoelastic:
    r"""A hyperelastic law with a Prony series on its isochoric part (a
    :class:`~confiner.materials.StatefulLaw`; the model and its time integration are
    derived in :mod:`confiner.materials._viscoelastic`).

    Parameters
    ----------
    base : Hyperelastic
        The **instantaneous** law (neo-Hooke, Mooney-Rivlin, Ogden; moduli in E_gel):
        the response to a sudden deformation from the relaxed state.
    fractions : sequence of float
        g_i, each in [0, 1), the share of the instantaneous isochoric modulus that
        relaxes with time tau_i; sum < 1 (g_inf = 1 - sum g_i is what remains).
    times : sequence of float
        tau_i > 0, dimensionless (in units of the time scale t_s: tau_i = tau_i_s / t_s).

    Notes
    -----
    The state per Gauss point is ``(N + 1) * 9`` numbers: the fictitious viscous
    stresses h_i and the fictitious stress S_bar of the last committed step, each a
    flattened 3x3 (E_gel). Outside a solve (:meth:`energy`, :meth:`stress`,
    :meth:`tangent`) the law is its instantaneous response from the relaxed state,
    the base law; :attr:`relaxed` is the long-time one.

    Examples
    --------
    The one-term series is the standard linear solid; at small strain in shear,
    G(t) = G_0 (g_inf + g_1 exp(-t/tau)):

    >>> from confiner.materials import NeoHooke
    >>> sls = Viscoelastic(NeoHooke.from_youngs(1.0, 0.49), (0.6,), (2.0,))
    >>> round(sls.g_inf, 12), round(float(sls.relaxation_function(2.0)), 6)
    (0.4, 0.620728)
    """

    base: Hyperelastic
    fractions: tuple[float, ...]
    times: tuple[float, ...]

    def __post_init__(self) -> None:
        g = _number_tuple("the Prony fractions", self.fractions)
        tau = _number_tuple("the Prony times", self.times)
        object.__setattr__(self, "fractions", g)
        object.__setattr__(self, "times", tau)
        if len(g) != len(tau):
            raise ValueError(
                f"{len(g)} Prony fractions {list(g)!r} but {len(tau)} times {list(tau)!r}; "
                "give one relaxation time per fraction"
            )
        if any(not 0.0 <= x < 1.0 for x in g) or not sum(g) < 1.0:
            raise ValueError(
                f"Prony fractions {list(g)!r}: each must be in [0, 1) and their sum < 1 "
                "(1 - sum is the relaxed share g_inf)"
            )
        if any(not t > 0.0 for t in tau):
            raise ValueError(f"Prony times {list(tau)!r} must all be > 0 (units of t_s)")

    @property
    def g_inf(self) -> float:
        """The relaxed share of the isochoric modulus, 1 - sum g_i."""
        return 1.0 - sum(self.fractions)

    def relaxation_function(self, t: float | Array) -> Array:
        """g(t) = g_inf + sum_i g_i exp(-t / tau_i) (t in units of t_s)."""
        t = np.asarray(t, dtype=float)
        out = np.full_like(t, self.g_inf)
        for g, tau in zip(self.fractions, self.times, strict=True):
            out = out + g * np.exp(-t / tau)
        return out

    @property
    def relaxed(self) -> ViscoelasticStep:
        """The long-time (equilibrium) law W_0 - (1 - g_inf) W_iso, a hyperelastic law."""
        return ViscoelasticStep(self.base, -sum(self.fractions))

    # -- the Hyperelastic protocol: the instantaneous response -------------------------

    def energy(self, F: Array) -> Array:
        """The base law's energy (instantaneous response from the relaxed state)."""
        return self.base.energy(F)

    def stress(self, F: Array) -> Array:
        """The base law's first Piola-Kirchhoff stress."""
        return self.base.stress(F)

    def tangent(self, F: Array) -> Array:
        """The base law's tangent."""
        return self.base.tangent(F)

    def scaled(self, factor: float) -> Viscoelastic:
        """Every modulus times ``factor`` (the fractions and times unchanged)."""
        return Viscoelastic(self.base.scaled(factor), self.fractions, self.times)

    # -- the StatefulLaw protocol -------------------------------------------------------

    @property
    def state_size(self) -> int:
        """Numbers per Gauss point: (N + 1) flattened 3x3 stresses."""
        return 9 * (len(self.fractions) + 1)

    def _split(self, state: Array) -> tuple[Array, Array]:
        """(h_i with shape (..., N, 3, 3), S_bar_n with shape (..., 3, 3))."""
        n = len(self.fractions)
        blocks = state.reshape(*state.shape[:-1], n + 1, 3, 3)
        return blocks[..., :n, :, :], blocks[..., n, :, :]

    def initial_state(self, shape: tuple[int, ...]) -> Array:
        """The undeformed, relaxed material: every stress zero."""
        return np.zeros((*shape, self.state_size))

    def incremental(self, state: Array, dt: float) -> ViscoelasticStep:
        """The step's potential for duration ``dt`` (t_s units, > 0; inf: relaxed)."""
        e, gamma = _exp_factors(float(dt), np.asarray(self.times))
        g = np.asarray(self.fractions)
        h, S_n = self._split(state)
        H = np.einsum("i,...iJK->...JK", e, h) - float(np.dot(g, gamma)) * S_n
        return ViscoelasticStep(self.base, float(np.dot(g, gamma - 1.0)), H)

    def updated_state(self, F: Array, state: Array, dt: float) -> Array:
        """h_i <- e_i h_i + g_i gamma_i (S_bar(F) - S_bar_n); S_bar_n <- S_bar(F)."""
        e, gamma = _exp_factors(float(dt), np.asarray(self.times))
        g = np.asarray(self.fractions)
        h, S_n = self._split(state)
        S = fictitious_stress(self.base, F)
        h_new = e[:, None, None] * h + (g * gamma)[:, None, None] * (S - S_n)[..., None, :, :]
        out = np.concatenate([h_new, S[..., None, :, :]], axis=-3)
        return out.reshape(*state.shape[:-1], self.state_size)
