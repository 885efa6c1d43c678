"""Reference results for every FMU in the FMI cross-check layout, and the tolerance tube
that CI compares new results against.

Per model `<Model>_in.csv` (inputs, where it has any), `<Model>_ref.csv` (outputs) and
`<Model>_ref.opt` (StartTime, StopTime, StepSize, RelTol), simulated with fmpy's own
`simulate_fmu` so any FMI tool can reproduce them.  The tube is
|y - y_ref| <= RTOL * (max y_ref - min y_ref) + ATOL at every sample: tight enough that
K one percent off fails, loose enough for another compiler's round-off.
"""
from __future__ import annotations

import dataclasses
import os
from pathlib import Path

import fmpy
import numpy as np
from fmpy.util import read_csv, validate_result, write_csv

__all__ = ["REFERENCE_DIR", "RTOL", "ATOL", "inputs_for", "simulate", "write_references",
           "compare", "Deviation", "register_cli", "curves", "curve", "write_curve_references",
           "compare_curve", "write_build_references"]

REPO = Path(__file__).resolve().parents[2]
REFERENCE_DIR = REPO / "tests" / "regression" / "references"
FMU_DIR = REPO / "fmus"
RTOL = 1e-6
ATOL = 1e-14
STOP, STEP = 3.0, 1e-3

# Deterministic, physically consistent test inputs: each position input gets a sine and
# its declared derivative input the exact derivative of that sine.
_SINES = {"s_a": (0.01, 1.3, 0.0), "s_b": (0.02, 0.7, 0.5), "s_base": (0.01, 1.27, 0.0),
          "f": (100.0, 0.9, 0.0)}
_DERIVATIVE_OF = {"v_a": "s_a", "v_b": "s_b", "v_base": "s_base"}


def inputs_for(md, t: np.ndarray) -> np.ndarray | None:
    names = [v.name for v in md.modelVariables if v.causality == "input"]
    if not names:
        return None
    sig = np.zeros(t.size, dtype=[("time", float)] + [(n, float) for n in names])
    sig["time"] = t
    for n in names:
        base = _DERIVATIVE_OF.get(n, n)
        a, f, ph = _SINES.get(base, (1.0, 1.0, 0.0))
        w = 2 * np.pi * f
        sig[n] = a * w * np.cos(w * t + ph) if n in _DERIVATIVE_OF else a * np.sin(w * t + ph)
    return sig


def simulate(fmu_path: Path, start_values: dict | None = None) -> tuple[np.ndarray, np.ndarray | None]:
    md = fmpy.read_model_description(str(fmu_path))
    t = np.round(np.arange(0.0, STOP + STEP / 2, STEP), 12)
    sig = inputs_for(md, t)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    res = fmpy.simulate_fmu(str(fmu_path), start_time=0.0, stop_time=STOP, output_interval=STEP,
                            relative_tolerance=1e-10, input=sig, output=outputs,
                            start_values=start_values or {})
    return res, sig


def _atomic_csv(path: Path, data: np.ndarray) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    write_csv(str(tmp), data)
    os.replace(tmp, path)


def write_references(fmu_dir: Path = FMU_DIR, ref_dir: Path = REFERENCE_DIR,
                     overwrite: bool = False, names: list[str] | None = None) -> list[Path]:
    """Simulate every FMU and write its references; refuses to overwrite unless asked."""
    ref_dir = Path(ref_dir)
    paths = sorted(Path(fmu_dir).glob("*.fmu"))
    if names:
        paths = [p for p in paths if p.stem in names]
    existing = [p.stem for p in paths if (ref_dir / f"{p.stem}_ref.csv").exists()]
    if existing and not overwrite:
        raise FileExistsError(f"references exist for {', '.join(existing)} in {ref_dir}; "
                              "pass --overwrite to regenerate them")
    ref_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for p in paths:
        res, sig = simulate(p)
        _atomic_csv(ref_dir / f"{p.stem}_ref.csv", res)
        if sig is not None:
            _atomic_csv(ref_dir / f"{p.stem}_in.csv", sig)
        (ref_dir / f"{p.stem}_ref.opt").write_text(
            f"StartTime, 0.0\nStopTime, {STOP}\nStepSize, {STEP}\nRelTol, 1e-10\n")
        written.append(ref_dir / f"{p.stem}_ref.csv")
    return written


@dataclasses.dataclass
class Deviation:
    variable: str
    time: float
    deviation: float
    allowed: float

    def __str__(self):
        return (f"{self.variable} left the tolerance tube at t = {self.time:.4g} s by "
                f"{self.deviation:.3g} (allowed {self.allowed:.3g})")


