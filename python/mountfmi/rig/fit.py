"""Fit mount parameters to a measured transmissibility (scipy.optimize.least_squares).

    res = fit(frf, model="typeII", fixed={"M": 0.285})      # -> FitResult
    print(res.table()); plot_fit(res, "fit.png")

frf is an `estimate.FRF` (from `mountfmi.rig.measured.read_csv` / `read_uff`, or a virtual
test of `mountfmi.rig.hammer`). Models (`models()`):

    every mount of the catalogue      its exact T(s), derived by the exporter from the
    (parallel, series, typeI, ...)    mount's equations (mountfmi.mounts), with the
                                      parameters its FMUs declare (M, K, C, Cd, Kd...);
                                      a mount that is not linear has none and is refused
                                      (fit its FMU's linearisation with model "fmu")
    rig-parallel, rig-series          the rig's modules with the Prony pad (mountfmi.rig.hammer:
                                      M, K, k_pad and the pad's g_*, tau_*)
    fmu                               any FMU, linearised through its directional
                                      derivatives: T = output / reference per input
                                      (FMUModel; e.g. RigSeries: f_hammer -> a_plate / a_base)

Residuals, over the frequencies of `band`: the complex log ratio
ln(T_model / T_measured) = (ln|T_m| - ln|T_d|) + j (phase difference, wrapped), real and
imaginary parts stacked, i.e. log-magnitude (in nepers) and phase (in radians) with
equal weight. With coherence gamma^2 given (weighting="coherence") each bin is weighted
by 1/sigma, sigma = sqrt((1 - gamma^2) / gamma^2), the standard deviation of ln|H1| and
of its phase for one average (Bendat & Piersol: sqrt((1 - gamma^2) / (2 n_d gamma^2)) for
n_d averages; the constant is absorbed in s^2); gamma^2 is capped at 1 - 1e-6 and
sigma^2 smoothed over 9 bins (`coherence_weights`).
The model is evaluated at s = frf.s_real + j w, which undoes an exponential window
exactly (the windowed estimate is T(s_real + j w), see mountfmi.rig.hammer).

Parameters are fitted in log space (they stay positive). Several starts guard against
local minima: a grid of factors 0.2, 1, 5 on every fitted parameter around a guess from
the measured peak (or around `initial`) is screened by its cost, and least_squares
descends from the plain guess and the best `n_descents - 1` grid points; the lowest
minimum is kept.

Uncertainty: J the Jacobian of the weighted residuals with respect to ln p at the
solution (central differences), s^2 = sum r^2 / (m - n), cov(ln p) = s^2 (J^T J)^-1
(covariance="iid"); the 95 % interval of p is exp(ln p +- t_{0.975, m-n} sigma) and
stderr = p sigma (delta method). That assumes independent bins, which holds for an
unwindowed FFT of white noise (and for the synthetic tests) but not after an
exponential window: exp(-a t) on a record of length T correlates neighbouring bins
(the noise is averaged over the effective length T mean(w^2) only), and the plain
interval is then too narrow by about sqrt(2 a T / (1 - exp(-2 a T))) -- 2.8 for the rig
test's default a T = 4; 95 % intervals covered the truth in only 55 % of virtual tests.
covariance="window" multiplies the iid covariance by that factor (`window_inflation`,
T = 1/df from the bin spacing): 96-98 % coverage over 60 virtual tests of each rig
module (slightly conservative). "auto" (default) uses it when s_real > 0, else "iid".
"hac" is a Newey-West covariance (Bartlett weights) for other correlated residuals; it
undercovers with few bins (about 75 % in the same study).

Identifiability: T depends on the stiffnesses and dampings only through k(s)/M, so M
cannot be fitted together with them; it is fixed (the plate's 285 g for the rig models,
the article's 250 kg for the quarter-car ones unless given).
"""
from __future__ import annotations

import itertools
import json
import sys
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Optional, Sequence

import numpy as np

from .. import mounts
from .. import parameters
from . import hammer as rig_mod
from ..estimate import FRF

__all__ = ["models", "COVARIANCES", "FMUModel", "coherence_weights", "window_inflation",
           "FitResult", "fit", "model_response", "parameters_of", "default_fit", "plot_fit",
           "write_fit_csv", "register_cli"]



def _closed(fmu_dir=None) -> tuple:
    """The catalogue's mounts (fitted through their exact transfer functions)."""
    return mounts.names(fmu_dir)


