"""The sigmoid model of a state change and its bounded least-squares fit.

The paper fits ``f(t) = 1 / (1 + exp(-alpha (t - beta)))`` to a scaled
similarity curve with ``alpha, beta >= 0`` (``method.md``, "Sigmoid fit").
`fit_sigmoid_scipy` is that fit exactly as the paper ran it: scipy's
trust-region reflective `curve_fit` from ``(0.1, T/2)``. `fit_sigmoids` fits a
whole population of curves at once with a batched, projected
Levenberg-Marquardt: the genetic algorithm needs tens of thousands of fits, and
one numpy pass over all curves is far cheaper than one scipy call per curve.
It reaches the reference's optimum, or a lower squared error where the
reference stops early from its poor start.

`SigmoidFit.score` is the paper's ``E = alpha * beta / sigma`` for fits that
describe a change inside the recording, and 0 for fits that do not: ``E``
grows without bound along the flat valleys of the least-squares objective
(a steep sigmoid whose centre lies far beyond the last frame is 0 at every
frame, and scores ever more the further it slides), so without that rule a
fit that says nothing would outscore every real change.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from scipy.optimize import OptimizeWarning, curve_fit
from scipy.special import expit

#: The paper's starting slope; the start centre is ``T / 2``.
ALPHA_START = 0.1


def sigmoid(t: np.ndarray, alpha: float, beta: float) -> np.ndarray:
    """The paper's sigmoid, overflow-free for any ``alpha * (t - beta)``."""
    return expit(alpha * (t - beta))


def frame_index(n_frames: int) -> np.ndarray:
    """The fit's time axis: frame indices ``1..T``, as the paper's ``beta = T/2`` implies."""
    return np.arange(1, n_frames + 1, dtype=np.float64)


def logit(p: float) -> float:
    """The inverse of the sigmoid: where ``expit`` reaches ``p`` (+-inf at 1 and 0)."""
    with np.errstate(divide="ignore"):
        return float(np.log(p) - np.log1p(-p))


@dataclass(frozen=True)
class SigmoidFit:
    """Fitted parameters of one or many curves (scalars or arrays of equal shape).

    ``alpha`` is per frame, ``beta`` a frame index, ``sigma`` the root mean
    squared error, all of a fit to ``n_frames`` frames; ``ok`` is false where
    the fit failed or is not finite.
    """

    alpha: np.ndarray
    beta: np.ndarray
    sigma: np.ndarray
    ok: np.ndarray
    n_frames: int

    def crossing(self, threshold: float) -> np.ndarray:
        """The frame index at which the fitted sigmoid reaches ``threshold``."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.beta + logit(threshold) / self.alpha

    def margin(self, threshold: float) -> np.ndarray:
        """How far inside the recording the fitted change lies, as a fraction of its
        length: the least distance of ``beta`` and of the crossing of ``threshold``
        from the first and the last frame; negative where either lies outside."""
        crossing = self.crossing(threshold)
        nearest = np.minimum.reduce([self.beta - 1, self.n_frames - self.beta, crossing - 1, self.n_frames - crossing])
        return nearest / max(self.n_frames - 1, 1)

    def inside(self, threshold: float) -> np.ndarray:
        """Whether the fit describes a change within the recording: its centre ``beta``
        and its crossing of ``threshold`` both lie on frames ``1..T``."""
        return self.margin(threshold) >= 0

    def score(self, threshold: float) -> np.ndarray:
        """``E = alpha * beta / sigma`` where the fit changes inside the recording (see
        `inside`), 0 elsewhere and for a failed or non-finite fit."""
        with np.errstate(divide="ignore", invalid="ignore"):
            e = self.alpha * self.beta / self.sigma
        return np.where(self.ok & self.inside(threshold) & np.isfinite(e), e, 0.0)


def fit_sigmoid_scipy(y: np.ndarray, max_evaluations: int | None = None) -> SigmoidFit:
    """The reference fit of one curve: ``curve_fit`` (TRF) from ``(0.1, T/2)``.

    A fit that exhausts its evaluation budget is reported as failed, not raised.
    """
    y = np.asarray(y, dtype=np.float64)
    t = frame_index(y.size)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", OptimizeWarning)
            (alpha, beta), _ = curve_fit(
                sigmoid, t, y, p0=(ALPHA_START, y.size / 2),
                bounds=([0.0, 0.0], [np.inf, np.inf]), max_nfev=max_evaluations,
            )
    except (RuntimeError, ValueError):
        return SigmoidFit(np.float64(0), np.float64(0), np.float64(np.inf), np.bool_(False), y.size)
    sigma = np.sqrt(np.mean((y - sigmoid(t, alpha, beta)) ** 2))
    ok = np.isfinite(alpha) and np.isfinite(beta) and np.isfinite(sigma)
    return SigmoidFit(np.float64(alpha), np.float64(beta), np.float64(sigma), np.bool_(ok), y.size)


def initial_guess(curves: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A start near the optimum, read off each curve's shape at the evenly spaced frames ``t``.

    For a sigmoid sampled at ``t = 1..T``, ``sum f = T + 1/2 - beta`` and
    ``sum f (1 - f) = 1 / alpha`` (up to the tails outside the data), so the
    area under the curve locates ``beta`` and the area under ``y (1 - y)``
    gives ``alpha``; every k-th frame gives both areas as k times its sums.
    Both are sums, hence robust to frame noise; noise only
    flattens the start, which Levenberg-Marquardt sharpens. The paper's start
    ``alpha = 0.1`` is a near step in frame units whose gradient in ``alpha``
    almost vanishes, which is why scipy can take hundreds of evaluations from it.
    """
    spacing = t[1] - t[0] if t.size > 1 else 1.0
    area = spacing * curves.sum(axis=-1)
    beta = np.clip(t[-1] + spacing / 2 - area, t[0], t[-1])
    spread = area - spacing * np.einsum("ij,ij->i", curves, curves)  # sum y (1 - y)
    alpha = 1.0 / np.maximum(spread, 1.0)
    return alpha, beta