def compare(fmu_path: Path, ref_dir: Path = REFERENCE_DIR, start_values: dict | None = None,
            plot_dir: Path | None = None, rtol: float = RTOL, atol: float = ATOL):
    """(deviations, fmpy_rel_out): empty deviations means the result is inside the tube."""
    fmu_path = Path(fmu_path)
    ref_path = Path(ref_dir) / f"{fmu_path.stem}_ref.csv"
    if not ref_path.is_file():
        raise FileNotFoundError(f"no reference {ref_path}; create it with "
                                "`python -m mountfmi references`")
    ref = read_csv(str(ref_path))
    res, _ = simulate(fmu_path, start_values)
    deviations = []
    for name in ref.dtype.names[1:]:
        y_ref, y = ref[name], res[name]
        if y.shape != y_ref.shape:
            deviations.append(Deviation(name, float("nan"), float("inf"), 0.0))
            continue
        allowed = rtol * (y_ref.max() - y_ref.min()) + atol
        err = np.abs(y - y_ref)
        k = int(np.argmax(err))
        if not err[k] <= allowed:
            deviations.append(Deviation(name, float(ref["time"][k]), float(err[k]), allowed))
    rel_out = validate_result(res, ref)
    if deviations and plot_dir is not None:
        _plot(fmu_path.stem, ref, res, [d.variable for d in deviations], Path(plot_dir))
    return deviations, rel_out


def _plot(model: str, ref, res, names, plot_dir: Path) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plot_dir.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(len(names), 1, figsize=(8, 2.6 * len(names)), squeeze=False)
    for ax, n in zip(axes[:, 0], names):
        ax.plot(ref["time"], ref[n], "k-", label="reference")
        ax.plot(res["time"], res[n], "r--", label="result")
        ax.set_ylabel(n)
        ax.legend(loc="upper right")
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(f"{model}: reference vs result")
    path = plot_dir / f"{model}_regression.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def register_cli(sub):
    from . import mounts
    p = sub.add_parser("references", help="regenerate the regression references",
                       description="Simulate every FMU in fmus/ and write tests/regression/"
                                   "references/<Model>_ref.csv, _in.csv, _ref.opt. Refuses to "
                                   "overwrite existing references unless --overwrite is given. "
                                   "`python -m mountfmi build` regenerates the references of "
                                   "the FMUs it builds into fmus/ by itself. With --curves also "
                                   "the transmissibility curves of every mount of the catalogue "
                                   f"({mounts.help_list()}). "
                                   "Example: python -m mountfmi references --overwrite Body")
    p.add_argument("models", nargs="*",
                   help="FMU names, e.g. Body QuarterCarSeries (default: every FMU in --fmu-dir)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace existing references (without it an existing reference is "
                        "an error, nothing is written)")
    p.add_argument("--fmu-dir", default=str(FMU_DIR), metavar="DIR",
                   help=f"folder with the FMI 2 FMUs to simulate (default {FMU_DIR})")
    p.add_argument("--out", default=str(REFERENCE_DIR), metavar="DIR",
                   help=f"folder to write the references into (default {REFERENCE_DIR}; the "
                        "curves go to its transmissibility/ subfolder)")
    p.add_argument("--curves", action="store_true",
                   help="also the reference transmissibility curves: every mount's monolithic "
                        "multisine and stitched stepped-sine curve")
    p.set_defaults(func=_cmd)


def _cmd(args) -> int:
    from .cli import UsageError

    if not Path(args.fmu_dir).is_dir():
        raise UsageError(f"references: --fmu-dir {args.fmu_dir} is not a folder")
    from .cli import check_out_dir
    check_out_dir(args.out, "references")
    try:
        written = write_references(Path(args.fmu_dir), Path(args.out), args.overwrite,
                                   args.models or None)
        if args.curves:
            written += write_curve_references(Path(args.fmu_dir), Path(args.out) / "transmissibility",
                                              args.overwrite)
    except FileExistsError as exc:
        raise UsageError(f"references: {exc}") from None
    for w in written:
        print(w)
    return 0


# ---------------------------------------------------------------- transmissibility curves

CURVE_DIR = REFERENCE_DIR / "transmissibility"
CURVE_RTOL = 1e-6  # relative to |T| at each frequency; phase: CURVE_RTOL radians
MONOLITHIC_CURVE = ("monolithic", "multisine", (0.1, 100.0, 200))
STITCHED_CURVE = ("stitched", "stepped-sine", (0.5, 20.0, 8))


