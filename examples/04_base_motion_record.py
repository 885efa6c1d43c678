"""A user's base-motion record: `run --method record`.

A measured road record is a CSV of time [s] and displacement [m]. Here one is made to
stand in for it: 400 s at 250 Hz of a random road with the displacement spectrum of an
ISO 8608 class C road under a car at 20 m/s (random phases on every FFT bin of the
record, so, like a measured record, it does not repeat itself within its length; the
harness's `ISO8608Road` repeats every 1/(dn · speed) = 25 s, and the method would find
that period and estimate T at its harmonics instead: docs/experiments.md, "A periodic
record"). It is written with a header line, as a user's file would have. Then the
documented command

    python -m mountfmi run --mount typeII --method record --record road.csv \
        --assembly stitched --freq 0.3:30:25:log --out record.csv

drives the stitched type II quarter car with the record (played by the `BaseTable`
source FMU, a natural cubic spline through the rows) and estimates T under it by Welch's
H1, judging each frequency by the record's resolution, its two halves and the coherence.

The checks: at every frequency the method did not warn about, |T| is within the
method's stated tolerance on the master (1e-2) and the phase within 1° of the exact T(s);
and the method warns at no more than a third of the 25 frequencies (a road has little
energy at the top of the band, and 400 s resolve the lowest frequencies only coarsely).
"""
import csv
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from _example import main, require, setup

from mountfmi.experiment import tolerance_of


SPEED, CLASS_C, DURATION, RATE = 20.0, 3, 400.0, 250.0


def road_record(seed=0):
    """(t, s): an ISO 8608 road of class C at SPEED, Gd(n) = 16e-6 4^(class-1) (n/0.1)^-2
    m^3 over 0.011-2.83 cycles/m, as one random-phase period of the record's length."""
    n = int(round(DURATION * RATE))
    f = np.fft.rfftfreq(n, 1.0 / RATE)
    spatial = f / SPEED
    band = (spatial >= 0.011) & (spatial <= 2.83)
    psd = np.zeros_like(f)                     # one-sided time PSD, m^2/Hz
    psd[band] = 16e-6 * 4 ** (CLASS_C - 1) * (spatial[band] / 0.1) ** -2 / SPEED
    phases = np.exp(2j * np.pi * np.random.default_rng(seed).random(f.size))
    spectrum = np.sqrt(2 * psd * f[1]) * phases * n / 2
    return np.arange(n) / RATE, np.fft.irfft(spectrum, n)


def run():
    png, _ = setup(__file__, __doc__)
    t, s = road_record()
    with tempfile.TemporaryDirectory() as tmp:
        record, out = Path(tmp) / "road.csv", Path(tmp) / "record.csv"
        with record.open("w") as f:
            f.write("time_s,displacement_m\n")
            f.writelines(f"{ti:.3f},{si:.9e}\n" for ti, si in zip(t, s))
        cmd = [sys.executable, "-m", "mountfmi", "run", "--mount", "typeII", "--method",
               "record", "--record", str(record), "--assembly", "stitched",
               "--freq", "0.3:30:25:log", "--out", str(out)]
        done = subprocess.run(cmd, capture_output=True, text=True)
        print(done.stdout + done.stderr)
        require(done.returncode == 0, f"run --method record exits 0 ({done.returncode})")
        rows = list(csv.DictReader(out.open()))
    f = np.array([float(r["frequency_hz"]) for r in rows])
    mag = np.array([float(r["magnitude"]) for r in rows])
    exact = np.array([float(r["closed_form_magnitude"]) for r in rows])
    phase_err = np.array([abs((float(r["phase_deg"]) - float(r["closed_form_phase_deg"])
                               + 180) % 360 - 180) for r in rows])
    coherence = np.array([float(r["coherence"]) for r in rows])
    warned = np.array([bool(r["warning"]) for r in rows])

    fig = Figure(figsize=(11, 4), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    ax1.plot(t[t < 20], s[t < 20] * 1e3, lw=0.7)
    ax1.set_xlabel("time (s)")
    ax1.set_ylabel("road displacement (mm)")
    ax1.set_title("the record (first 20 of 400 s): ISO 8608 class C, 20 m/s")
    ax2.loglog(f, exact, "k-", lw=1, label="exact T(s)")
    ax2.loglog(f[~warned], mag[~warned], "o", ms=4, label="record method")
    if warned.any():
        ax2.loglog(f[warned], mag[warned], "x", ms=6, label="record method, warned")
    ax2.loglog(f, coherence, ":", label="coherence")
    ax2.set_xlabel("frequency (Hz)")
    ax2.set_ylabel("|T|")
    ax2.legend(fontsize=8)
    ax2.set_title("type II, stitched through BaseTable")
    fig.savefig(png, dpi=90)
    print(f"figure -> {png}")

    tol = tolerance_of("record", "master")
    err = np.abs(mag / exact - 1)
    require(np.all(err[~warned] <= tol), f"|T| within {tol:g} of T(s) where not warned "
                                         f"(largest {err[~warned].max():.1e})")
    require(np.all(phase_err[~warned] <= 1.0), f"phase within 1 deg where not warned "
                                               f"(largest {phase_err[~warned].max():.2f})")
    require(warned.sum() <= len(rows) // 3, f"warned at {warned.sum()} of {len(rows)} frequencies")


if __name__ == "__main__":
    main(run)