def _rig_models(fmu_dir=None) -> tuple:
    return tuple(f"rig-{c}" for c in rig_mod.configs(fmu_dir))


def models(fmu_dir=None) -> tuple:
    """Every model `fit` takes: the catalogue's mounts, the rig modules, "fmu"."""
    return _closed(fmu_dir) + _rig_models(fmu_dir) + ("fmu",)


_RIG_PARAMS = ("M", "K", "k_pad", *rig_mod.PAD_SHAPE)
COH_CAP = 1.0 - 1e-6
COVARIANCES = ("auto", "iid", "window", "hac")


@dataclass(frozen=True)
class FMUModel:
    """T = H(input -> output) / H(input -> reference) of a linearised FMU (reference None:
    T = H(input -> output)). The input's declared derivative inputs are driven
    consistently (j w times the input), as fmu.Linearization.frequency_response does."""
    path: str
    input: str = "f_hammer"
    output: str = "a_plate"
    reference: Optional[str] = "a_base"

    def parameters(self) -> dict:
        from .. import fmu as fmu_mod
        lf = fmu_mod.open_fmu(self.path, need="me")
        out = {}
        for v in lf.md.modelVariables:
            if (v.causality == "parameter" and v.type == "Real" and v.start is not None
                    and "." not in v.name):
                out[v.name] = float(v.start)
        return out

    def response(self, freq_hz, s_real: float, params: Mapping[str, float]):
        from .. import fmu as fmu_mod
        lin = fmu_mod.linearize(self.path, dict(params))
        s = s_real + 2j * np.pi * np.asarray(freq_hz, float)
        weights = {self.input: np.ones_like(s)}
        cur, w = self.input, np.ones_like(s)
        while cur in lin.input_derivatives:
            cur = lin.input_derivatives[cur]
            w = w * s
            weights[cur] = w

        def h(out_name):
            total = np.zeros(s.shape, complex)
            for name, wt in weights.items():
                if name in lin.inputs:
                    total = total + wt * rig_mod.lti_response(lin, s, name, out_name)
            return total
        for n in (self.input,):
            if n not in lin.inputs:
                raise ValueError(f"{Path(self.path).name} has no input {n!r} "
                                 f"(inputs: {', '.join(lin.inputs)})")
        for n in (self.output, self.reference):
            if n is not None and n not in lin.outputs:
                raise ValueError(f"{Path(self.path).name} has no output {n!r} "
                                 f"(outputs: {', '.join(lin.outputs)})")
        T = h(self.output)
        return T / h(self.reference) if self.reference else T


def parameters_of(model: str, fmu: Optional[FMUModel] = None) -> tuple:
    """Names of the parameters a model takes."""
    if model in _closed():
        return mounts.get(model).names
    if model in _rig_models():
        return _RIG_PARAMS
    if model == "fmu":
        if fmu is None:
            raise ValueError("model 'fmu' needs an FMUModel (fmu=...)")
        return tuple(fmu.parameters())
    raise ValueError(f"unknown model {model!r}; expected one of {', '.join(models())}")


def default_fit(model: str) -> tuple:
    """What is fitted unless told: every mount parameter but M (closed forms), K and k_pad
    (rig models: the pad's shape g_*, tau_* stays)."""
    if model in _closed():
        m = mounts.get(model)
        return tuple(p.name for p in m.mount_parameters)
    if model in _rig_models():
        return ("K", "k_pad")
    raise ValueError("model 'fmu' needs the parameters to fit named explicitly")


def _defaults(model: str, fmu: Optional[FMUModel]) -> dict:
    if model in _closed():
        return {n: float(v) for n, v in mounts.get(model).defaults.items()}
    if model in _rig_models():
        return {n: float(rig_mod.DEFAULTS[n]) for n in _RIG_PARAMS}
    return fmu.parameters()


def model_response(model: str, freq_hz, params: Mapping[str, float], s_real: float = 0.0,
                   fmu: Optional[FMUModel] = None):
    """Complex T(s_real + j 2 pi f) of a model at the full parameter set `params`."""
    f = np.asarray(freq_hz, float)
    s = s_real + 2j * np.pi * f
    if model in _closed():
        return mounts.get(model).transmissibility_s(s, **params)
    if model in _rig_models():
        return rig_mod.transmissibility_s(model.split("-", 1)[1], s, **params)
    if model == "fmu":
        return fmu.response(f, s_real, params)
    raise ValueError(f"unknown model {model!r}; expected one of {', '.join(models())}")