def curves(fmu_dir: Path = FMU_DIR, only=None) -> list:
    """(mount, assembly, method, frequency grid) of every reference curve: each mount of
    the catalogue (mountfmi.mounts) with a quarter-car FMU as a monolithic multisine, then
    each with a force element as a stitched stepped sine (`only`: these mounts)."""
    from . import mounts
    cat = mounts.catalogue(fmu_dir)
    pick = [m for m in cat if only is None or m.name in only]
    return ([(m.name, *MONOLITHIC_CURVE) for m in pick if m.quarter_car]
            + [(m.name, *STITCHED_CURVE) for m in pick
               if m.force_element and cat.roles.get("body") and cat.roles.get("baseExcitation")])


def _curve_name(mount, assembly, method) -> str:
    return f"{mount}_{assembly}_{method}.csv"


def curve(mount, assembly, method, grid, fmu_dir: Path = FMU_DIR, params=None):
    """(frequency_hz, complex T) of one reference experiment, run now."""
    from .experiment import transmissibility

    f = np.logspace(np.log10(grid[0]), np.log10(grid[1]), grid[2])
    res = transmissibility(mount, f, params=params, method=method, assembly=assembly,
                           fmu_dir=fmu_dir)
    return np.asarray(res.frequency_hz), np.asarray(res.response)


def write_curve_references(fmu_dir: Path = FMU_DIR, out: Path = CURVE_DIR,
                           overwrite: bool = False, mounts=None) -> list[Path]:
    """Run the reference curves (`curves`, of the `mounts` named, default all) and write
    them; refuses to overwrite unless asked."""
    out = Path(out)
    todo = curves(fmu_dir, mounts)
    existing = [c for c in todo if (out / _curve_name(*c[:3])).exists()]
    if existing and not overwrite:
        raise FileExistsError(f"transmissibility references exist in {out}; pass --overwrite "
                              "to regenerate them")
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for mount, assembly, method, grid in todo:
        f, T = curve(mount, assembly, method, grid, fmu_dir)
        data = np.zeros(f.size, dtype=[("frequency_hz", float), ("real", float), ("imag", float)])
        data["frequency_hz"], data["real"], data["imag"] = f, T.real, T.imag
        path = out / _curve_name(mount, assembly, method)
        _atomic_csv(path, data)
        written.append(path)
    return written


def compare_curve(mount, assembly, method, grid, fmu_dir: Path = FMU_DIR, params=None,
                  ref_dir: Path = CURVE_DIR, rtol: float = CURVE_RTOL) -> list[str]:
    """Where the curve run now leaves the tube around its reference (empty: inside)."""
    path = Path(ref_dir) / _curve_name(mount, assembly, method)
    if not path.is_file():
        raise FileNotFoundError(f"no reference {path}; create it with `python -m mountfmi "
                                "build` (or `python -m mountfmi references --curves`)")
    ref = read_csv(str(path))
    f, T = curve(mount, assembly, method, grid, fmu_dir, params)
    T_ref = ref["real"] + 1j * ref["imag"]
    if f.shape != ref["frequency_hz"].shape or not np.allclose(f, ref["frequency_hz"], rtol=1e-12):
        return [f"{mount}/{assembly}/{method}: the frequency grid changed"]
    err = np.abs(T / T_ref - 1)
    bad = np.flatnonzero(~(err <= rtol))
    return [f"{mount}/{assembly}/{method}: T at {f[k]:.4g} Hz is {err[k]:.3g} from its reference "
            f"(allowed {rtol:g})" for k in bad[:5]]


def write_build_references(fmu_dir: Path, identifiers, log=print) -> list[Path]:
    """What `python -m mountfmi build` does after building FMUs into the checked-in
    folder: the references of every FMI 2 FMU it built (overwritten: they follow the
    model), and the reference curves of every mount whose force element or quarter car
    was among them."""
    from . import mounts
    identifiers = [i for i in identifiers if (Path(fmu_dir) / f"{i}.fmu").is_file()]
    written = write_references(Path(fmu_dir), REFERENCE_DIR, overwrite=True,
                               names=identifiers) if identifiers else []
    built = set(identifiers)
    cat = mounts.catalogue(fmu_dir)
    touched = [m.name for m in cat if {m.force_element, m.quarter_car} & built]
    if touched:
        written += write_curve_references(Path(fmu_dir), CURVE_DIR, overwrite=True,
                                          mounts=touched)
    log(f"{len(written)} regression references written to {REFERENCE_DIR}")
    return written
