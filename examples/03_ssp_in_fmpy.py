"""An SSP file into fmpy's SSP runner.

`mountfmi.cosim.quarter_car` builds the stitched quarter car of the type II mount (a sine
road from `BaseExcitation` → `ExtendedSeriesTypeII` → `Body`, with its parameters) and
`mountfmi.cosim.ssp.write_ssp` writes it as an SSP 1.0 file: the three FMUs, the
connections and a parameter set. fmpy's own SSP runner (`fmpy.ssp.simulation.simulate_ssp`)
then simulates that file with no project code.

fmpy's runner is a fixed-step Jacobi loop that holds every input over the step, so it
couples at first order. The checks: the project's master, run on the same file in the
same mode (Jacobi, inputs held, outputs read right after each step), gives fmpy's numbers
to 1e-9 of their range; halving the step about halves fmpy's error against the exact
T(s); and the master with extrapolation "max" (third order, through input and output
derivatives: what the experiments use) is within 1e-3 of T(s) at the same step.
"""
import tempfile
from pathlib import Path

import numpy as np
from fmpy.ssp.simulation import simulate_ssp
from matplotlib.figure import Figure

from _example import main, phasor, require, setup

from mountfmi import data, mounts
from mountfmi.cosim import quarter_car, simulate
from mountfmi.cosim.ssp import parameter_set, read_ssp, write_ssp
from mountfmi.excitation import Sine

F_HZ, AMP, STOP = 2.0, 0.01, 6.0
PARAMS = {"M": 250.0, "K": 16000.0, "C": 1000.0, "Kd": 4000.0}


def run():
    png, _ = setup(__file__, __doc__)
    typeII = mounts.get("typeII")
    exact = complex(typeII.transmissibility([F_HZ], **PARAMS)[0])
    assembly = quarter_car("typeII", "stitched", params=PARAMS, fmu_dir=data.fmu_dir(),
                           base=Sine(AMP, F_HZ))
    with tempfile.TemporaryDirectory() as tmp:
        ssp = write_ssp(assembly, Path(tmp) / "quarter_car_typeII.ssp")
        errors, runs = [], {}
        for h in (2e-3, 1e-3):
            ref = simulate_ssp(str(ssp), stop_time=STOP, step_size=h,
                               parameter_set=parameter_set(ssp))
            t = ref["time"] + h          # fmpy labels the values after a step with its start
            T = phasor(t, ref["body.s"], F_HZ) / AMP
            errors.append(abs(T / exact - 1))
            runs[h] = (t, ref["body.s"])
            print(f"fmpy.ssp, h = {h * 1e3:.0f} ms: |T| = {abs(T):.5f} (exact {abs(exact):.5f}), "
                  f"error {errors[-1]:.2e}")
        h = 1e-3
        same = simulate(read_ssp(ssp), STOP, ["body.s"], algorithm="jacobi", extrapolation=0,
                        step=h, fmu_tolerance=None, initial_inputs="start",
                        consistent_outputs=False)
        n = len(runs[h][1])
        gap = np.max(np.abs(same["body.s"][1:n + 1] - runs[h][1]))
        best = simulate(read_ssp(ssp), STOP, ["body.s"], step=h, extrapolation="max")
        T_best = phasor(np.asarray(best.t), np.asarray(best["body.s"]), F_HZ) / AMP
        best_error = abs(T_best / exact - 1)
        print(f"master, extrapolation max, h = 1 ms: error {best_error:.2e}")

    fig = Figure(figsize=(10, 4), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    t, s = runs[1e-3]
    ax1.plot(t, s, label="fmpy.ssp (Jacobi, inputs held), h = 1 ms")
    ax1.plot(best.t, best["body.s"], "--", label="mountfmi master, extrapolation max")
    w = 2 * np.pi * F_HZ
    ax1.plot(t, AMP * abs(exact) * np.sin(w * t + np.angle(exact)), ":",
             label="steady state of the exact T(s)")
    ax1.set_xlim(STOP - 2 / F_HZ, STOP)
    ax1.set_xlabel("time (s)")
    ax1.set_ylabel("body position (m)")
    ax1.legend(fontsize=7)
    ax2.bar(["fmpy.ssp 2 ms", "fmpy.ssp 1 ms", "master 1 ms"], errors + [best_error])
    ax2.set_yscale("log")
    ax2.set_ylabel("|T / T_exact - 1| at 2 Hz")
    fig.suptitle("The stitched type II quarter car as an SSP file, run by fmpy's SSP runner")
    fig.savefig(png, dpi=90)
    print(f"figure -> {png}")
    scale = float(np.max(np.abs(runs[h][1])))
    require(gap < 1e-9 * scale, f"the master in fmpy's mode reproduces fmpy.ssp "
                                f"({gap / scale:.1e} of the range)")
    ratio = errors[0] / errors[1]
    require(1.6 < ratio < 2.5, f"fmpy.ssp couples at first order (error ratio {ratio:.2f} "
                               "for half the step)")
    require(best_error < 1e-3, f"the master with extrapolation max is within 1e-3 of T(s) "
                              f"({best_error:.1e})")


if __name__ == "__main__":
    main(run)
