"""Reference results for every FMU in the FMI cross-check layout, and the tolerance tube
that CI compares new results against.

Per model `<Model>_in.csv` (inputs, where it has any), `<Model>_ref.csv` (outputs) and
`<Model>_ref.opt` (StartTime, StopTime, StepSize, RelTol), simulated with fmpy's own
`simulate_fmu` so any FMI tool can reproduce them.  `compare` runs an FMU on the inputs
and options of the reference files themselves (not on this module's constants), so a
reference folder stands on its own, as `python -m mountfmi regress` needs.  The tube is
|y - y_ref| <= RTOL * (max y_ref - min y_ref) + ATOL at every sample: tight enough that
K one percent off fails, loose enough for another compiler's round-off.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import fmpy
import numpy as np
from fmpy.util import read_csv, read_ref_opt_file, validate_result, write_csv

from .. import data

__all__ = ["REFERENCE_DIR", "RTOL", "ATOL", "inputs_for", "simulate", "write_references",
           "compare", "Deviation", "Reference", "read_reference", "undriven_inputs", "deviations", "plot", "register_cli", "curves", "curve", "write_curve_references",
           "compare_curve", "write_build_references"]

REFERENCE_DIR = data.reference_dir()
FMU_DIR = data.fmu_dir()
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


@dataclasses.dataclass
class Reference:
    """One model's cross-check reference: what to feed it, how to run it, what to expect."""
    model: str
    result: np.ndarray           # <Model>_ref.csv: time and the expected outputs
    inputs: np.ndarray | None    # <Model>_in.csv (None when the model has no inputs)
    options: dict                # <Model>_ref.opt: StartTime, StopTime, StepSize, RelTol


def read_reference(model: str, ref_dir: Path = REFERENCE_DIR) -> Reference:
    """The reference files of `model` in `ref_dir`: FileNotFoundError when _ref.csv or
    _ref.opt is missing, ValueError (naming the file) when one cannot be read."""
    ref_dir = Path(ref_dir)
    ref_path, opt_path, in_path = (ref_dir / f"{model}{s}" for s in ("_ref.csv", "_ref.opt", "_in.csv"))
    for path in (ref_path, opt_path):
        if not path.is_file():
            raise FileNotFoundError(f"no reference {path}; create it with "
                                    "`python -m mountfmi references`")
    data = {}
    for path in (ref_path, in_path):
        if path.is_file():
            try:
                data[path] = read_csv(str(path))
                if not data[path].dtype.names or data[path].dtype.names[0] != "time":
                    raise ValueError("the first column is not time")
            except Exception as exc:  # noqa: BLE001 - read_csv raises whatever numpy does
                raise ValueError(f"{path} is not a cross-check CSV file: "
                                 f"{(str(exc).splitlines() or [type(exc).__name__])[0]}") from None
    try:
        options = read_ref_opt_file(str(opt_path))
    except Exception as exc:  # noqa: BLE001 - fmpy raises a bare Exception
        raise ValueError(f"{opt_path} is not a cross-check options file: {exc}") from None
    return Reference(model, data[ref_path], data.get(in_path), options)


def undriven_inputs(md, reference: Reference) -> list[str]:
    """The inputs of the model `md` that the reference's _in.csv has no column for."""
    have = reference.inputs.dtype.names if reference.inputs is not None else ()
    return [v.name for v in md.modelVariables if v.causality == "input" and v.name not in have]


def simulate(fmu_path: Path, start_values: dict | None = None,
             reference: Reference | None = None) -> tuple[np.ndarray, np.ndarray | None]:
    """(result, inputs) of fmpy's simulate_fmu: with `reference`, on its inputs and
    options; without, on this module's test inputs (what the references are made from)."""
    md = fmpy.read_model_description(str(fmu_path))
    if reference is None:
        t = np.round(np.arange(0.0, STOP + STEP / 2, STEP), 12)
        sig, start, stop, step, rtol = inputs_for(md, t), 0.0, STOP, STEP, 1e-10
    else:
        missing = undriven_inputs(md, reference)
        if missing:
            raise ValueError(f"{reference.model}_in.csv does not drive the input(s) "
                             f"{', '.join(missing)} of {Path(fmu_path).name}")
        o = reference.options
        sig, start, stop, step, rtol = (reference.inputs, o["StartTime"], o["StopTime"],
                                        o["StepSize"], o["RelTol"])
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    res = fmpy.simulate_fmu(str(fmu_path), start_time=start, stop_time=stop, output_interval=step,
                            relative_tolerance=rtol, input=sig, output=outputs,
                            start_values=start_values or {})
    return res, sig


def _atomic_csv(path: Path, data: np.ndarray) -> None:
    from ..atomic import atomic_path   # a failure names `path`, not the temporary file
    with atomic_path(path) as tmp:
        write_csv(str(tmp), data)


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
        from ..atomic import atomic_path
        with atomic_path(ref_dir / f"{p.stem}_ref.opt") as tmp:
            Path(tmp).write_text(
                f"StartTime, 0.0\nStopTime, {STOP}\nStepSize, {STEP}\nRelTol, 1e-10\n")
        written.append(ref_dir / f"{p.stem}_ref.csv")
    return written