@dataclass(frozen=True, eq=False)
class FitResult:
    model: str
    names: tuple                 # fitted parameters
    values: dict                 # fitted values
    fixed: dict                  # parameters held
    initial: dict                # start values (guess or `initial`)
    stderr: dict                 # p * sigma(ln p)
    ci95: dict                   # name -> (lo, hi), 95 % interval of p
    correlation: np.ndarray
    s2: float                    # residual variance sum r^2 / (m - n) (weighted)
    dof: int
    rms_db: float                # unweighted rms of the log-magnitude error [dB]
    rms_phase_deg: float         # unweighted rms of the phase error [deg]
    frequency_hz: np.ndarray     # fitted bins
    measured: np.ndarray
    coherence: Optional[np.ndarray]
    fitted_response: np.ndarray
    initial_response: np.ndarray
    residuals: np.ndarray        # weighted residuals at the solution (re parts, im parts)
    s_real: float
    band: tuple
    weighting: str
    covariance: str              # "iid", "window" (iid x inflation) or "hac"
    inflation: float             # variance factor of the window correction (1 for iid)
    hac_lag: int
    nfev: int
    starts: int
    success: bool
    message: str
    seconds: float = 0.0

    @property
    def params(self) -> dict:
        """The full parameter set of the fitted model."""
        return {**self.fixed, **self.values}

    def contains(self, truth: Mapping[str, float]) -> dict:
        """name -> whether truth[name] lies in the 95 % interval."""
        return {n: bool(self.ci95[n][0] <= truth[n] <= self.ci95[n][1]) for n in self.names
                if n in truth}

    def table(self) -> str:
        lines = [f"model {self.model}: {len(self.frequency_hz)} frequencies in "
                 f"{self.band[0]:g}-{self.band[1]:g} Hz, weighting {self.weighting}, "
                 f"s_real {self.s_real:g} 1/s, {self.starts} start(s), {self.nfev} evaluations",
                 f"covariance {self.covariance}"
                 + (f" (x {self.inflation:.3g}: exponential-window correction)"
                    if self.covariance == "window" else "")
                 + (f" (Newey-West, lag {self.hac_lag})" if self.covariance == "hac" else ""),
                 f"{'parameter':>10s} {'initial':>12s} {'fitted':>12s} {'std. error':>12s}"
                 f"   95 % interval"]
        for n in self.names:
            lo, hi = self.ci95[n]
            lines.append(f"{n:>10s} {self.initial[n]:12.5g} {self.values[n]:12.5g} "
                         f"{self.stderr[n]:12.3g}   [{lo:.5g}, {hi:.5g}]")
        for n, v in self.fixed.items():
            lines.append(f"{n:>10s} {'':12s} {v:12.5g} {'(fixed)':>12s}")
        lines.append(f"residual: s = {math.sqrt(self.s2):.4g} (weighted, dof {self.dof}); "
                     f"rms {self.rms_db:.3f} dB in magnitude, {self.rms_phase_deg:.3f} deg in phase")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        return {"model": self.model, "fitted": self.values, "fixed": self.fixed,
                "initial": self.initial, "stderr": self.stderr,
                "ci95": {k: list(v) for k, v in self.ci95.items()},
                "correlation": self.correlation.tolist(), "names": list(self.names),
                "s": math.sqrt(self.s2), "dof": self.dof, "rms_db": self.rms_db,
                "rms_phase_deg": self.rms_phase_deg, "s_real": self.s_real,
                "band": list(self.band), "weighting": self.weighting,
                "covariance": self.covariance, "inflation": self.inflation,
                "hac_lag": self.hac_lag, "nfev": self.nfev,
                "starts": self.starts, "success": self.success, "message": self.message,
                "seconds": self.seconds}


def coherence_weights(coherence, smooth_bins: int = 9) -> np.ndarray:
    """1/sigma per bin from the coherence: sigma^2 = (1 - gamma^2) / gamma^2 (gamma^2 capped
    at 1 - 1e-6), smoothed by a running mean over `smooth_bins` bins (1: none), scaled to
    rms 1. The smoothing matters: a coherence estimated from a few averages scatters
    strongly where it is close to 1, and weights taken bin by bin from it would add that
    scatter to the fit (and make the intervals too narrow)."""
    g2 = np.clip(np.asarray(coherence, float), 1e-12, COH_CAP)
    var = (1.0 - g2) / g2
    n = int(smooth_bins)
    if n > 1 and var.size > n:
        pad = n // 2
        v = np.pad(var, pad, mode="edge")
        var = np.convolve(v, np.ones(n) / n, mode="valid")[:g2.size]
    w = 1.0 / np.sqrt(var)
    return w / np.sqrt(np.mean(w**2))


