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
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .. import estimate as est
from .. import excitation as ex
from .. import mounts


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


def _detrended_phasor(t, y, f, degree):
    """Complex amplitude of the f component by least squares with a polynomial trend
    of `degree` (a slow start-up transient of the mount's own modes is a smooth trend
    over a few excitation periods; fitted with the sine it cannot leak into it)."""
    x = (t - t.mean()) / max(np.ptp(t), 1e-300) * 2.0
    w = 2 * np.pi * f
    cols = [np.cos(w * t), -np.sin(w * t)] + [x ** d for d in range(degree + 1)]
    coef, *_ = np.linalg.lstsq(np.column_stack(cols), y, rcond=None)
    return complex(coef[0], coef[1])


def _method_stepped_sine(eng, freqs, o, info):
    out = np.empty(freqs.size, complex)
    settle = []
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
        t, u, y = sess.arrays(last=o["fit_periods"] * n_pp + 1)
        out[i] = (_detrended_phasor(t, y, f, o["trend_degree"])
                  / _detrended_phasor(t, u, f, o["trend_degree"]))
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
        if o["at"] == "requested":
            fr = freqs[b["idx"]]
            mag = np.interp(fr, frf.frequency_hz, np.log(np.abs(frf.response)))
            ph = np.interp(fr, frf.frequency_hz, np.unwrap(np.angle(frf.response)))
            f_out[b["idx"]] = fr
            H_out[b["idx"]] = np.exp(mag + 1j * ph)
        else:
            f_out[b["idx"]] = frf.frequency_hz
            H_out[b["idx"]] = frf.response
        binfo.append({"f_lo": b["f_lo"], "f_hi": b["f_hi"], "period_s": P, "step_s": h,
                      "lines": int(len(ks)), "fade_s": t_fade, "periods": n_periods,
                      "converged": converged, "last_change": change})
    info["bands"] = binfo
    info["requested_hz"] = freqs.tolist()
    info["max_frequency_offset"] = float(np.max(np.abs(f_out / freqs - 1.0)))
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
        H2_out[fsel] = _interp_complex(H2.frequency_hz, H2.response, freqs[fsel])
        coh_out[fsel] = np.interp(freqs[fsel], H1.frequency_hz, H1.coherence)
        binfo.append({"f_lo": b["f_lo"], "f_hi": b["f_hi"], "sweep_hz": [f0, f1],
                      "burst_s": burst, "sweep_s": sweep, "step_s": h, "bursts": nb})
    info["bands"] = binfo
    info["estimator"] = ("H1 = Puy/Puu over burst-long segments (one faded log sweep and "
                         "a quiet tail each, boxcar), linearly interpolated to the "
                         "requested frequencies")
    info["h2_h1_max_deviation"] = float(np.max(np.abs(H2_out / H_out - 1.0)))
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
    tail = float(np.max(np.abs(y[-max(1, int(1.0 / h)):])) / max(np.max(np.abs(y)), 1e-300))
    info.update({"contact_time_s": tau, "step_s": h, "record_s": float(t[-1]),
                 "zero_padded_to": n_pad, "window": o["window"], "s_real": frf.s_real,
                 "tail_level": tail,
                 "estimator": "Y/U of the zero-padded record (impulse_frf), bins "
                              f"{1 / (n_pad * h):.3g} Hz apart, linearly interpolated"})
    if tail > 1e-6:
        info.setdefault("warnings", []).append(
            f"impulse: response not decayed by the end of the record (last second at "
            f"{tail:.1e} of the peak); lengthen record")
    return freqs, H, None


def _method_random(eng, freqs, o, info):
    H_out = np.empty(freqs.size, complex)
    coh_out = np.empty(freqs.size)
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
        sel = b["idx"]
        H_out[sel] = _interp_complex(H1.frequency_hz, H1.response, freqs[sel])
        coh_out[sel] = np.interp(freqs[sel], H1.frequency_hz, H1.coherence)
        binfo.append({"f_lo": b["f_lo"], "f_hi": b["f_hi"], "df_hz": b["df"], "step_s": h,
                      "segments": segs, "signal": o["signal"]})
    info["bands"] = binfo
    info["estimator"] = ("Welch H1 (Hann, 50 % overlap, segment = one period of the "
                         "random-phase line spectrum), linearly interpolated")
    return freqs, H_out, coh_out


def linearize_monolithic(mount, params, fmu_dir, freqs):
    from .. import fmu as fmu_mod
    m = mounts.get(mount, fmu_dir)
    lin = fmu_mod.linearize(Path(fmu_dir) / f"{m.fmu('quarterCar')}.fmu", params)
    return lin.frequency_response(freqs, "s_base", "s_body")


def linearize_stitched(mount, params, fmu_dir, freqs):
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
            "chirp": _method_chirp, "impulse": _method_impulse, "random": _method_random}