@dataclasses.dataclass
class Deviation:
    variable: str
    time: float       # where the deviation is largest (nan: no comparable result)
    deviation: float
    allowed: float

    def __str__(self):
        if np.isnan(self.time):
            return f"{self.variable} is missing from the result or has another length"
        return (f"{self.variable} left the tolerance tube at t = {self.time:.4g} s by "
                f"{self.deviation:.3g} (allowed {self.allowed:.3g})")


def deviations(res: np.ndarray, ref: np.ndarray, rtol: float = RTOL,
               atol: float = ATOL) -> list[Deviation]:
    """Every reference variable of `res` outside the tube (at its worst sample)."""
    out = []
    for name in ref.dtype.names[1:]:
        y_ref = ref[name]
        if name not in (res.dtype.names or ()) or res[name].shape != y_ref.shape:
            out.append(Deviation(name, float("nan"), float("inf"), 0.0))
            continue
        allowed = rtol * (y_ref.max() - y_ref.min()) + atol
        err = np.abs(res[name] - y_ref)
        k = int(np.argmax(err))
        if not err[k] <= allowed:
            out.append(Deviation(name, float(ref["time"][k]), float(err[k]), allowed))
    return out


def compare(fmu_path: Path, ref_dir: Path = REFERENCE_DIR, start_values: dict | None = None,
            plot_dir: Path | None = None, rtol: float = RTOL, atol: float = ATOL,
            model: str | None = None, plot_name: str | None = None):
    """(deviations, fmpy_rel_out): empty deviations means the result is inside the tube.

    The FMU (a file or an extracted folder) runs on the inputs and options of the
    reference of `model` (default: the file's stem) in `ref_dir`; outside the tube, a
    figure `<plot_name or model>_regression.png` goes into `plot_dir`."""
    fmu_path = Path(fmu_path)
    ref = read_reference(model or fmu_path.stem, ref_dir)
    res, _ = simulate(fmu_path, start_values, ref)
    found = deviations(res, ref.result, rtol, atol)
    rel_out = validate_result(res, ref.result)
    if found and plot_dir is not None:
        plot(ref.model, ref.result, res, found, Path(plot_dir) / f"{plot_name or ref.model}_regression.png")
    return found, rel_out


def plot(model: str, ref, res, found: list[Deviation], path: Path) -> Path:
    """For each variable out of the tube: result over reference and tube, and the
    deviation against the allowed band (the tube is too thin to see on the signal)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..plots import save_figure

    found = [d for d in found if not np.isnan(d.time)]
    if not found:
        return path
    t = ref["time"]
    fig, axes = plt.subplots(2 * len(found), 1, figsize=(8, 4.4 * len(found)), squeeze=False,
                             sharex=True)
    for i, d in enumerate(found):
        y_ref, y = ref[d.variable], res[d.variable]
        ax, ax_err = axes[2 * i, 0], axes[2 * i + 1, 0]
        ax.fill_between(t, y_ref - d.allowed, y_ref + d.allowed, color="0.75", label="tube")
        ax.plot(t, y_ref, "k-", lw=1, label="reference")
        ax.plot(res["time"], y, "r--", lw=1, label="result")
        ax.set_ylabel(d.variable)
        ax.legend(loc="upper right")
        ax_err.axhspan(-d.allowed, d.allowed, color="0.75", label="tube")
        ax_err.plot(t, y - y_ref, "r-", lw=1, label="result - reference")
        k = int(np.argmax(np.abs(y - y_ref)))
        ax_err.plot([t[k]], [y[k] - y_ref[k]], "ko", ms=4)
        ax_err.set_ylabel(f"{d.variable} error")
        ax_err.legend(loc="upper right")
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(f"{model}: result, reference and tolerance tube")
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    save_figure(fig, path, dpi=90, mkdir=True)       # a *_regression.png
    plt.close(fig)
    return Path(path)


def register_cli(sub):
    from ..cli import VERBS
    from .. import mounts
    p = sub.add_parser("references", help=VERBS["references"].help,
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
    from ..cli import UsageError

    if not Path(args.fmu_dir).is_dir():
        raise UsageError(f"references: --fmu-dir {args.fmu_dir} is not a folder")
    from ..cli import check_out_dir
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
    from .. import mounts
    cat = mounts.catalogue(fmu_dir)
    pick = [m for m in cat if only is None or m.name in only]
    return ([(m.name, *MONOLITHIC_CURVE) for m in pick if m.quarter_car]
            + [(m.name, *STITCHED_CURVE) for m in pick
               if m.force_element and cat.roles.get("body") and cat.roles.get("baseExcitation")])


def _curve_name(mount, assembly, method) -> str:
    return f"{mount}_{assembly}_{method}.csv"


def curve(mount, assembly, method, grid, fmu_dir: Path = FMU_DIR, params=None):
    """(frequency_hz, complex T) of one reference experiment, run now."""
    from ..experiment import transmissibility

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
    from .. import mounts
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
