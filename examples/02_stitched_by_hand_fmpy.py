"""The stitched quarter car by hand with fmpy.

Three FMUs — `BaseExcitation` (a sine road), `SeriesMount` and `Body` — coupled by a
plain Jacobi loop written with fmpy's `FMU2Slave` and nothing of the project's master:
at every communication point the loop sets each input from the output it is connected
to (base s, v → mount s_a, v_a; body s, v → mount s_b, v_b; mount f_b → body f), then
steps all three FMUs.

Run twice: holding the inputs over each step (what an importer does that sets no input
derivatives), and also setting each input's first derivative from
`getRealOutputDerivatives` (`fmi2SetRealInputDerivatives`). The steady-state body motion
is fitted over the last periods and compared with the exact T(s) of the series mount at
1.27 Hz. The check: with input derivatives the loop couples at second order (halving the
step divides the error by about four) and without them at first order (by about two), and
at h = 1 ms with derivatives the result is within 1e-3 of T(s).
"""
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from matplotlib.figure import Figure

from _example import main, phasor, require, setup

from mountfmi import data, mounts

F_HZ, STOP, AMP = 1.27, 8.0, 0.01
CONNECTIONS = [("base", "s", "mount", "s_a"), ("base", "v", "mount", "v_a"),
               ("body", "s", "mount", "s_b"), ("body", "v", "mount", "v_b"),
               ("mount", "f_b", "body", "f")]
FILES = {"base": "BaseExcitation", "mount": "SeriesMount", "body": "Body"}


def simulate(h, derivatives):
    """(t, body position) of the Jacobi loop with step h."""
    fmus, vr = {}, {}
    for key, name in FILES.items():
        path = str(data.fmu_dir() / f"{name}.fmu")
        md = read_model_description(path)
        vr[key] = {v.name: v.valueReference for v in md.modelVariables}
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=key)
        fmu.instantiate()
        fmu.setupExperiment(tolerance=1e-10, startTime=0.0)
        fmu.enterInitializationMode()
        fmus[key] = fmu
    fmus["base"].setReal([vr["base"]["frequency"], vr["base"]["amplitude"]], [F_HZ, AMP])
    for fmu in fmus.values():
        fmu.exitInitializationMode()
    n = int(round(STOP / h))
    t, s_body = np.arange(n + 1) * h, np.empty(n + 1)
    for k in range(n + 1):
        values = {}
        for src, out, dst, inp in CONNECTIONS:
            ref = vr[src][out]
            value = fmus[src].getReal([ref])[0]
            slope = fmus[src].getRealOutputDerivatives([ref], [1])[0] if derivatives else None
            values[(dst, inp)] = (value, slope)
        s_body[k] = values[("mount", "s_b")][0]
        if k == n:
            break
        for (dst, inp), (value, slope) in values.items():
            fmus[dst].setReal([vr[dst][inp]], [value])
            if derivatives:
                fmus[dst].setRealInputDerivatives([vr[dst][inp]], [1], [slope])
        for fmu in fmus.values():
            fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
    for fmu in fmus.values():
        fmu.terminate()
        fmu.freeInstance()
    return t, s_body


def run():
    png, _ = setup(__file__, __doc__)
    series = mounts.get("series")
    exact = complex(series.transmissibility([F_HZ], **series.defaults)[0])
    steps = (4e-3, 2e-3, 1e-3)
    errors = {}
    for derivatives in (False, True):
        errors[derivatives] = []
        for h in steps:
            t, s = simulate(h, derivatives)
            T = phasor(t, s, F_HZ) / AMP          # the road is AMP sin(w t): phasor AMP
            errors[derivatives].append(abs(T / exact - 1))
            print(f"h = {h * 1e3:.0f} ms, input derivatives {derivatives}: "
                  f"|T| = {abs(T):.6f} (exact {abs(exact):.6f}), error {errors[derivatives][-1]:.2e}")
            if derivatives and h == steps[-1]:
                trace = (t, s)
    fig = Figure(figsize=(10, 4), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    ax1.plot(*trace, label="body s, Jacobi loop with input derivatives, h = 1 ms")
    ax1.plot(trace[0], AMP * np.sin(2 * np.pi * F_HZ * trace[0]), "--", label="road s")
    ax1.set_xlabel("time (s)")
    ax1.set_ylabel("position (m)")
    ax1.legend(fontsize=8)
    for derivatives, label in ((False, "inputs held (no derivatives)"),
                               (True, "with input derivatives")):
        ax2.loglog(np.array(steps) * 1e3, errors[derivatives], "o-", label=label)
    ax2.set_xlabel("communication step h (ms)")
    ax2.set_ylabel("|T / T_exact - 1| at 1.27 Hz")
    ax2.legend(fontsize=8)
    ax2.grid(True, which="both", lw=0.3)
    fig.suptitle("BaseExcitation → SeriesMount → Body, coupled by hand with fmpy's FMU2Slave")
    fig.savefig(png, dpi=90)
    print(f"figure -> {png}")
    for derivatives, (low, high) in ((False, (0.7, 1.3)), (True, (1.7, 2.5))):
        e = errors[derivatives]
        order = float(np.log2(e[-2] / e[-1]))
        require(low <= order <= high, f"{'with' if derivatives else 'without'} input "
                f"derivatives the coupling is of order {order:.2f} (expected {low}..{high})")
    require(errors[True][-1] < 1e-3, f"h = 1 ms with input derivatives within 1e-3 of T(s) "
                                     f"({errors[True][-1]:.1e})")


if __name__ == "__main__":
    main(run)
