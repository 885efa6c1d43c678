"""The methods: each turns an engine and the requested frequencies into T.

    linearize     exact T from the FMUs' directional derivatives (no time simulation)
    stepped-sine  one sine per frequency (faded in), settling judged from
                  the data (estimate.steady_state_reached on the output less its
                  one-period moving average, so the slow start-up transient of the
                  mount's own modes does not hide a settled high-frequency response),
                  input and output fitted over the last whole periods by least squares
                  with a cubic trend (the slow transient cannot leak into the sine)
    multisine     Schroeder-phase periodic multisines, one per frequency band (each band
                  its own period and communication step), transient discarded by
                  period-to-period convergence, T by estimate.multisine_frf
    chirp         faded log chirp per band, Welch H1 (and H2) with coherence
    impulse       hammer-like sin^4 base displacement pulse, zero-padded FFT ratio
    random        band-limited random (or ISO 8608 road) base, Welch H1 + coherence

Each time-domain method is method(engine, freqs, options, info) -> (frequencies, T,
coherence or None) and records how it got there in `info`; linearize needs no engine.

Where the frequencies of a result come from: linearize and stepped-sine give T at the
requested frequencies exactly. A periodic multisine only excites harmonics of its
period, so each requested frequency is replaced by the nearest free harmonic of its
band's period (no interpolation: `frequency_hz` of the result are the excited lines;
info["requested_hz"] keeps the request, info["max_frequency_offset"] says how far the
lines moved: at most max_offset, 0.5 % by default, 1 % through the master; pass
``at="requested"`` to excite the two harmonics bracketing each requested frequency and
interpolate between them instead, 1/period apart). chirp, impulse and random estimate
on an FFT grid and interpolate (complex, linear) to the requested frequencies; info says
so.

How each method judges its own result (VALIDITY; `judge` turns the measures into the
per-frequency `validity` -- an estimate of |T / T_true - 1| from the data alone -- and a
warning where it exceeds the method's stated TOLERANCE): stepped-sine compares the fits
over the two halves of its fit window (settling) and the standard error of the fit from
its residual; multisine the last two periods (periodicity) and the level of
the non-excited bins beside each line (a transient or leakage shows there, a periodic
steady state does not); chirp H1 against H2 and burst against burst (a response that has
not died out in the quiet tail carries into the next burst), and refuses to run
(Unsuitable) when the response at the end of the tail is still a sizeable part of its
peak (a decay time longer than the tail: the method cannot work for that mount); impulse
the change of T when the record is cut to 3/4, extrapolated by the decay ratio of the
last two quarters to the part the record misses; random the Welch resolution bias by
Richardson (H1 again at half the segment length: the bias grows as df^2, so the
difference is 3 times the bias at df) and the random error sqrt((1-g^2)/(2 n_d g^2)) of
the coherence g^2 over n_d segments; record (a user's base-motion record) the same two
and half the change of T between the record's two halves (a start-up transient or a
record that is not stationary shows there), and on a periodic record (estimated at its
harmonics) the halves, the coherence over its periods, the spline between the harmonics
(Richardson) and no-excitation where a harmonic beside the frequency has no base motion,
on the Welch path off-bin where the input a bin sees is centred off the bin (a line
spectrum that is not periodic: its leakage, `_off_bin`); linearize the rounding bound
of its linear solves (eps cond(sI - A) times the cancellation; the directional
derivatives are exact).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .. import estimate as est
from .. import excitation as ex
from .. import mounts

#: Stated tolerance of each method: the largest |T / T_true - 1| a result carries without
#: a warning (default options; measured on the article's curves: stepped sine and
#: multisine 2.4e-5, chirp 1.2e-3, impulse 5e-6, linearize 1e-14 on the direct engine;
#: random 1.3e-2 at the resonance of the parallel mount at C = 400: warned).
#: The master's coupling error is ~1e-3: `tolerance_of` raises the floor to 1e-2 there.
TOLERANCE = {"linearize": 1e-6, "stepped-sine": 1e-3, "multisine": 1e-3, "chirp": 1e-2,
             "impulse": 1e-2, "random": 1e-2, "record": 1e-2}

#: What each measure of `judge` is (its code in the CSV's warning column).
VALIDITY = {
    "settling": "change of T between the fits over the two halves of the fit window",
    "fit": "standard error of the least-squares sine fits from their residual",
    "not-settled": "the settling check did not pass within max_time (measure: the "
                   "settling change)",
    "periodicity": "change of T between the last two periods",
    "leakage": "non-excited bins beside the line relative to the line (transient, leakage)",
    "h1h2": "disagreement of the H1 and H2 estimates, |H2 / H1 - 1|",
    "bursts": "change of T between the last two bursts (response carried over)",
    "truncation": "change of T when the record is cut to 3/4, extrapolated to the "
                  "response the record misses",
    "resolution": "Welch resolution bias, (H1(df) - H1(2 df)) / 3 (Richardson)",
    "random": "random error from the coherence, sqrt((1 - g^2) / (2 n_d g^2))",
    "halves": "half the change of T between the record's two halves (a start-up "
              "transient, a record that is not stationary)",
    "conditioning": "rounding bound of the linear solve: eps cond(sI - A) times the "
                    "cancellation in C x + D u",
    "interpolation": "linear interpolation from the FFT grid (multisine at='requested': "
                     "between the lines) against a cubic spline",
    "spline": "cubic spline between the harmonics of a periodic record against the "
              "splines through every other harmonic, / 8 (Richardson, with a margin: "
              "SPLINE_RICHARDSON)",
    "no-excitation": "a periodic record has no base motion at this frequency: one of the "
                     "two harmonics of its period beside it carries none",
    "off-bin": "the base motion's power at the Welch bin is centred off the bin (a line "
               "spectrum: its leakage, not the bin's own excitation): the centroid's "
               "offset times |dT/df| / |T|, unbounded beyond OFF_BIN_MAX bins",
    "non-finite": "T is not a finite number",
}


class Unsuitable(ValueError):
    """The method cannot measure this mount (e.g. a chirp whose tail is shorter than the
    response's decay time): use another method. A ValueError: a choice to change, exit 2."""


#: A warning is raised where the validity exceeds tolerance / MARGIN: the measures track
#: the true error to within about this factor (measured: tests/test_validity_property.py).
MARGIN = 2.0


def tolerance_of(method, engine="direct"):
    """The stated tolerance of `method` on `engine` (TOLERANCE, 1e-2 floor on the master)."""
    tol = TOLERANCE[method]
    return tol if engine == "direct" else max(tol, 1e-2)


def _rel(a, b):
    """|a - b| / |b|, elementwise, inf where b is 0 and a is not."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        a, b = np.asarray(a, complex), np.asarray(b, complex)
        d = np.abs(a - b)
        return np.where(d == 0, 0.0, d / np.abs(b))


def judge(method, f, H, parts, tol, info):
    """(validity, warning codes) of a result from its measures `parts` {code: array per
    frequency, NaN where not known}: validity is the largest measure (NaN where none is
    known, inf where T is not finite); a frequency whose validity exceeds tol / MARGIN gets the
    code of its largest measure, and info["warnings"] one sentence naming the largest
    validity, where and the measure. info["validity"] records the measures and tol."""
    H = np.asarray(H, complex)
    parts = dict(parts)
    parts["non-finite"] = np.where(np.isfinite(H), np.nan, np.inf)
    names = list(parts)
    P = np.vstack([np.broadcast_to(np.asarray(parts[n], float), H.shape) for n in names])
    P = np.where(np.isnan(P), -np.inf, P)
    best = np.argmax(P, axis=0)
    val = P[best, np.arange(H.size)]
    val = np.where(val == -np.inf, np.nan, val)
    codes = [names[b] if v > tol / MARGIN else "" for b, v in zip(best, val)]
    flagged = [i for i, c in enumerate(codes) if c]
    info["validity"] = {"tolerance": tol, "measures": {n: VALIDITY[n] for n in names},
                        "max": float(np.nanmax(val)) if np.any(np.isfinite(val) | np.isinf(val))
                        else None,
                        "largest": {n: (float(np.max(P[j])) if np.max(P[j]) > -np.inf
                                        else None) for j, n in enumerate(names)},
                        "flagged": len(flagged)}
    if flagged:
        i = max(flagged, key=lambda k: val[k])
        size = f"{val[i]:.2g}" if np.isfinite(val[i]) else "unbounded"
        info.setdefault("warnings", []).append(
            f"{method}: estimated error {size} (tolerance {tol:g}) at "
            f"{len(flagged)} of {H.size} frequencies (largest at {f[i]:g} Hz, "
            f"{codes[i]}: {VALIDITY[codes[i]]})")
    return val, codes


def _bands(freqs, ratio):
    """Split ascending frequencies into bands [f_lo, f_hi] with f_hi / f_lo <= ratio."""
    out, cur = [], [0]
    for i in range(1, freqs.size):
        if freqs[i] > freqs[cur[0]] * ratio * (1 + 1e-12):
            out.append(np.array(cur))
            cur = [i]
        else:
            cur.append(i)
    out.append(np.array(cur))
    return out


def _min_gap(f):
    return float(np.min(np.diff(f))) if f.size > 1 else float(f[0])


def _harmonics(f, period):
    """Nearest distinct harmonics k of 1/period to ascending f (bumped up if taken)."""
    ks = []
    for fi in f:
        k = max(1, int(round(fi * period)))
        if ks and k <= ks[-1]:
            k = ks[-1] + 1
        ks.append(k)
    return np.array(ks)


def _interp_complex(f_from, H, f_to):
    """Linear interpolation of complex H (real and imaginary parts) in frequency."""
    return np.interp(f_to, f_from, H.real) + 1j * np.interp(f_to, f_from, H.imag)


def _interp_error(f_from, H, f_to):
    """Error of `_interp_complex` at f_to relative to |H|: its difference from a cubic
    spline through the same bins (the linear error, h^2 |H''| / 8, dominates it)."""
    from scipy.interpolate import CubicSpline
    f_from, H = np.asarray(f_from, float), np.asarray(H, complex)
    f_to = np.asarray(f_to, float)
    i0 = max(int(np.searchsorted(f_from, f_to.min())) - 3, 0)
    i1 = min(int(np.searchsorted(f_from, f_to.max())) + 3, f_from.size)
    ok = np.isfinite(H[i0:i1])
    if ok.sum() < 4:
        return np.full(f_to.shape, np.nan)
    spl = CubicSpline(f_from[i0:i1][ok], H[i0:i1][ok])
    return _rel(_interp_complex(f_from, H, f_to), spl(f_to))


def _detrended_phasor(t, y, f, degree):
    """Complex amplitude of the f component by least squares with a polynomial trend
    of `degree` (a slow start-up transient of the mount's own modes is a smooth trend
    over a few excitation periods; fitted with the sine it cannot leak into it)."""
    x = (t - t.mean()) / max(np.ptp(t), 1e-300) * 2.0
    w = 2 * np.pi * f
    cols = [np.cos(w * t), -np.sin(w * t)] + [x ** d for d in range(degree + 1)]
    A = np.column_stack(cols)
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    return complex(coef[0], coef[1]), float(np.sqrt(np.mean((y - A @ coef) ** 2)))


def _sine_ratio(t, u, y, f, degree):
    """(T, standard error of T relative to |T|) from the detrended fits of u and y: a
    phasor fitted to N samples with residual rms r has a standard error r sqrt(2 / N)."""
    py, ry = _detrended_phasor(t, y, f, degree)
    pu, ru = _detrended_phasor(t, u, f, degree)
    k = math.sqrt(2.0 / t.size)
    with np.errstate(divide="ignore", invalid="ignore"):
        se = k * (ry / abs(py) + ru / abs(pu)) if py != 0 and pu != 0 else np.inf
    return (py / pu if pu != 0 else complex(np.nan, np.nan)), se


def _method_stepped_sine(eng, freqs, o, info):
    out = np.empty(freqs.size, complex)
    settle, change, fit_se = [], np.full(freqs.size, np.nan), np.empty(freqs.size)
    for i, f in enumerate(freqs):
        h_cap = o["h_max"] if eng.engine != "master" else 1.0 / _fs(eng, o, f)
        n_pp = max(int(o["spp"]), int(math.ceil(1.0 / (f * h_cap))))
        h = 1.0 / (f * n_pp)
        sine = ex.Sine(o["amplitude"], f)
        t_fade = min(o["fade_periods"] / f, o["fade_max"])
        sig = ex.Faded(sine, t_fade)
        sess = eng.start(sig, h)
        nchk = (o["check_periods"] + 1) * n_pp
        first = int(math.ceil(t_fade / h)) + max(nchk + n_pp, o["fit_periods"] * n_pp)
        if eng.engine == "master" and o["settle_guess"]:   # optional longer first piece
            first = max(first, int(min(o["settle_guess"], 40.0 / f) / h))
        sess.advance(first)
        settled = False
        while True:
            t, u, y = sess.arrays(last=nchk + n_pp)
            # the sine minus the slow start-up transient of the mount's own modes: a
            # boxcar over exactly one period removes the sine and keeps the trend
            trend = np.convolve(y, np.ones(n_pp) / n_pp, mode="valid")
            yc = y[n_pp // 2:n_pp // 2 + trend.size] - trend
            tc = t[n_pp // 2:n_pp // 2 + trend.size]
            if est.steady_state_reached(tc, yc, f, rtol=o["settle_tol"],
                                        n_periods=o["check_periods"]):
                settled = True
                break
            if t[-1] >= o["max_time"]:
                break
            sess.advance(max(4 * n_pp, int(math.ceil(1.0 / h))))
        nfit = o["fit_periods"] * n_pp
        t, u, y = sess.arrays(last=nfit + 1)
        out[i], fit_se[i] = _sine_ratio(t, u, y, f, o["trend_degree"])
        if o["fit_periods"] >= 2:   # how much T still moves: the two halves of the window
            k = (o["fit_periods"] // 2) * n_pp   # (the window before may hold the fade-in)
            a = _sine_ratio(t[:k + 1], u[:k + 1], y[:k + 1], f, o["trend_degree"])[0]
            b = _sine_ratio(t[-k - 1:], u[-k - 1:], y[-k - 1:], f, o["trend_degree"])[0]
            change[i] = _rel(a, b)
        settle.append((float(f), float(t[-1]), settled))
    unsettled = [f for f, _, ok in settle if not ok]
    info["run_length_s"] = [s for _, s, _ in settle]
    info["longest_run_s"] = max(s for _, s, _ in settle)
    info["fade_in"] = "C^3 smoothstep over min(fade_periods periods, fade_max s)"
    info["fit"] = (f"least squares over the last {o['fit_periods']} periods: sine + "
                   f"polynomial trend of degree {o['trend_degree']}, input and output")
    if unsettled:
        info.setdefault("warnings", []).append(
            f"not settled within max_time={o['max_time']} s at {len(unsettled)} "
            f"frequencies (first {unsettled[0]:g} Hz)")
    # where the check did not pass, the settling change still estimates the error; it is
    # coded not-settled (first: a tie goes to it)
    ok = np.array([ok for _, _, ok in settle])
    info["validity_parts"] = {"not-settled": np.where(ok, np.nan, change),
                              "settling": change, "fit": fit_se}
    return freqs, out, None


def _multisine_design(freqs, o, fs_of):
    bands = []
    for idx in _bands(freqs, o["band_ratio"]):
        f = freqs[idx]
        f_lo, f_hi = float(f[0]), float(f[-1])
        period = max(0.5 / (o["max_offset"] * f_lo), 1.5 / _min_gap(f) if f.size > 1 else 0,
                     4.0 / f_lo)
        n_pp = int(math.ceil(period * fs_of(f_hi)))
        n_pp = max(n_pp, 2 * int(math.ceil(f_hi * period)) + 4)
        h = period / n_pp
        if o["at"] == "requested":   # the two harmonics bracketing each frequency
            ks = np.unique(np.concatenate([np.floor(f * period), np.ceil(f * period) +
                                           (np.floor(f * period) == np.ceil(f * period))]))
            ks = ks[ks >= 1].astype(int)
            n_pp = max(n_pp, 2 * int(ks.max()) + 4)
            h = period / n_pp
        else:
            ks = _harmonics(f, period)
        bands.append({"idx": idx, "period": period, "n_pp": n_pp, "h": h, "harmonics": ks,
                      "f_lo": f_lo, "f_hi": f_hi})
    return bands


def _method_multisine(eng, freqs, o, info):
    bands = _multisine_design(freqs, o, lambda f_top: _fs(eng, o, f_top))
    f_out = np.empty(freqs.size)
    H_out = np.empty(freqs.size, complex)
    per, side, interp = np.empty(freqs.size), np.empty(freqs.size), np.full(freqs.size, np.nan)
    binfo = []
    for b in bands:
        P, n_pp, h, ks = b["period"], b["n_pp"], b["h"], b["harmonics"]
        amp = o["amplitude"] / math.sqrt(len(ks))
        ms = ex.Multisine(P, tuple(int(k) for k in ks), amp)
        t_fade = min(P, max(3.0 / b["f_lo"], 2.0))
        n_fade = int(math.ceil(t_fade / h))
        sess = eng.start(ex.Faded(ex.Tabulated(ms, h / 3.0), t_fade), h)
        sess.advance(n_fade + 2 * n_pp)
        n_periods, converged, change = 2, False, np.inf
        while True:
            t, u, y = sess.arrays(last=2 * n_pp)
            Y = np.fft.rfft(y.reshape(2, n_pp), axis=1)[:, ks]
            U = np.fft.rfft(u.reshape(2, n_pp), axis=1)[:, ks]
            Hp = Y / U
            change = float(np.max(np.abs(Hp[1] - Hp[0]) / np.abs(Hp[1])))
            if change <= o["conv_tol"]:
                converged = True
                break
            if n_periods >= o["max_periods"]:
                break
            sess.advance(n_pp)
            n_periods += 1
        t, u, y = sess.arrays(last=2 * n_pp)
        frf = est.multisine_frf(t, u, y, P, ks, transient_periods=0)
        line_val = _side_bins(y[-n_pp:], ks)
        if o["at"] == "requested":
            fr = freqs[b["idx"]]
            mag = np.interp(fr, frf.frequency_hz, np.log(np.abs(frf.response)))
            ph = np.interp(fr, frf.frequency_hz, np.unwrap(np.angle(frf.response)))
            f_out[b["idx"]] = fr
            H_out[b["idx"]] = np.exp(mag + 1j * ph)
            per[b["idx"]] = np.interp(fr, frf.frequency_hz, _rel(Hp[0], Hp[1]))
            side[b["idx"]] = np.interp(fr, frf.frequency_hz, line_val)
            if ks.size >= 4:   # the interpolation against a cubic spline through the lines
                from scipy.interpolate import CubicSpline
                lm = np.log(np.abs(frf.response)) + 1j * np.unwrap(np.angle(frf.response))
                interp[b["idx"]] = _rel(H_out[b["idx"]],
                                        np.exp(CubicSpline(frf.frequency_hz, lm)(fr)))
        else:
            f_out[b["idx"]] = frf.frequency_hz
            H_out[b["idx"]] = frf.response
            per[b["idx"]] = _rel(Hp[0], Hp[1])
            side[b["idx"]] = line_val
        binfo.append({"f_lo": b["f_lo"], "f_hi": b["f_hi"], "period_s": P, "step_s": h,
                      "lines": int(len(ks)), "fade_s": t_fade, "periods": n_periods,
                      "converged": converged, "last_change": change})
    info["bands"] = binfo
    info["requested_hz"] = freqs.tolist()
    info["max_frequency_offset"] = float(np.max(np.abs(f_out / freqs - 1.0)))
    info["validity_parts"] = {"periodicity": per, "leakage": side, "interpolation": interp}
    if o["at"] != "requested" and info["max_frequency_offset"] > 0:
        info.setdefault("notes", []).append(
            "multisine: frequencies moved to the nearest harmonic of each band's period, "
            f"largest offset {100 * info['max_frequency_offset']:.3g} % (frequency_hz "
            "holds the excited lines; at='requested' keeps the requested frequencies)")
    if not all(b["converged"] for b in binfo):
        info.setdefault("warnings", []).append(
            "multisine: period-to-period change above conv_tol in some band "
            f"(largest {max(b['last_change'] for b in binfo):.2e})")
    if o["at"] == "requested":
        info["interpolated"] = ("each requested frequency from the two excited harmonics "
                                "bracketing it (1/period apart), linear in log|T| and phase")
        return freqs, H_out, None
    info["frequencies"] = "excited multisine lines (nearest harmonic to each requested frequency)"
    return f_out, H_out, None


def _side_bins(y, ks):
    """|Y| of the nearest non-excited bins on either side of each line (within 3 bins)
    relative to |Y| at the line, from one period of the output y: a periodic steady state
    leaves them empty, a transient or leakage spreads over them as over the line."""
    Y = np.abs(np.fft.rfft(y))
    excited = np.zeros(Y.size, bool)
    excited[ks] = True
    out = np.full(len(ks), np.nan)
    for j, k in enumerate(ks):
        near = [k + d for d in (-3, -2, -1, 1, 2, 3)
                if 1 <= k + d < Y.size and not excited[k + d]]
        if near and Y[k] > 0:
            out[j] = float(np.max(Y[near]) / Y[k])
        elif near:
            out[j] = np.inf
    return out


def _fs(eng, o, f_top):
    """Sample rate of a run whose highest frequency is f_top. The master's coupling
    error also grows with h at the mount's own modes (~1 Hz): h <= h_max, relaxed to
    h_max * (1 Hz / f_top) for runs that stay below 1 Hz."""
    fs = o["spp"] * f_top
    if eng.engine == "master":
        fs = max(fs, 1.0 / min(max(o["h_max"], o["h_max"] / f_top), o["h_limit"]))
    return fs


def _welch_bands(freqs, o, resolution):
    """Bands of `decade_bands` ratio with a Welch resolution df fine enough to
    interpolate: df <= gap / resolution."""
    bands = []
    for idx in _bands(freqs, o["decade_bands"]):
        f = freqs[idx]
        f_lo, f_hi = float(f[0]), float(f[-1])
        gap = min(_min_gap(f), f_lo * 0.1) if f.size > 1 else f_lo * 0.1
        df = gap / resolution
        bands.append({"idx": idx, "f_lo": f_lo, "f_hi": f_hi, "df": df})
    return bands


def _method_chirp(eng, freqs, o, info):
    H_out = np.empty(freqs.size, complex)
    coh_out = np.empty(freqs.size)
    H2_out = np.empty(freqs.size, complex)
    bursts, interp = np.full(freqs.size, np.nan), np.empty(freqs.size)
    binfo = []
    for b in _welch_bands(freqs, o, 4.0):
        f0, f1 = b["f_lo"] / 1.5, b["f_hi"] * 1.5
        fs_needed = _fs(eng, o, f1)
        burst = max(1.0 / b["df"], 20.0)
        n_seg = int(math.ceil(burst * fs_needed))
        h = burst / n_seg
        tail = max(0.3 * burst, min(15.0, 0.5 * burst))
        sweep = burst - tail
        fade = 0.05 * sweep
        chirp = ex.LogChirp(f0, f1, sweep - 2 * fade, o["amplitude"])
        shifted = ex.Shifted(chirp, fade)
        one = ex.Faded(shifted, fade, t_on=0.0, t_off=sweep - fade, fade_out=fade)
        sig = ex.Repeated(one, burst)
        if eng.engine == "master":   # LogChirp has derivatives up to order 3 only
            eng.options.setdefault("signal_order", 2)
        sess = eng.start(sig, h)
        nb = int(o["bursts"])
        sess.advance(nb * n_seg)
        t, u, y = sess.arrays(last=nb * n_seg)
        with np.errstate(invalid="ignore", divide="ignore"):   # empty bins off the band
            H1, H2 = est.h1_h2(u, y, 1.0 / h, nperseg=n_seg, noverlap=0, window="boxcar",
                               detrend=False)
        fsel = b["idx"]
        H_out[fsel] = _interp_complex(H1.frequency_hz, H1.response, freqs[fsel])
        interp[fsel] = _interp_error(H1.frequency_hz, H1.response, freqs[fsel])
        H2_out[fsel] = _interp_complex(H2.frequency_hz, H2.response, freqs[fsel])
        coh_out[fsel] = np.interp(freqs[fsel], H1.frequency_hz, H1.coherence)
        # the response left at the end of the quiet tail, relative to its peak: what
        # carries into the next burst (a decay time longer than the tail)
        yb = y[-n_seg:]
        n_end = max(1, int(round(0.05 * n_seg)))
        left = float(np.max(np.abs(yb[-n_end:])) / max(np.max(np.abs(yb)), 1e-300))
        if nb >= 2:   # burst against burst on the FFT grid of one burst
            Ub = np.fft.rfft(u[-2 * n_seg:].reshape(2, n_seg), axis=1)
            Yb = np.fft.rfft(y[-2 * n_seg:].reshape(2, n_seg), axis=1)
            fb = np.fft.rfftfreq(n_seg, h)
            with np.errstate(divide="ignore", invalid="ignore"):
                Hb = Yb / Ub
            ok = np.all(np.isfinite(Hb), axis=0)
            bursts[fsel] = np.abs(_interp_complex(fb[ok], Hb[1, ok] - Hb[0, ok], freqs[fsel])
                                  ) / np.abs(H_out[fsel])
        binfo.append({"f_lo": b["f_lo"], "f_hi": b["f_hi"], "sweep_hz": [f0, f1],
                      "burst_s": burst, "sweep_s": sweep, "step_s": h, "bursts": nb,
                      "tail_s": tail, "left_at_tail_end": left})
        if left > o["chirp_left_max"]:
            raise Unsuitable(
                f"chirp cannot measure this mount: the response is still {100 * left:.3g} % "
                f"of its peak at the end of the {tail:.3g} s quiet tail of the "
                f"{f0:.3g}-{f1:.3g} Hz burst (its decay time is longer than the tail); use "
                "stepped-sine or multisine")
    info["bands"] = binfo
    info["estimator"] = ("H1 = Puy/Puu over burst-long segments (one faded log sweep and "
                         "a quiet tail each, boxcar), linearly interpolated to the "
                         "requested frequencies")
    info["h2_h1_max_deviation"] = float(np.max(np.abs(H2_out / H_out - 1.0)))
    info["validity_parts"] = {"h1h2": _rel(H2_out, H_out), "bursts": bursts,
                              "interpolation": interp}
    return freqs, H_out, coh_out


def _pulse_contact_time(f_max):
    # the sin^4 pulse is 10 dB down at c / contact_time; put that at 1.5 f_max
    c = ex.Pulse(1.0, 1.0).band_hz[1]
    return c / (1.5 * f_max)


def _method_impulse(eng, freqs, o, info):
    f_max = float(freqs[-1])
    tau = _pulse_contact_time(f_max)
    h = min(1.0 / _fs(eng, o, f_max), tau / 20.0)
    start = 0.1
    pulse = ex.Pulse(o["amplitude"], tau, start=start, kind="displacement")
    n = int(math.ceil(o["record"] / h))
    sess = eng.start(pulse, h)
    sess.advance(n)
    t, u, y = sess.arrays()
    gap = min(_min_gap(freqs), 0.1 * float(freqs[0])) if freqs.size > 1 else 0.1 * freqs[0]
    n_pad = max(t.size, int(2 ** math.ceil(math.log2(8.0 / (gap * h)))))
    tp = np.arange(n_pad) * h
    up = np.zeros(n_pad); up[:t.size] = u
    yp = np.zeros(n_pad); yp[:t.size] = y
    frf = est.impulse_frf(tp, up, yp, window=o["window"], fmax=1.2 * f_max)
    H = _interp_complex(frf.frequency_hz, frf.response, freqs)
    # truncation: T again from the record cut to 3/4; the response the record misses is
    # that change times r / (1 - r), r the decay ratio of the last two quarters
    q = t.size // 4
    yc = yp.copy(); yc[3 * q:t.size] = 0.0
    cut = est.impulse_frf(tp, up, yc, window=o["window"], fmax=1.2 * f_max)
    Hc = _interp_complex(cut.frequency_hz, cut.response, freqs)
    r = float(np.sqrt(np.mean(y[3 * q:] ** 2)) / max(np.sqrt(np.mean(y[2 * q:3 * q] ** 2)),
                                                      1e-300))
    change = _rel(Hc, H)
    with np.errstate(invalid="ignore"):   # 0 x inf: no change, no truncation error
        trunc = np.where(change == 0, 0.0, change * (r / (1.0 - r) if r < 1.0 else np.inf))
    tail = float(np.max(np.abs(y[-max(1, int(1.0 / h)):])) / max(np.max(np.abs(y)), 1e-300))
    info.update({"contact_time_s": tau, "step_s": h, "record_s": float(t[-1]),
                 "zero_padded_to": n_pad, "window": o["window"], "s_real": frf.s_real,
                 "tail_level": tail,
                 "estimator": "Y/U of the zero-padded record (impulse_frf), bins "
                              f"{1 / (n_pad * h):.3g} Hz apart, linearly interpolated"})
    info["decay_ratio_last_quarters"] = r
    info["validity_parts"] = {"truncation": trunc, "interpolation": _interp_error(
        frf.frequency_hz, frf.response, freqs)}
    if tail > 1e-6:
        info.setdefault("warnings", []).append(
            f"impulse: response not decayed by the end of the record (last second at "
            f"{tail:.1e} of the peak); lengthen record")
    return freqs, H, None


def _method_random(eng, freqs, o, info):
    H_out = np.empty(freqs.size, complex)
    coh_out = np.empty(freqs.size)
    res_bias, rand_err, interp = (np.empty(freqs.size) for _ in range(3))
    binfo = []
    for b in _welch_bands(freqs, o, 4.0):
        fmin, fmax = b["f_lo"] / 1.2, b["f_hi"] * 1.2
        period = 1.0 / b["df"]
        n_seg = int(math.ceil(period * _fs(eng, o, fmax)))
        h = period / n_seg
        if o["signal"] == "iso8608":
            speed = 20.0
            sig = ex.ISO8608Road(o["road_class"], speed, n_min=fmin / speed,
                                 n_max=fmax / speed, dn=b["df"] / speed, seed=o["seed"])
        elif o["signal"] == "blr":
            sig = ex.BandLimitedRandom(o["amplitude"], fmin, fmax, df=b["df"], seed=o["seed"])
        else:
            raise ValueError("option signal must be 'blr' or 'iso8608'")
        t_fade = min(period, max(3.0 / fmin, 2.0))
        n_fade = int(math.ceil(t_fade / h))
        segs = int(o["segments"])
        sess = eng.start(ex.Faded(ex.Tabulated(sig, h / 3.0), t_fade), h)
        sess.advance(n_fade + n_seg * (segs + 1) // 2 + n_seg // 2)
        n_rec = n_seg * (segs + 1) // 2
        t, u, y = sess.arrays(last=n_rec)
        with np.errstate(invalid="ignore", divide="ignore"):   # empty bins off the band
            H1, _ = est.h1_h2(u, y, 1.0 / h, nperseg=n_seg, noverlap=n_seg // 2,
                              window="hann")
            Hh, _ = est.h1_h2(u, y, 1.0 / h, nperseg=n_seg // 2, noverlap=n_seg // 4,
                              window="hann")
        sel = b["idx"]
        H_out[sel] = _interp_complex(H1.frequency_hz, H1.response, freqs[sel])
        interp[sel] = _interp_error(H1.frequency_hz, H1.response, freqs[sel])
        coh_out[sel] = np.interp(freqs[sel], H1.frequency_hz, H1.coherence)
        # Richardson: the resolution bias grows as df^2, so H1(df) - H1(2 df) = -3 bias
        res_bias[sel] = _rel(_interp_complex(Hh.frequency_hz, Hh.response, freqs[sel]),
                             H_out[sel]) / 3.0
        g2 = np.clip(coh_out[sel], 1e-300, 1.0)
        rand_err[sel] = np.sqrt((1.0 - g2) / (2.0 * segs * g2))
        binfo.append({"f_lo": b["f_lo"], "f_hi": b["f_hi"], "df_hz": b["df"], "step_s": h,
                      "segments": segs, "signal": o["signal"]})
    info["bands"] = binfo
    info["estimator"] = ("Welch H1 (Hann, 50 % overlap, segment = one period of the "
                         "random-phase line spectrum), linearly interpolated")
    info["validity_parts"] = {"resolution": res_bias, "random": rand_err,
                              "interpolation": interp}
    return freqs, H_out, coh_out


def record_table(record) -> "ex.Table":
    """The base record of the record method: an excitation.Table, or a CSV file in the
    BaseTable FMU's format (time [s], displacement [m]) read into one; ValueError naming
    the file (and line) when it cannot be read."""
    if isinstance(record, ex.Table):
        return record
    if record is None:
        raise ValueError("method record needs option base_record: a CSV file (time [s], "
                         "displacement [m]) or an excitation.Table")
    path = Path(record)
    if not path.is_file():
        raise ValueError(f"base record {path}: no such file")
    try:
        return ex.Table.from_csv(path)
    except UnicodeDecodeError:
        raise ValueError(f"base record {path}: not a text file") from None
    except ValueError as exc:
        msg = str(exc)
        raise ValueError(msg if str(path) in msg else f"base record {path}: {msg}") from None


#: A record is taken as periodic when, after its fade-in and start-up time, it repeats
#: after some lag to within this normalised difference sqrt(sum (x(t + P) - x(t))^2 /
#: (sum x(t)^2 + sum x(t + P)^2)) (0: exact repetition, about 1: unrelated; 0.3 leaves
#: about 9 % of the record's power to what does not repeat, noise).
PERIODIC_MAX_DIFFERENCE = 0.3

#: A harmonic of a periodic record carries base motion when its amplitude (what repeats
#: and what does not: a record's noise is motion too) is at least LINE_FLOOR of the
#: largest within LINE_NEIGHBOURS harmonics either side of it, at least ALIAS_FLOOR of the
#: largest of all, and it lies in the record's own band (not above its highest harmonic,
#: `_record_band_top`: there are only the spline's images). Below LINE_FLOOR the line is
#: the spline's and the run's own error rather than motion: the simulated output has a
#: periodic error of about 1e-4 of its neighbouring lines (measured, direct engine) that
#: no period-to-period measure can see, so a line 1e-2 below its neighbours could be 1 %
#: wrong; at the ISO 8608 road's band edges the lines drop by 1e-5 and more.
LINE_FLOOR = 1e-2
LINE_NEIGHBOURS = 10

#: The run of a periodic record is sampled at 2.5 times its highest harmonic whose
#: amplitude is at least this fraction of the largest (weaker ones alias harmlessly).
ALIAS_FLOOR = 1e-6


def _difference_function(x):
    """d^2(L) = sum (x[i + L] - x[i])^2 / (sum x[i + L]^2 + sum x[i]^2) over the overlap,
    for every lag L (YIN's difference function, normalised by the overlap's energy; x
    less its mean): 0 where x repeats after L samples, about 1 where it is unrelated."""
    from scipy import signal
    x = np.asarray(x, float) - np.mean(x)
    n = x.size
    r = signal.correlate(x, x, mode="full", method="fft")[n - 1:]
    c = np.concatenate([[0.0], np.cumsum(x * x)])
    lag = np.arange(n)
    e = (c[n] - c[lag]) + c[n - lag]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.clip((e - 2.0 * r) / e, 0.0, None)


def _repeat_difference(table, t, period):
    """The normalised difference of the record at t against t + period (see
    PERIODIC_MAX_DIFFERENCE), from the spline itself (any period, not only whole steps)."""
    a, b = table.s(t), table.s(t + period)
    den = np.sum((a - a.mean()) ** 2) + np.sum((b - b.mean()) ** 2)
    return float(np.sqrt(np.sum((a - b) ** 2) / den)) if den > 0 else np.inf


def record_period(table, t_start, max_difference=PERIODIC_MAX_DIFFERENCE):
    """(period [s], normalised difference) of the part of `table` after t_start if it
    repeats at least twice in it, else None.

    The record (sampled at its median row spacing) against itself shifted by each lag up
    to half its length (`_difference_function`); past the first lag where it no longer
    resembles itself (d^2 > 0.5), each local minimum below max_difference is a candidate,
    refined between samples by a parabola and checked on the spline; the period is the
    shortest candidate that repeats as well as the best one does (to 10 times its
    difference or 1e-3), so neither a multiple of the period nor a near-repetition of a
    part of the record is taken for it."""
    times = np.asarray(table.times, float)
    t_end = float(times[-1])
    dt = float(np.median(np.diff(times)))
    n = int(math.floor((t_end - t_start) / dt)) + 1
    if n < 16:
        return None
    tt = t_start + np.arange(n) * dt
    d2 = _difference_function(table.s(tt))
    half = n // 2
    apart = np.nonzero(d2[1:half + 1] > 0.5)[0]
    if not apart.size:
        return None
    lo = int(apart[0]) + 1
    L = np.arange(max(lo, 1), half)
    L = L[(d2[L] <= d2[L - 1]) & (d2[L] < d2[L + 1]) & (d2[L] < max_difference ** 2)]
    cands = []
    for k in L:
        a, b, c = d2[k - 1], d2[k], d2[k + 1]
        curv = a - 2.0 * b + c
        shift = 0.5 * (a - c) / curv if curv > 0 else 0.0
        period = (k + float(np.clip(shift, -0.5, 0.5))) * dt
        cands.append(period)
    checked = []
    for period in cands:   # shortest first; one that repeats to 1e-3 ends the search
        d = _repeat_difference(table, tt[tt + period <= t_end], period)
        if d <= max_difference:
            checked.append((period, d))
            if d <= 1e-3:
                break
    if not checked:
        return None
    best = min(d for _, d in checked)
    period, d = min((p, d) for p, d in checked if d <= max(10.0 * best, 1e-3))
    # polished on the spline: the period to 1e-9 of itself (a harmonic k drifts by
    # 2 pi k m dP / P over m periods)
    from scipy.optimize import minimize_scalar
    use = tt[tt + period + dt <= t_end]
    opt = minimize_scalar(lambda p: _repeat_difference(table, use, p), method="bounded",
                          bounds=(period - 0.5 * dt, period + 0.5 * dt),
                          options={"xatol": 1e-9 * period})
    if opt.success and opt.fun <= d:
        period, d = float(opt.x), float(opt.fun)
    # a periodic record repeats as well after the most periods that fit in half of it as
    # after one; a narrow-band random one (a lightly damped resonance's response)
    # resembles itself after one period and less and less after more
    j = int((n - 1) * dt / 2.0 / period)
    if j >= 2:
        dj = _repeat_difference(table, tt[tt + j * period <= t_end], j * period)
        if dj > 2.0 * d + 1e-3:
            return None
    return period, d


def _record_band_top(table, period, t_end):
    """Highest harmonic [Hz] of a periodic record with an amplitude above ALIAS_FLOOR of
    the largest: its last whole period sampled on a grid that divides the period, so the
    FFT has no leakage."""
    dt = float(np.median(np.diff(np.asarray(table.times, float))))
    n = int(math.ceil(period / dt))
    x = table.s(t_end - period + np.arange(n) * (period / n))
    a = np.abs(np.fft.rfft(x - x.mean()))[1:]
    k = np.nonzero(a >= ALIAS_FLOOR * a.max())[0]
    return float((k[-1] + 1) / period) if k.size else 0.0


def _method_record(eng, freqs, o, info):
    """T under a user's base-motion record (a measured road or shaker displacement): the
    record, moved to start at 0 and faded in over its first tenth (at most 5 s), drives
    the assembly; after the same time again for the start-up transient, Welch H1 (Hann,
    50 % overlap, `segments` segments over what is left) on the FFT grid, interpolated.
    The record's length sets the resolution: the validity says where it is too coarse
    (Richardson), where the two halves disagree (a transient, a non-stationary record)
    and where the coherence is low.

    A periodic record (one that repeats at least twice after the start-up time, e.g. one
    made from the ISO8608Road source, period 1/(dn speed): `record_period`) has a line
    spectrum: base motion only at the harmonics k/P. Welch segments longer than P put
    most FFT bins between the lines, where H1 is the leakage of the nearest line (T at
    that line, not at the bin) while the coherence is 1 and the halves agree: about 4 %
    wrong at the series mount's resonance with no warning. Such a record is analysed
    period-synchronously instead (`_record_periodic`): the step divides P, the run is
    sampled fast enough for the record's highest harmonic not to alias, H1 is Welch over
    whole periods (two a segment, Hann, one apart), exact at the harmonics, and a cubic
    spline between them; a requested frequency is flagged (no-excitation, unbounded)
    where a harmonic beside it carries no base motion. A line spectrum the period search
    does not take (too much noise on it, sines with no common period) stays on Welch and
    is flagged off-bin where a bin's input is a nearby line's leakage (`_off_bin`)."""
    rec = record_table(o["base_record"])
    if np.ptp(rec.values) == 0.0:
        raise ValueError("the base record's displacement is constant: no base motion to "
                         "measure T with")
    t0 = float(rec.times[0])
    duration = float(rec.times[-1]) - t0
    table = ex.Table(rec.times - t0, rec.values) if t0 != 0.0 else rec
    t_fade = min(5.0, 0.1 * duration)
    h = 1.0 / _fs(eng, o, float(freqs[-1]))
    n_all = int(math.floor(duration / h))
    n_skip = int(math.ceil(2.0 * t_fade / h))
    segs = int(o["segments"])
    n_seg = 2 * (n_all - n_skip) // (segs + 1)
    if n_seg < 64 or n_seg * h * float(freqs[0]) < 1.0:
        need = max(64 * h, 1.0 / float(freqs[0])) * (segs + 1) / 2 + 2.0 * t_fade
        raise ValueError(f"base record of {duration:g} s: too short for {segs} Welch segments "
                         f"down to {float(freqs[0]):g} Hz (about {need:.3g} s needed, or a "
                         "higher lowest frequency)")
    nyquist = float(rec.band_hz[1])
    info["record"] = {"duration_s": duration, "rows": int(rec.times.size),
                      "start_s": t0, "fade_s": t_fade, "record_nyquist_hz": nyquist}
    above = int(np.sum(freqs > nyquist))
    if above:
        info.setdefault("warnings", []).append(
            f"record: {above} frequencies above the record's Nyquist frequency "
            f"{nyquist:g} Hz: there the base motion is the spline between its rows")
    periodic = record_period(table, n_skip * h)
    if periodic is not None:
        out = _record_periodic(eng, freqs, o, info, table, duration, t_fade, periodic)
        if out is not None:
            return out
    n_use = n_seg * (segs + 1) // 2
    sess = eng.start(ex.Faded(table, t_fade), h)
    sess.advance(n_skip + n_use)
    _, u, y = sess.arrays(last=n_use)
    fs = 1.0 / h

    def h1(uu, yy, n):
        with np.errstate(invalid="ignore", divide="ignore"):
            H, _ = est.h1_h2(uu, yy, fs, nperseg=n, noverlap=n // 2, window="hann")
        return H

    H1, Hh = h1(u, y, n_seg), h1(u, y, n_seg // 2)
    if H1.frequency_hz.size < 2:
        raise ValueError("the base record has no motion left after its fade-in and "
                         "start-up time")
    off_bin = _off_bin(u, n_seg, fs, H1, freqs)
    half = n_use // 2
    Ha, Hb = h1(u[:half], y[:half], n_seg // 2), h1(u[half:], y[half:], n_seg // 2)
    H_out = _interp_complex(H1.frequency_hz, H1.response, freqs)
    coh = np.interp(freqs, H1.frequency_hz, H1.coherence)
    g2 = np.clip(coh, 1e-300, 1.0)
    halves = _rel(_interp_complex(Ha.frequency_hz, Ha.response, freqs),
                  _interp_complex(Hb.frequency_hz, Hb.response, freqs)) / 2.0
    res_bias = _rel(_interp_complex(Hh.frequency_hz, Hh.response, freqs), H_out) / 3.0
    df = fs / n_seg
    info["record"].update({"skipped_s": n_skip * h, "used_s": n_use * h, "step_s": h,
                           "segments": segs, "df_hz": df, "periodic": False})
    info["estimator"] = ("Welch H1 (Hann, 50 % overlap) over the record after its fade-in "
                         "and start-up transient, linearly interpolated")
    below = int(np.sum(freqs < 2.0 * df))
    if below:
        info.setdefault("notes", []).append(
            f"record: {below} frequencies below twice the resolution {df:.3g} Hz of a "
            f"{duration:g} s record (a longer record resolves them)")
    info["validity_parts"] = {"resolution": res_bias, "halves": halves,
                              "random": np.sqrt((1.0 - g2) / (2.0 * segs * g2)),
                              "interpolation": _interp_error(H1.frequency_hz, H1.response,
                                                             freqs),
                              "off-bin": off_bin}
    off = int(np.sum(np.isinf(off_bin)))
    if off:
        info.setdefault("notes", []).append(
            f"record: at {off} frequencies the base motion's power is centred more than "
            f"{OFF_BIN_MAX:g} bin away (a line spectrum: what excites them is a nearby "
            "line's leakage): flagged off-bin")
    return freqs, H_out, coh


#: Where the power of the base motion seen by a Welch bin (the Hann window's spectral
#: window around it, averaged over the segments) is centred more than this many bins
#: from the bin, the bin's excitation is not its own but the leakage of a line elsewhere:
#: `_off_bin` flags it unbounded. A broad-band random record centres it within about
#: 0.58 / sqrt(segments) bins of the bin (the window's rms width over the segments;
#: measured on white noise, 4 segments: 1e-3 of the bins beyond 1 bin).
OFF_BIN_MAX = 1.0


def _off_bin(u, n, fs, H1, freqs):
    """The `off-bin` measure of a Welch H1 (Hann, n a segment, 50 % overlap) at freqs.

    A bin's H1 is T at the centroid of the input power its window sees, not at the bin:
    H1(f_k) = T(f_k + d df) to first order, d the centroid's offset in bins (spectral
    reassignment: d = -Im(sum X_h' conj(X_h)) / sum |X_h|^2 * n / (2 pi), X_h the
    segments' spectra under the Hann window and X_h' under its time derivative). On a
    broad-band input d is a fraction of a bin; on a line spectrum (a periodic record the
    period search missed, sines with no common period) a bin between the lines reads the
    nearest line: d up to half the lines' spacing, and far from every line many bins.
    The measure is |d| df |dH1/df| / |H1| (the first-order error) where |d| <=
    OFF_BIN_MAX, unbounded beyond (there the bin reads another frequency's T, and the
    estimate's own slope is that of a staircase)."""
    u = np.asarray(u, float)
    step = n - n // 2
    k = np.arange(n)
    w = 0.5 - 0.5 * np.cos(2.0 * np.pi * k / n)        # scipy's periodic Hann
    dw = (np.pi / n) * np.sin(2.0 * np.pi * k / n)      # its derivative per sample
    m = (u.size - (n - step)) // step
    seg = np.lib.stride_tricks.sliding_window_view(u, n)[::step][:m]
    seg = seg - seg.mean(axis=1, keepdims=True)
    num = np.zeros(n // 2 + 1, complex)
    den = np.zeros(n // 2 + 1)
    for x in seg:                                       # segment by segment: memory
        xh, xd = np.fft.rfft(x * w), np.fft.rfft(x * dw)
        num += xd * np.conj(xh)
        den += np.abs(xh) ** 2
    fb = np.fft.rfftfreq(n, 1.0 / fs)
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.abs(np.imag(num) / den) * n / (2.0 * np.pi)
    keep = den > 0
    d = np.interp(freqs, fb[keep], d[keep])
    f, H = H1.frequency_hz, H1.response
    slope = np.gradient(H, f)
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.interp(freqs, f, np.abs(slope) / np.abs(H))
    first = d * (fs / n) * rel
    return np.where(d > OFF_BIN_MAX, np.inf, first)


def _record_periodic(eng, freqs, o, info, table, duration, t_fade, periodic):
    """The period-synchronous estimate of `_method_record` for a record of period P, or
    None when fewer than two whole periods fit after the start-up time on its step.

    Welch H1 over segments of two whole periods, Hann window (the periodic, DFT-even one),
    one period apart: a harmonic k/P falls on bin 2k of a segment, and the window's
    spectrum is three bins wide, so each even bin holds its own harmonic only (exact, no
    leakage from the others) while what does not repeat (a record's noise) leaks no more
    than through any Hann window. With two periods only, one segment of one period,
    boxcar (exact at the harmonics too)."""
    period, difference = periodic
    f_top = _record_band_top(table, period, duration)
    fs_min = max(_fs(eng, o, float(freqs[-1])), 2.5 * f_top)   # no harmonic aliases
    n_pp = int(math.ceil(period * fs_min))                      # samples per period
    h = period / n_pp
    n_all = int(math.floor(duration / h * (1 + 1e-12)))
    n_skip = int(math.ceil(2.0 * t_fade / h))
    m = (n_all - n_skip) // n_pp                                # whole periods used
    if m < 2:
        return None
    sess = eng.start(ex.Faded(table, t_fade), h)
    sess.advance(n_all)
    _, u, y = sess.arrays(last=m * n_pp)
    fs = 1.0 / h
    from scipy import ndimage

    def welch(uu, yy):
        """(harmonics' frequencies, H1 and coherence at them, input power at them)."""
        q = 2 if uu.size >= 3 * n_pp else 1                     # periods a segment
        f, puu, pyy, puy = (a[::q] for a in est.cross_spectra(
            uu, yy, fs, q * n_pp, (q - 1) * n_pp, "hann" if q == 2 else "boxcar", False))
        with np.errstate(invalid="ignore", divide="ignore"):
            return f, puy / puu, np.abs(puy) ** 2 / puu / pyy, puu

    f_h, H_h, coh_h, puu = welch(u, y)
    n_d = m - 1 if m >= 3 else 1                                # segments averaged
    # which harmonics carry base motion (LINE_FLOOR, ALIAS_FLOOR, the record's band)
    amp = np.sqrt(puu)
    amp[0] = 0.0                                                # the mean is no motion
    amp[int(math.floor(f_top * period + 0.5)) + 1:] = 0.0      # the spline's images
    near = ndimage.maximum_filter1d(amp, 2 * LINE_NEIGHBOURS + 1, mode="constant")
    lines = (amp > 0) & (amp >= LINE_FLOOR * near) & (amp >= ALIAS_FLOOR * amp.max())
    if not np.any(lines):
        raise ValueError(f"the base record repeats every {period:.6g} s but moves at none "
                         "of its harmonics: no base motion to measure T with")
    fl, Hl = f_h[lines], H_h[lines]
    interp, interp_error = _harmonics_interpolation(fl, Hl, freqs)
    mh = m // 2                                                 # the two halves' periods
    Ha = welch(u[:mh * n_pp], y[:mh * n_pp])[1][lines]
    Hb = welch(u[-mh * n_pp:], y[-mh * n_pp:])[1][lines]
    halves = _rel(interp(Ha), interp(Hb)) / 2.0
    H_out = interp(Hl)
    coh = np.clip(np.interp(freqs, fl, coh_h[lines]), 0.0, 1.0)
    g2 = np.clip(coh, 1e-300, 1.0)
    # base motion at the frequency: the harmonics either side of it both carry some
    # (a frequency on a harmonic needs only that one)
    has = np.append(lines, False)
    x = freqs * period
    top = has.size - 1
    on = np.abs(x - np.rint(x)) <= 1e-6 * np.maximum(x, 1.0)
    excited = np.where(on, has[np.minimum(np.rint(x).astype(int), top)],
                       has[np.minimum(np.floor(x).astype(int), top)] &
                       has[np.minimum(np.ceil(x).astype(int), top)])
    unexcited = int(np.sum(~excited))
    info["record"].update({
        "periodic": True, "period_s": period, "repeat_difference": difference,
        "periods_used": int(m), "skipped_s": (n_all - m * n_pp) * h, "used_s": m * n_pp * h,
        "step_s": h, "segments": int(n_d), "df_hz": 1.0 / period, "harmonics": int(fl.size),
        "band_top_hz": f_top})
    info["estimator"] = (f"period-synchronous Welch H1 over the {m} whole {period:.6g} s "
                         "periods of a periodic record (Hann, two periods a segment, one "
                         "apart): T at its harmonics with base motion, interpolated "
                         "between them (a cubic spline; linear below "
                         f"{SPLINE_MIN_LINES} harmonics)")
    info.setdefault("notes", []).append(
        f"record: periodic, it repeats every {period:.6g} s (to {difference:.1e}): T at its "
        f"harmonics, {1.0 / period:.3g} Hz apart, from {m} whole periods")
    if unexcited:
        info.setdefault("notes", []).append(
            f"record: {unexcited} frequencies beside harmonics of its {period:.6g} s period "
            "that carry no base motion: flagged no-excitation")
    spline = fl.size >= SPLINE_MIN_LINES
    info["validity_parts"] = {"no-excitation": np.where(excited, np.nan, np.inf),
                              "halves": halves,
                              "random": np.sqrt((1.0 - g2) / (2.0 * n_d * g2)),
                              "spline" if spline else "interpolation": interp_error}
    return freqs, H_out, coh


#: The harmonics of a periodic record are interpolated by a cubic spline where there
#: are at least this many (its error estimate needs splines through every other one).
SPLINE_MIN_LINES = 8

#: The spline's error is the largest difference of the splines through every other
#: harmonic from it, divided by this. Richardson's factor for an error that goes as the
#: spacing^4 is 2^4 - 1 = 15, but where the harmonics only just resolve a lightly damped
#: resonance the error does not shrink that fast yet: measured (the four linear mounts at
#: their defaults and 40 parameter draws, periods 3-25 s, 0.3-30 Hz, T exact at the
#: harmonics), with 15 21 of the 1506 errors above 1e-2 were estimated below 5e-3 (up to
#: 1.7 %), with 8 none.
SPLINE_RICHARDSON = 8.0


def _harmonics_interpolation(fl, Hl, freqs):
    """(interpolate, error): T between the harmonics fl of a periodic record.

    A cubic spline through the complex T at the harmonics (a lightly damped resonance
    between lines 1/P apart is far better than linear: the type II mount's at 0.78 Hz,
    0.04 Hz apart, 1.7 % linear, 0.03 % spline); its error by Richardson from the splines
    through every other harmonic (both halves of them, SPLINE_RICHARDSON). Fewer than
    SPLINE_MIN_LINES harmonics: linear, judged against a cubic spline (`_interp_error`)."""
    from scipy.interpolate import CubicSpline
    if fl.size < SPLINE_MIN_LINES:
        return (lambda H: _interp_complex(fl, H, freqs)), _interp_error(fl, Hl, freqs)

    def interp(H):
        return CubicSpline(fl, H)(freqs)

    full = interp(Hl)
    coarse = [CubicSpline(fl[i::2], Hl[i::2])(freqs) for i in (0, 1)]
    error = np.max([_rel(c, full) for c in coarse], axis=0) / SPLINE_RICHARDSON
    return interp, error


def conditioning(lin, freqs, input_name, output_name):
    """Rounding error bound of lin.frequency_response relative to its value: eps times
    cond(sI - A) (the solve) times the cancellation |C||x| + |D||u| over |C x + D u|.
    The directional derivatives are exact to rounding, so this is what can go wrong."""
    eps = np.finfo(float).eps
    n = lin.A.shape[0]
    j = lin.outputs.index(output_name)
    out = np.empty(np.size(freqs))
    for k, f in enumerate(np.ravel(freqs)):
        s = 2j * np.pi * f
        u = np.zeros(len(lin.inputs), complex)
        cur, w = input_name, 1.0 + 0j
        while True:
            if cur in lin.inputs:
                u[lin.inputs.index(cur)] = w
            if cur not in lin.input_derivatives:
                break
            cur, w = lin.input_derivatives[cur], w * s
        if n:
            M = s * np.eye(n) - lin.A
            x = np.linalg.solve(M, lin.B @ u)
            num = np.abs(lin.C[j]) @ np.abs(x) + np.abs(lin.D[j]) @ np.abs(u)
            val = abs(lin.C[j] @ x + lin.D[j] @ u)
            out[k] = eps * np.linalg.cond(M) * (num / val if val > 0 else np.inf)
        else:
            out[k] = eps
    return out


def linearize_monolithic(mount, params, fmu_dir, freqs, info=None):
    from .. import fmu as fmu_mod
    m = mounts.get(mount, fmu_dir)
    lin = fmu_mod.linearize(Path(fmu_dir) / f"{m.fmu('quarterCar')}.fmu", params)
    if info is not None:
        info["validity_parts"] = {"conditioning": conditioning(lin, freqs, "s_base",
                                                               "s_body")}
    return lin.frequency_response(freqs, "s_base", "s_body")


def linearize_stitched(mount, params, fmu_dir, freqs, info=None):
    """Mount and Body FMUs linearised separately and coupled in the frequency domain:
    X = G_body F_b, F_b = G_a Y + G_b X  ->  X / Y = G_body G_a / (1 - G_body G_b)."""
    from .. import fmu as fmu_mod
    m = mounts.get(mount, fmu_dir)
    body = {p.name for p in m.body_parameters}
    mp = {k: v for k, v in params.items() if k not in body}
    lm = fmu_mod.linearize(Path(fmu_dir) / f"{m.fmu('forceElement')}.fmu", mp)
    lb = fmu_mod.linearize(Path(fmu_dir) / f"{m.fmu('body')}.fmu",
                           {k: v for k, v in params.items() if k in body})
    Ga = lm.frequency_response(freqs, "s_a", "f_b")
    Gb = lm.frequency_response(freqs, "s_b", "f_b")
    Gm = lb.frequency_response(freqs, "f", "s")
    if info is not None:   # each solve, and the cancellation in 1 - Gm Gb
        eps = np.finfo(float).eps
        with np.errstate(divide="ignore", invalid="ignore"):
            cancel = eps * (1.0 + np.abs(Gm * Gb)) / np.abs(1.0 - Gm * Gb)
        info["validity_parts"] = {"conditioning": np.max([
            conditioning(lm, freqs, "s_a", "f_b"), conditioning(lm, freqs, "s_b", "f_b"),
            conditioning(lb, freqs, "f", "s"), cancel], axis=0)}
    return Gm * Ga / (1.0 - Gm * Gb)


def reference(mount, params, fmu_dir, freqs, info):
    """The closed_form_* reference: the exact T(s) the exporter derived from the mount's
    own equations (the catalogue's); None, and info["no_closed_form"] saying so, for a
    mount whose equations are not linear."""
    m = mounts.get(mount, fmu_dir)
    if m.no_closed_form:
        info["no_closed_form"] = m.no_closed_form
        return None
    info["closed_form_source"] = m.closed_form_source
    return m.transmissibility(freqs, **params)


RUNNERS = {"stepped-sine": _method_stepped_sine, "multisine": _method_multisine,
            "chirp": _method_chirp, "impulse": _method_impulse, "random": _method_random,
            "record": _method_record}
