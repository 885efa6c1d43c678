"""Fitting a mount to a measured FRF.

A "measurement" first: a virtual test of the type II quarter car through its FMU, at
parameters the fit is not told (C = 1400 N·s/m, Kd = 5000 N/m), excited by band-limited
random base motion and estimated by Welch's H1 with its coherence — what a shaker test
and an analyser give. It is written as a CSV with `mountfmi.rig.measured.write_csv` and read
back with `read_csv`, as a file from a test lab would be (UFF 58 works the same way
through `read_uff`).

Then `mountfmi.rig.fit.fit` fits the type II model's exact T(s) (the one the exporter
derived from the mount's equations) to it over 0.2–20 Hz, with M and K known and C and
Kd free, weighting each bin by its coherence; the same as

    python -m mountfmi fit --measured measured.csv --mount typeII --band 0.2 20 \
        --fit C,Kd --set M=250 --set K=16000

The checks: each fitted value is within 1 % of the value the test used, and inside its
own 95 % confidence interval.
"""
import tempfile
from pathlib import Path

import numpy as np

from _example import main, require, setup

from mountfmi.rig import measured
from mountfmi.estimate import FRF
from mountfmi.experiment import transmissibility
from mountfmi.rig.fit import fit, plot_fit

TRUTH = {"M": 250.0, "K": 16000.0, "C": 1400.0, "Kd": 5000.0}


def run():
    png, _ = setup(__file__, __doc__)
    freqs = np.geomspace(0.2, 20.0, 60)
    test = transmissibility("typeII", freqs, params=TRUTH, method="random", seed=11)
    print(f"virtual test: {len(freqs)} bins by {test.method}, {test.info['seconds']:.1f} s")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "measured.csv"
        measured.write_csv(path, FRF(test.frequency_hz, test.response, test.coherence))
        frf = measured.read_csv(path)
    result = fit(frf, model="typeII", fit=["C", "Kd"], fixed={"M": 250.0, "K": 16000.0},
                 band=(0.2, 20.0))
    print(result.table())
    plot_fit(result, png, title="type II fitted to a virtual random test of its FMU")
    print(f"figure -> {png}")
    inside = result.contains({k: TRUTH[k] for k in result.names})
    for name in result.names:
        value = result.values[name]
        require(abs(value / TRUTH[name] - 1) < 0.01,
                f"fitted {name} = {value:.1f} within 1 % of the test's {TRUTH[name]:g}")
        require(inside[name], f"the test's {name} inside the fitted 95 % interval")


if __name__ == "__main__":
    main(run)