#: Frames times curves per block in `_derivatives`: the block's five work
#: arrays (about 650 KB of float64) stay in a core's L2 cache (measured
#: fastest on this project's 2-core machine).
_BLOCK_ELEMENTS = 16384
#: The factors 16, 8, 8 that `_derivatives`' three per-frame terms carry.
_TERM_FACTORS = np.array([16.0, 8.0, 8.0])[:, None]


@dataclass(frozen=True)
class _TimeBasis:
    """The frame indices ``t`` as `_derivatives` uses them, built once per fit in the
    precision of its per-frame work: ``(t, 1)`` for the sigmoid's argument, and
    ``(1, u, u^2)`` of the centred ``u = t - centre`` for the sums, which keeps
    their centring on ``beta`` well conditioned."""

    arguments: np.ndarray
    powers: np.ndarray
    centre: float

    @classmethod
    def of(cls, t: np.ndarray, dtype: np.dtype) -> _TimeBasis:
        centre = float(t[0] + t[-1]) / 2
        u = t - centre
        ones = np.ones_like(t)
        return cls(np.stack([t, ones]).astype(dtype), np.stack([ones, u, u * u], axis=1).astype(dtype), centre)


def _derivatives(curves: np.ndarray, basis: _TimeBasis, alpha: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """Squared error, exact Hessian, Gauss-Newton diagonal and gradient of each curve's fit.

    Each curve ``y`` of ``curves`` is sampled at the frame indices of
    ``basis`` and evaluated at its ``alpha``, ``beta``. Returns an
    (8, len(curves)) array: ``sse``, the Hessian ``(h11, h12, h22)`` of
    ``sse / 2``, the diagonal ``(n11, n22)`` of Gauss-Newton's ``J^T J``, and
    the descent direction ``J^T r`` as ``(g1, g2)``.

    The exact Hessian (``J^T J`` less the residuals' curvature) makes steps
    near the optimum converge quadratically on noisy curves, where
    Gauss-Newton alone is only linear. The arithmetic is arranged for few
    passes: with ``H = tanh(alpha (t - beta) / 2)``, ``f = (1 + H) / 2``,
    ``2 r = 2 y - 1 - H``, ``4 df/dz = 1 - H^2`` and ``d2f/dz2 = -H df/dz``,
    and every sum over ``t`` of a term times ``(t - beta)^k`` follows from
    one matrix product with ``(1, u, u^2)``. The per-frame work runs in
    cache-sized blocks on reused arrays in the precision of ``curves``, the
    per-curve algebra once for all in float64.
    """
    n_curves, n_frames = curves.shape
    size = max(1, _BLOCK_ELEMENTS // n_frames)
    sums = np.empty((3, n_curves, 3))
    sse = np.empty(n_curves)
    work = np.empty((5, min(size, n_curves), n_frames), dtype=curves.dtype)
    coefficients = np.stack([0.5 * alpha, -0.5 * alpha * beta], axis=1).astype(curves.dtype)
    for lo in range(0, n_curves, size):
        hi = min(lo + size, n_curves)
        tanh, residual2, slope4, rg8, rc8 = work[:, :hi - lo]
        np.matmul(coefficients[lo:hi], basis.arguments, out=tanh)
        np.tanh(tanh, out=tanh)
        np.multiply(curves[lo:hi], 2.0, out=residual2)
        residual2 -= 1.0
        residual2 -= tanh  # 2 r
        np.multiply(tanh, tanh, out=slope4)
        np.subtract(1.0, slope4, out=slope4)  # 4 df/dz
        np.multiply(slope4, residual2, out=rg8)  # 8 r df/dz
        np.multiply(rg8, tanh, out=rc8)  # -8 r d2f/dz2
        np.multiply(slope4, slope4, out=slope4)  # 16 (df/dz)^2
        sums[:, lo:hi] = (work[2:, :hi - lo].reshape(-1, n_frames) @ basis.powers).reshape(3, hi - lo, 3)
        sse[lo:hi] = np.einsum("ij,ij->i", residual2, residual2)
    # Re-centre each sum of x (1, u, u^2) into sums of x (t - beta)^k, k = 0, 1, 2,
    # and undo the factors 16, 8, 8 of the three terms.
    s0, s1, s2 = sums[..., 0], sums[..., 1], sums[..., 2]
    offset = beta - basis.centre
    k0, k1, k2 = s0, s1 - offset * s0, s2 - 2 * offset * s1 + offset * offset * s0
    k0, k1, k2 = (k / _TERM_FACTORS for k in (k0, k1, k2))
    gg0, gg1, gg2 = k0[0], k1[0], k2[0]  # sum g^2 (t - beta)^k
    gr0, gr1 = k0[1], k1[1]  # sum g r (t - beta)^k
    rc0, rc1, rc2 = k0[2], k1[2], k2[2]  # -sum r d2f/dz2 (t - beta)^k
    # Jacobian columns: df/dalpha = g (t - beta), df/dbeta = -alpha g, and
    # d2z/dalpha dbeta = -1, so the cross term gains sum g r.
    return np.stack([
        sse / 4,
        gg2 + rc2, -alpha * (gg1 + rc1) + gr0, alpha * alpha * (gg0 + rc0),
        gg2, alpha * alpha * gg0,
        gr1, -alpha * gr0,
    ])


def fit_sigmoids(
    curves: np.ndarray,
    max_iterations: int = 100,
    tolerance: float = 1e-10,
    step_tolerance: float = 1e-8,
) -> SigmoidFit:
    """Fit the sigmoid to each row of ``curves`` (P x T) at once.

    Projected Levenberg-Marquardt started from `_coarse_fit`; each curve
    stops when a step improves its squared error by less than ``tolerance``
    relative, or moves each parameter by less than ``step_tolerance``
    relative; only unfinished curves are evaluated again. A fit that a much
    steeper or gentler sigmoid at its centre, or a steep one at the centre of
    the curve's best step, beats (`_other_valley`) is refitted from there. A fit that `_doubtful` flags may sit in one of the
    objective's poor local minima (its flat valleys and step-like plateaus,
    where the gradient vanishes); it is refitted from `_restarts` and keeps
    the best fit found.
    """
    curves = np.atleast_2d(np.asarray(curves, dtype=np.float64))
    n_frames = curves.shape[1]
    t = frame_index(n_frames)
    options = dict(max_iterations=max_iterations, tolerance=tolerance, step_tolerance=step_tolerance)
    alpha, beta = _coarse_fit(curves, t)
    alpha, beta, sse = _levenberg_marquardt(curves, t, alpha, beta, **options)
    other_alpha, other_beta, beaten = _other_valley(curves, t, alpha, beta)
    other = np.flatnonzero(beaten)
    if other.size:
        # Refitted from the other valley, kept where it ends better.
        a, b, e = _levenberg_marquardt(curves[other], t, other_alpha[other], other_beta[other], **options)
        better = e < sse[other]
        alpha[other[better]], beta[other[better]], sse[other[better]] = a[better], b[better], e[better]
    doubtful = np.flatnonzero(_doubtful(curves, alpha, beta, sse))
    if doubtful.size:
        # Every restart of every doubtful curve in one batch, then each curve's best fit.
        starts = _restarts(curves[doubtful], t)
        stacked = np.tile(curves[doubtful], (len(starts), 1))
        a, b = (np.concatenate(side) for side in zip(*starts))
        a, b, e = _levenberg_marquardt(stacked, t, a, b, **options)
        a, b, e = (np.vstack([previous[doubtful], x.reshape(len(starts), -1)]) for previous, x in
                   ((alpha, a), (beta, b), (sse, e)))
        best = np.argmin(e, axis=0), np.arange(doubtful.size)
        alpha[doubtful], beta[doubtful], sse[doubtful] = a[best], b[best], e[best]
    sigma = np.sqrt(sse / n_frames)
    ok = np.isfinite(alpha) & np.isfinite(beta) & np.isfinite(sigma)
    return SigmoidFit(alpha, beta, sigma, ok, n_frames)


def _doubtful(curves: np.ndarray, alpha: np.ndarray, beta: np.ndarray, sse: np.ndarray) -> np.ndarray:
    """Fits that may have stopped in a poor local minimum: on the ``alpha = 0`` corner
    (``f = 1/2`` whatever ``beta``), centred outside the recording, steeper than
    two frames (a step, whose error is flat between frames), changing by less than
    half over the recording, or explaining less than half the curve's variance.
    The first four are where the objective's gradient vanishes; the last is
    where noise makes it many-valleyed."""
    n_frames = curves.shape[1]
    rise = sigmoid(n_frames, alpha, beta) - sigmoid(1, alpha, beta)
    variance = np.einsum("ij,ij->i", curves, curves) - curves.sum(axis=1) ** 2 / n_frames
    return ((alpha <= 0) | (beta < 1) | (beta > n_frames) | (alpha > _STEEPEST) | (rise < 0.5)
            | (sse > 0.5 * variance))


#: The slopes, as multiples of a fit's, that `_other_valley` tries at the fit's centre; the
#: widths, in frames, of the sigmoids it tries at the centre of the curve's best step (a rise
#: from 0 to 1 in ``w`` frames at the centre's slope: ``alpha = 4 / w``); and on about how
#: many frames.
_SLOPE_FACTORS = np.array([1 / 16, 1 / 4, 4.0, 16.0])
_STEP_WIDTHS = 2.0 ** np.arange(1, 8)  # 2, 4, ..., 128
_PROBE_POINTS = 100


def _other_valley(curves: np.ndarray, t: np.ndarray, alpha: np.ndarray,
                  beta: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The best of the sigmoids `_SLOPE_FACTORS` steeper or gentler than each fit at its
    centre and of those `_STEP_WIDTHS` wide at the centre of the curve's best step from 0
    to 1, and whether it fits the curve better than the fit, judged on a sample of frames.

    A step from a plateau that no sigmoid reaches (a level of 0.46, then 1) has
    two valleys, a gentle slope across the plateau and a steep one at the step,
    and a noisy rise can have them too; a fit ends in the one its start leads
    to even where the other is lower, and nothing about it looks doubtful. The
    steep valley may lie far from the gentle one's centre (a step near the last
    frame, a gentle fit centred beyond it), where the step's centre finds it.
    The errors on `_PROBE_POINTS` of the frames, in float32 and with
    ``2 r = 2 y - 1 - tanh(alpha (t - beta) / 2)``, cost a tenth of a full
    evaluation of a long curve.
    """
    stride = max(1, curves.shape[1] // _PROBE_POINTS)
    levels = (2 * curves[:, ::stride] - 1).astype(np.float32)
    frames = t[::stride]
    # The best step from 0 to 1, just before sample k = 0..n: it costs each sample before it
    # y^2 and each from it on (1 - y)^2, so it lies where the running sum of y^2 - (1 - y)^2
    # = 2 y - 1 is least (0 before the first sample). Its centre is half way between samples,
    # 0 before the first and half a stride after the last.
    running = np.concatenate([np.zeros((len(curves), 1)), np.cumsum(levels, axis=1)], axis=1)
    edges = np.concatenate([[0.0], (frames[1:] + frames[:-1]) / 2, [frames[-1] + stride / 2]])
    step_beta = edges[np.argmin(running, axis=1)]

    def probe_errors(slopes: np.ndarray, centres: np.ndarray) -> np.ndarray:
        half_offsets = ((frames - centres[:, None]) / 2).astype(np.float32)
        residuals = levels - np.tanh(slopes[:, :, None].astype(np.float32) * half_offsets)
        return np.einsum("kij,kij->ki", residuals, residuals)

    own = np.concatenate([[1.0], _SLOPE_FACTORS])[:, None] * alpha  # the fit's own slope first
    stepped = np.broadcast_to(4.0 / _STEP_WIDTHS[:, None], (_STEP_WIDTHS.size, len(curves)))
    slopes = np.concatenate([own, stepped])
    centres = np.concatenate([np.broadcast_to(beta, own.shape), np.broadcast_to(step_beta, stepped.shape)])
    errors = np.concatenate([probe_errors(own, beta), probe_errors(stepped, step_beta)])
    best, curve = 1 + np.argmin(errors[1:], axis=0), np.arange(len(curves))
    return slopes[best, curve], centres[best, curve], errors[best, curve] < errors[0]


#: The steepest slope (per frame) a fit may end on before `_doubtful` doubts it.
_STEEPEST = 0.5
#: Frames per sample on which `_grid` is evaluated.
_GRID_POINTS = 200


def _grid(n_frames: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``(alpha, beta)`` points `_restarts` searches, in two families: sigmoids
    that rise within the recording (up to two per frame, centred from the first
    frame to a quarter past the last), and gentle ones placed by their level at
    mid-recording (a rise of at most four over it: the slopes and offsets that
    fit trends and flat levels, whose centre may lie far outside)."""
    steep, centres = np.meshgrid(np.geomspace(4.0 / n_frames, 2.0, 10), np.linspace(0.0, 1.25 * n_frames, 26))
    gentle, levels = np.meshgrid(np.geomspace(0.01 / n_frames, 4.0 / n_frames, 8), np.linspace(0.05, 0.95, 19))
    placed = np.maximum((n_frames + 1) / 2 - (np.log(levels) - np.log1p(-levels)) / gentle, 0.0)
    return np.concatenate([steep.ravel(), gentle.ravel()]), np.concatenate([centres.ravel(), placed.ravel()])


def _restarts(curves: np.ndarray, t: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Starts for a refit, each away from where the first fit may have stalled.

    The best point of `_grid` (each curve's squared error at every grid point
    is one matrix product on a sample of its frames), and `_trend_start`.
    """
    n_frames = curves.shape[1]
    grid_alpha, grid_beta = _grid(n_frames)
    stride = max(1, n_frames // _GRID_POINTS)
    model = sigmoid(t[::stride], grid_alpha[:, None], grid_beta[:, None])  # grid x frames
    error = np.einsum("ij,ij->i", model, model)[None, :] - 2 * curves[:, ::stride] @ model.T
    best = np.argmin(error, axis=1)
    return [(grid_alpha[best], grid_beta[best]), _trend_start(curves, t)]


def _trend_start(curves: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The sigmoid whose level and slope at mid-recording are the curve's least-squares
    line: the optimum's neighbourhood for the flat and gently trending curves that
    noise gives, where the objective's valleys are too flat for the steps to cross.

    A falling or flat line gives the flat valley ``alpha -> 0``, ``alpha * beta =
    -logit(level)``; a centre that would lie before the first frame is held on the
    bound ``beta = 0``, with the slope that keeps the mean level.
    """
    middle = (t[0] + t[-1]) / 2
    u = t - middle
    level = np.clip(curves.mean(axis=1), 1e-6, 1 - 1e-6)
    slope = np.maximum((curves @ u) / (u @ u), 0.0)
    alpha = np.maximum(slope / (level * (1 - level)), 1e-10)
    log_odds = np.log(level) - np.log1p(-level)
    beta = middle - log_odds / alpha
    on_bound = beta < 0
    alpha = np.where(on_bound, log_odds / middle, alpha)
    return alpha, np.where(on_bound, 0.0, beta)


#: Frames per sample of the coarse fit that finds the full fit's start.
_COARSE_POINTS = 300


def _coarse_fit(curves: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`initial_guess` refined on every k-th frame, where each step costs 1/k of a full one.

    The full fit then starts close enough for a few quadratically converging
    steps. The sample is fitted in float32, whose error is far below what the
    full fit corrects anyway: it halves the memory traffic and makes tanh
    four times cheaper.
    """
    stride = curves.shape[1] // _COARSE_POINTS
    if stride < 2:
        return initial_guess(curves, t)
    sample, times = np.ascontiguousarray(curves[:, ::stride], dtype=np.float32), t[::stride]
    alpha, beta = initial_guess(sample, times)
    alpha, beta, _ = _levenberg_marquardt(sample, times, alpha, beta,
                                          max_iterations=20, tolerance=1e-5, step_tolerance=1e-4)
    return alpha, beta


#: The most a step may multiply alpha by (beyond a slope of one rise per recording).
_GROWTH = 10.0


def _levenberg_marquardt(
    curves: np.ndarray,
    t: np.ndarray,
    alpha: np.ndarray,
    beta: np.ndarray,
    max_iterations: int,
    tolerance: float,
    step_tolerance: float,
    newton_tolerance: float = 1e-5,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Batched projected Levenberg-Marquardt from ``(alpha, beta)``; returns the fit and its squared error.

    The per-frame work runs in the precision of ``curves``.
    """
    n_curves, n_frames = curves.shape
    alpha, beta = alpha.astype(np.float64), beta.astype(np.float64)
    basis = _TimeBasis.of(t, curves.dtype)
    state = _derivatives(curves, basis, alpha, beta)
    # Marquardt's damping scaled by the largest curvature seen so far (as MINPACK
    # does), so a parameter whose column vanishes for a moment is still damped.
    scale = state[4:6].copy()
    damping = np.full(n_curves, 1e-3)
    active = np.arange(n_curves)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(max_iterations):
            current = state[:, active]
            a, b = alpha[active], beta[active]
            step_a, step_b = _damped_step(current, damping[active], scale[:, active], b)
            # Near the optimum the Newton step's predicted gain is exact up to
            # cubic terms: once it is below ``newton_tolerance`` of the error, the
            # step below 1e-3 of each parameter and its change of the sigmoid's
            # argument below 1e-2 at every frame (so the remaining error is of
            # order 1e-6), take the step and its predicted error unevaluated.
            h11, h12, h22 = current[1:4]
            predicted = 2 * (current[6] * step_a + current[7] * step_b) - (
                h11 * step_a ** 2 + 2 * h12 * step_a * step_b + h22 * step_b ** 2)
            reach = np.maximum(b - t[0], t[-1] - b)  # the frame farthest from the centre
            settled = ((h11 > 0) & (h11 * h22 > h12 ** 2) & (predicted >= 0)
                       & (predicted <= newton_tolerance * current[0])
                       & (np.abs(step_a) <= 1e-3 * a) & (np.abs(step_b) <= 1e-3 * b)
                       & (np.abs(step_a) * reach + a * np.abs(step_b) <= 1e-2))
            if settled.any():
                final = active[settled]
                alpha[final] = a[settled] + step_a[settled]
                beta[final] = b[settled] + step_b[settled]
                state[0, final] -= predicted[settled]
                keep = ~settled
                active, a, b, step_a, step_b, current = (
                    active[keep], a[keep], b[keep], step_a[keep], step_b[keep], current[:, keep])
                if active.size == 0:
                    break
            lam = damping[active]
            # A step that would take alpha below 0 goes half way to the bound instead,
            # beta along with it: landing on alpha = 0 (f = 1/2 whatever beta, so no
            # gradient in beta) would trap the fit in that corner.
            # A step that would make the sigmoid more than ten times steeper is
            # shortened too: such leaps land on the plateaus of a near-step or a
            # saturated sigmoid, whose error is flat, and never come back.
            shorten = np.where(a + step_a < 0, 0.5 * a / np.abs(step_a), 1.0)
            leap = a + step_a > _GROWTH * a + 1.0 / n_frames
            shorten = np.where(leap, (_GROWTH - 1) * a / step_a, shorten)
            new_a, new_b = a + shorten * step_a, np.maximum(b + shorten * step_b, 0.0)
            trial = _derivatives(curves[active], basis, new_a, new_b)
            better = trial[0] < current[0]
            moved = (np.abs(new_a - a) > step_tolerance * (a + 1e-300)) | (
                np.abs(new_b - b) > step_tolerance * (b + 1e-300))
            done = ~moved | (better & (current[0] - trial[0] <= tolerance * current[0])) | (lam > 1e12)
            take = active[better]
            alpha[take], beta[take], state[:, take] = new_a[better], new_b[better], trial[:, better]
            scale[:, take] = np.maximum(scale[:, take], trial[4:6, better])
            damping[active] = np.where(better, np.maximum(lam * 0.3, 1e-12), lam * 10.0)
            active = active[~done]
            if active.size == 0:
                break
    return alpha, beta, state[0]


def _damped_step(state: np.ndarray, damping: np.ndarray, scale: np.ndarray,
                 b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The damped Newton step of each curve, ``beta`` held on its bound when the step pushes it out.

    Where the exact Hessian is not positive definite (far from the optimum, or
    along the curved valleys of noisy curves), the damping is raised past its
    most negative curvature, measured in the damping's scaling: such a valley
    is then crossed in a few steps, where Gauss-Newton's would creep along it.
    """
    h11, h12, h22, r1, r2 = state[1], state[2], state[3], state[6], state[7]
    s1, s2 = scale
    u, v = h11 / s1, h22 / s2
    lowest = 0.5 * (u + v) - np.hypot(0.5 * (u - v), h12 / np.sqrt(s1 * s2))
    shift = damping + np.maximum(-lowest, 0.0)
    d11, d22 = h11 + shift * s1, h22 + shift * s2
    det = d11 * d22 - h12 * h12
    step_a = (r1 * d22 - h12 * r2) / det
    step_b = (d11 * r2 - h12 * r1) / det
    # beta on its bound 0 that the step pushes further out stays there, and alpha
    # is solved alone (an active-set step). alpha never reaches its bound: every
    # start is above it, and `_levenberg_marquardt` stops a step half way to it.
    hold = (b <= 0) & (step_b < 0)
    step_a = np.where(hold, r1 / d11, step_a)
    step_b = np.where(hold, 0.0, step_b)
    singular = ~(np.isfinite(step_a) & np.isfinite(step_b))
    step_a[singular] = step_b[singular] = 0.0
    return step_a, step_b