def window_inflation(f, s_real: float) -> Optional[float]:
    """Variance factor 1/mean(w^2) = 2 a T / (1 - exp(-2 a T)) of the exponential window
    w = exp(-a t), a = s_real, on records of length T = 1/df (df the bin spacing of f);
    None if the bins are not evenly spaced. The window shortens the record the noise is
    averaged over to T mean(w^2), so m windowed bins (correlated by the window) carry
    about the information of m mean(w^2) independent ones: the iid covariance is scaled
    by this factor. Slightly conservative (the window also weakens the signal a little).
    """
    if s_real <= 0:
        return 1.0
    f = np.asarray(f, float)
    if f.size < 2:
        return None
    d = np.diff(f)
    if not np.allclose(d, d[0], rtol=1e-6, atol=0):
        return None
    aT = s_real / d[0]
    return float(2 * aT / -np.expm1(-2 * aT))


def _hac_lag(f, s_real: float) -> int:
    """Bartlett lag of the HAC covariance: where the bin-to-bin correlation of the noise
    drops below 0.1. An exponential window exp(-a t) on records of length T = 1/df
    correlates bins k apart by rho_k = 1 / sqrt(1 + (pi k df / a)^2); without a window,
    the Newey-West rule floor(4 (n/100)^(2/9))."""
    n = f.size
    nw = max(1, int(4 * (n / 100.0) ** (2.0 / 9.0)))
    if s_real > 0 and n > 1:
        df = float(np.median(np.diff(f)))
        return int(min(max(nw, math.ceil(10 * s_real / (math.pi * df))), n // 3))
    return nw


def _hac_covariance(J, r, nf: int, lag: int, Binv):
    """Newey-West covariance of the least-squares estimate with residuals correlated
    along frequency: the score of bin i is g_i = J_re,i r_re,i + J_im,i r_im,i (the real
    and imaginary residuals of one bin belong together), Bartlett weights 1 - l/(lag+1)."""
    g = J[:nf] * r[:nf, None] + J[nf:] * r[nf:, None]
    S = g.T @ g
    for l in range(1, lag + 1):
        G = g[l:].T @ g[:-l]
        S = S + (1.0 - l / (lag + 1.0)) * (G + G.T)
    return Binv @ S @ Binv


def _guess(model: str, names, base: dict, f, H) -> dict:
    """Start values from the peak of |T| (the catalogue's mounts); the defaults otherwise.

    The peak gives a stiffness K0 = M w_p^2: every stiffness (a parameter in N/m) starts
    there, every damping (N.s/m) at K0 / w_p -- at a damping ratio of 0.2 instead for a
    mount whose k(s) is a polynomial (spring and damper side by side, no internal node:
    the parallel mount) -- and a sub-mount damper Cd at a fifth of C."""
    g = dict(base)
    if model not in _closed():
        return g
    m = mounts.get(model)
    body = m.body_parameters[0].name
    M = base[body]
    fp = f[int(np.argmax(np.abs(H)))]
    wp = 2 * np.pi * fp
    K0 = M * wp**2
    side_by_side = m.stiffness_transfer is not None and len(m.stiffness_transfer["denominator"]) == 1
    damping = (2 * 0.2 * math.sqrt(K0 * M)) if side_by_side else K0 / wp
    units = {p.name: p.unit for p in m.parameters}
    for n in names:
        if n == "Cd":
            g[n] = 0.2 * damping
        elif units.get(n) == "N/m":
            g[n] = K0
        elif units.get(n) == "N.s/m":
            g[n] = damping
    return g


def fit(measured: FRF, model: str = "typeII", fit: Optional[Sequence[str]] = None,
        fixed: Optional[Mapping[str, float]] = None,
        initial: Optional[Mapping[str, float]] = None, band: tuple = (10.0, 100.0),
        weighting: str = "coherence", s_real: Optional[float] = None,
        fmu: Optional[FMUModel] = None, multistart: Optional[bool] = None,
        n_descents: int = 3, covariance: str = "auto",
        hac_lag: Optional[int] = None, smooth_bins: int = 9) -> FitResult:
    """Least-squares fit of `fit` parameters of `model` to the measured FRF (see module doc)."""
    from scipy import optimize, stats   # lazily: 1 s of import `fit --help` does not need
    t0 = time.perf_counter()
    if model not in models():
        raise ValueError(f"unknown model {model!r}; expected one of {', '.join(models())}")
    if model in _closed() and mounts.get(model).no_closed_form:
        m = mounts.get(model)
        raise ValueError(f"{m.no_closed_form}: there is no exact T(s) to fit; fit the "
                         f"linearisation of its FMU instead (--mount fmu --fmu "
                         f"fmus/{m.quarter_car}.fmu --input s_base --output s_body "
                         "--reference '')")
    if model == "fmu" and fmu is None:
        raise ValueError("model 'fmu' needs fmu=FMUModel(path, input, output, reference)")
    allowed = parameters_of(model, fmu)
    names = tuple(fit) if fit else default_fit(model)
    if not names:
        raise ValueError("nothing to fit")
    for n in names:
        if n not in allowed:
            raise ValueError(f"parameter {n!r} is not one of the {model} model's "
                             f"({', '.join(allowed)})")
    if len(set(names)) != len(names):
        raise ValueError("a parameter is named twice in fit")
    if model != "fmu" and "M" in names:
        raise ValueError("M cannot be fitted: a transmissibility depends on the mount "
                         "parameters only through k(s)/M; fix M and fit the others")
    if model in _closed():
        body = [p.name for p in mounts.get(model).body_parameters if p.name in names]
        if body:
            raise ValueError(f"{body[0]} cannot be fitted: a transmissibility depends on "
                             "the mount parameters only through k(s)/M; fix it and fit "
                             "the others")
    if covariance not in COVARIANCES:
        raise ValueError(f"covariance must be one of {', '.join(COVARIANCES)}")
    if weighting not in ("coherence", "none"):
        raise ValueError("weighting must be 'coherence' or 'none'")
    base = _defaults(model, fmu)
    if model in _rig_models() and not (fixed and "M" in fixed):
        base["M"] = rig_mod.DEFAULTS["M"]
    limits = {n: parameters.Limit() for n in allowed}     # every parameter > 0
    for src, what in ((fixed or {}, "fixed"), (initial or {}, "initial")):
        bad = f"{what} parameter {{name}} must be finite and {{bound}}, got {{value!r}}"
        parameters.check(model, src, table=limits, defaults=False, messages={
            "name": f"{what} parameter {{name!r}} is not one of the {model} model's "
                    "({allowed})", "number": bad, "finite": bad, "range": bad})
    overlap = set(fixed or {}) & set(names)
    if overlap:
        raise ValueError(f"{', '.join(sorted(overlap))} both fixed and fitted")
    base.update(fixed or {})
    f_all = np.asarray(measured.frequency_hz, float)
    keep = (f_all >= band[0]) & (f_all <= band[1]) & (f_all > 0)
    f = f_all[keep]
    Hd = np.asarray(measured.response, complex)[keep]
    if np.any(Hd == 0):
        raise ValueError("the measured response is zero at some frequency in the band")
    m = 2 * f.size
    if m <= len(names):
        raise ValueError(f"{f.size} frequencies in {band[0]:g}-{band[1]:g} Hz are too few "
                         f"to fit {len(names)} parameters")
    coh = None if measured.coherence is None else np.asarray(measured.coherence, float)[keep]
    if weighting == "coherence" and coh is not None:
        w = coherence_weights(coh, smooth_bins)
    else:
        w = np.ones(f.size)
        if weighting == "coherence":
            weighting = "none (no coherence given)"
    sr = float(measured.s_real if s_real is None else s_real)
    held = {n: v for n, v in base.items() if n not in names}
    nfev = [0]

    def full(theta):
        p = dict(held)
        p.update({n: float(np.exp(t)) for n, t in zip(names, theta)})
        return p

    def resid(theta):
        nfev[0] += 1
        Hm = model_response(model, f, full(theta), sr, fmu)
        z = np.log(Hm / Hd)
        if not np.all(np.isfinite(z)):
            return np.full(m, 1e3)
        return np.concatenate([w * z.real, w * z.imag])

    start = _guess(model, names, base, f, Hd)
    start.update(initial or {})
    theta0 = np.log([start[n] for n in names])
    if multistart is None:
        multistart = model != "fmu"
    if multistart:
        factors = (0.2, 1.0, 5.0)
        grid = [theta0 + np.log(np.array(c)) for c in
                itertools.product(factors, repeat=len(names))] if len(names) <= 4 else \
               [theta0 + np.log(np.full(len(names), c)) for c in factors]
        # screen the grid by its cost, then descend from the plain start and the best few
        costs = [float(np.sum(resid(th) ** 2)) for th in grid]
        order = [int(i) for i in np.argsort(costs)]
        plain = int(np.argmin([np.sum(np.abs(th - theta0)) for th in grid]))
        chosen = [plain] + [i for i in order if i != plain][:n_descents - 1]
        screened = len(grid)
        grid = [grid[i] for i in chosen]
    else:
        grid = [theta0]
        screened = 1
    best = None
    for th0 in grid:
        try:
            sol = optimize.least_squares(resid, th0, method="trf", x_scale=1.0,
                                         xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=400)
        except (ValueError, np.linalg.LinAlgError):
            continue
        if best is None or sol.cost < best[0].cost - 1e-12 * max(1.0, best[0].cost):
            best = (sol, th0)
    if best is None:
        raise RuntimeError("the fit failed from every start")
    sol, th0 = best
    theta = sol.x
    r = resid(theta)
    # central-difference Jacobian in ln p at the solution
    J = np.empty((m, len(names)))
    for j in range(len(names)):
        hstep = 1e-5
        tp, tm = theta.copy(), theta.copy()
        tp[j] += hstep
        tm[j] -= hstep
        J[:, j] = (resid(tp) - resid(tm)) / (2 * hstep)
    dof = m - len(names)
    s2 = float(r @ r / dof)
    JTJ = J.T @ J
    try:
        Binv = np.linalg.inv(JTJ)
    except np.linalg.LinAlgError:
        Binv = np.linalg.pinv(JTJ)
    cov_kind, inflation, lag = covariance, 1.0, 0
    if cov_kind == "auto":
        cov_kind = "window" if sr > 0 else "iid"
    if cov_kind == "window":
        inflation = window_inflation(f, sr)
        if inflation is None:          # uneven bins: no record length to go by
            cov_kind, inflation = "iid", 1.0
    if cov_kind in ("iid", "window"):
        cov = inflation * s2 * Binv
    else:
        lag = _hac_lag(f, sr) if hac_lag is None else int(hac_lag)
        cov = _hac_covariance(J, r, f.size, lag, Binv) * (m / dof)
    sig = np.sqrt(np.clip(np.diag(cov), 0, None))
    corr = cov / np.outer(sig, sig) if np.all(sig > 0) else np.full_like(cov, np.nan)
    tq = float(stats.t.ppf(0.975, dof))
    values = {n: float(np.exp(t)) for n, t in zip(names, theta)}
    stderr = {n: values[n] * float(sg) for n, sg in zip(names, sig)}
    ci = {n: (float(np.exp(t - tq * sg)), float(np.exp(t + tq * sg)))
          for n, t, sg in zip(names, theta, sig)}
    Hf = model_response(model, f, full(theta), sr, fmu)
    Hi = model_response(model, f, full(theta0), sr, fmu)
    z = np.log(Hf / Hd)
    return FitResult(
        model=model, names=names, values=values, fixed=held,
        initial={n: float(np.exp(t)) for n, t in zip(names, theta0)}, stderr=stderr,
        ci95=ci, correlation=corr, s2=s2, dof=dof,
        rms_db=float(np.sqrt(np.mean((20 / np.log(10) * z.real) ** 2))),
        rms_phase_deg=float(np.degrees(np.sqrt(np.mean(z.imag**2)))),
        frequency_hz=f, measured=Hd, coherence=coh, fitted_response=Hf,
        initial_response=Hi, residuals=r, s_real=sr, band=tuple(band), weighting=weighting,
        covariance=cov_kind, inflation=float(inflation), hac_lag=int(lag), nfev=nfev[0],
        starts=screened, success=bool(sol.success), message=str(sol.message),
        seconds=time.perf_counter() - t0)


# ------------------------------------------------------------------ output

def write_fit_csv(result: FitResult, path) -> None:
    from . import measured as meas
    cols = {"frequency_hz": result.frequency_hz,
            "measured_magnitude": np.abs(result.measured),
            "measured_phase_deg": meas.unwrapped_phase_deg(result.measured),
            "fitted_magnitude": np.abs(result.fitted_response),
            "fitted_phase_deg": meas.unwrapped_phase_deg(result.fitted_response),
            "initial_magnitude": np.abs(result.initial_response),
            "initial_phase_deg": meas.unwrapped_phase_deg(result.initial_response)}
    if result.coherence is not None:
        cols["coherence"] = result.coherence
    from ..atomic import atomic_path
    with atomic_path(path) as tmp, open(tmp, "w") as fh:
        fh.write(f"# model: {result.model}\n# s_real: {result.s_real!r}\n")
        fh.write(",".join(cols) + "\n")
        for row in np.column_stack(list(cols.values())):
            fh.write(",".join(f"{x:.10g}" for x in row) + "\n")


def plot_fit(result: FitResult, path, title: Optional[str] = None) -> None:
    """Measured, fitted and initial transmissibility (magnitude and phase)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from . import measured as meas
    f = result.frequency_hz
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7.5, 6.5), sharex=True)
    for H, lab, kw in ((result.measured, "measured", dict(color="k", lw=1.6)),
                       (result.fitted_response, "fitted", dict(color="tab:red", lw=1.4)),
                       (result.initial_response, "initial", dict(color="tab:gray", lw=1.0, ls="--"))):
        a1.semilogy(f, np.abs(H), label=lab, **kw)
        a2.plot(f, meas.unwrapped_phase_deg(H), **kw)
    a1.set_ylabel("|T|")
    a1.grid(True, which="both", alpha=0.3)
    txt = ", ".join(f"{n} = {result.values[n]:.4g} [{result.ci95[n][0]:.4g}, "
                    f"{result.ci95[n][1]:.4g}]" for n in result.names)
    a1.set_title(title or f"fit of the {result.model} model: {txt}", fontsize=8)
    a1.legend(fontsize=8)
    a2.set_ylabel("phase [deg]")
    a2.set_xlabel("Frequency [Hz]")
    a2.grid(True, alpha=0.3)
    fig.tight_layout()
    from ..plots import save_figure
    try:
        save_figure(fig, path, dpi=130)
    finally:
        plt.close(fig)


# ------------------------------------------------------------------ command line

def _assignments(text_items, what) -> dict:
    out = {}
    for item in text_items or []:
        for part in item.split(","):
            part = part.strip()
            if not part:
                continue
            name, sep, value = part.partition("=")
            if not sep or not name.strip():
                raise ValueError(f"{what} {part!r}: expected NAME=VALUE")
            try:
                out[name.strip()] = float(value)
            except ValueError:
                raise ValueError(f"{what} {part!r}: {value.strip()!r} is not a number") from None
    return out


def register_cli(sub) -> None:
    """`python -m mountfmi fit` (called by mountfmi.cli)."""
    from ..cli import VERBS
    if "fit" in getattr(sub, "choices", {}):
        return
    p = sub.add_parser(
        "fit", help=VERBS["fit"].help,
        description="Least-squares fit (log-magnitude + phase residuals, coherence weights) "
                    "of a mount model to a measured transmissibility, with 95 % confidence "
                    "intervals. Models: the catalogue's mounts "
                    f"({mounts.help_list()}, each through the exact T(s) derived from its "
                    "equations), the rig modules (rig-<mount>) and fmu (any FMU, "
                    "linearised). Example: python -m mountfmi fit --measured results/rig-x/"
                    "rig-series.csv --mount typeII --set M=0.285")
    p.add_argument("--measured", required=True, metavar="FILE",
                   help="CSV (frequency, magnitude, phase[, coherence]) or UFF (.uff/.unv) file")
    try:
        choices = "|".join(models())
    except mounts.CatalogueError:
        choices = "MODEL"
    p.add_argument("--mount", default="typeII", metavar=choices,
                   help="model to fit: a mount of the catalogue "
                        f"({mounts.help_list()}), rig-<mount> (the rig modules: "
                        f"{mounts.help_list(role='rig')}) or fmu (default typeII). "
                        "Example: --mount typeI")
    p.add_argument("--fit", default=None, metavar="NAMES",
                   help="comma-separated parameters to fit (default: all but M; rig models "
                        "K,k_pad). Example: --fit K,C,Kd")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="fixed parameter, e.g. --set M=0.285")
    p.add_argument("--init", action="append", default=[], metavar="NAME=VALUE",
                   help="start value, e.g. --init K=7000,C=20")
    p.add_argument("--band", nargs=2, type=float, default=[10.0, 100.0], metavar=("FMIN", "FMAX"),
                   help="frequency band in Hz (default 10 100)")
    p.add_argument("--weighting", default="coherence", metavar="coherence|none",
                   help="per-bin weights from the coherence (default) or none")
    p.add_argument("--covariance", default="auto", metavar="|".join(COVARIANCES),
                   help="how the intervals are computed (default auto: the exponential-"
                        "window correction when s_real > 0, else iid)")
    p.add_argument("--s-real", type=float, default=None, metavar="A",
                   help="exponential-window shift 1/decay in 1/s (default: from the file, else 0)")
    p.add_argument("--fmu", default=None, metavar="PATH", help="FMU for --mount fmu")
    p.add_argument("--input", default="f_hammer", help="FMU input (--mount fmu)")
    p.add_argument("--output", default="a_plate", help="FMU output (--mount fmu)")
    p.add_argument("--reference", default="a_base",
                   help="FMU reference output, T = output/reference ('' for none)")
    p.add_argument("--index", type=int, default=None, help="UFF dataset index")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output folder (default results/fit-YYYYmmdd-HHMMSS)")
    p.add_argument("--no-plot", action="store_true", help="skip the PNG")
    p.set_defaults(func=_cmd_fit)


def _input_warnings(path) -> int:
    """How many rows of a CSV written by `run` (or a sweep table) carry a warning code
    (the experiment's own judgement of its result); 0 for any other file."""
    if Path(path).suffix.lower() != ".csv":
        return 0
    import csv
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            rows = csv.DictReader(ln for ln in fh if not ln.lstrip().startswith("#"))
            return sum(1 for r in rows if (r.get("warning") or "").strip())
    except (OSError, UnicodeDecodeError, csv.Error):
        return 0


def _cmd_fit(args) -> int:
    from ..cli import UsageError
    from . import measured as meas
    try:
        if args.mount not in models():
            raise ValueError(f"--mount {args.mount!r}: expected one of {', '.join(models())}")
        fmu_model = None
        if args.mount == "fmu":
            if not args.fmu:
                raise ValueError("--mount fmu needs --fmu PATH")
            if not Path(args.fmu).is_file():
                raise ValueError(f"--fmu {args.fmu}: no such file")
            fmu_model = FMUModel(args.fmu, args.input, args.output, args.reference or None)
        elif args.fmu:
            raise ValueError("--fmu is only used with --mount fmu")
        names = [n.strip() for n in args.fit.split(",") if n.strip()] if args.fit else None
        fixed = _assignments(args.set, "--set")
        init = _assignments(args.init, "--init")
        if args.band[1] <= args.band[0] or args.band[0] < 0:
            raise ValueError("--band needs 0 <= FMIN < FMAX")
        if args.weighting not in ("coherence", "none"):
            raise ValueError("--weighting must be coherence or none")
        path = Path(args.measured)
        if not path.is_file():
            raise ValueError(f"--measured {path}: no such file")
        kw = {"index": args.index} if args.index is not None else {}
        frf = meas.read(path, **kw)
        if args.covariance not in COVARIANCES:
            raise ValueError(f"--covariance must be one of {', '.join(COVARIANCES)}")
        from ..cli import check_out_dir
        out = check_out_dir(args.out if args.out else
                            Path("results") / f"fit-{time.strftime('%Y%m%d-%H%M%S')}", "fit")
        res = fit(frf, args.mount, names, fixed, init, tuple(args.band), args.weighting,
                  args.s_real, fmu_model, covariance=args.covariance)
    except (ValueError, meas.MissingDependency, TypeError) as exc:
        raise UsageError(f"fit: {exc}") from None
    flagged = _input_warnings(path)
    if flagged:
        print(f"warning: --measured {path.name}: {flagged} of {frf.frequency_hz.size} points "
              "carry a warning code of the experiment that made them (its warning column); "
              "the fit inherits their error", file=sys.stderr)
    out.mkdir(parents=True, exist_ok=True)
    print(res.table())
    from ..atomic import atomic_path
    with atomic_path(out / "fit.json") as tmp, open(tmp, "w") as fh:
        json.dump({"measured": str(path), "measured_flagged_points": flagged,
                   **res.to_dict()}, fh, indent=2)
    write_fit_csv(res, out / "fit.csv")
    if not args.no_plot:
        plot_fit(res, out / "fit.png")
    print(f"written to {out}")
    return 0
