"""The FMUs with their reference results in the FMI cross-check folder layout.

    DIR/fmus/2.0/<cs|me>/linux64/MountFMI/<version>/<Model>/
        <Model>.fmu  <Model>_ref.csv  <Model>_in.csv (if it has inputs)  <Model>_ref.opt
        ReadMe.md

(rules: modelica/fmi-cross-check, FMI-CROSS-CHECK-RULES.md, version 4.1, sections 9.1.4
and 9.1.5).  The reference data are the regression references of `mountfmi.tools.regression`
(tests/regression/references/, made with fmpy.simulate_fmu, Co-Simulation, rtol 1e-10);
the same FMU and references go into cs/ and me/, since every MountFMI FMU has both
interfaces.  With `--fmi 3` the FMI 3 variants (fmus/fmi3/) are written to
DIR/fmus/3.0/<cs|me>/x86_64-linux/... as well; fmpy's validator (fmpy.cross_check.
validate_vendor_repo) only checks 1.0 and 2.0, so those are validated here with the same
per-FMU checks.

`python -m mountfmi export-crosscheck DIR` writes the tree and validates it with
`fmpy.cross_check.validate_vendor_repo.validate_repo`; exit code 1 if it finds problems.
"""
from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path

import fmpy

from .. import __version__, data
from . import regression

__all__ = ["TOOL_NAME", "tool_version", "export_crosscheck", "validate", "register_cli",
           "CrossCheckExport"]

TOOL_NAME = "MountFMI"
FMU_DIR = data.fmu_dir()
PLATFORMS = {"2.0": fmpy.platform, "3.0": fmpy.platform_tuple}  # linux64 / x86_64-linux


def tool_version() -> str:
    """The exporting tool's version: the package's one version string."""
    return __version__


@dataclasses.dataclass
class CrossCheckExport:
    root: Path
    model_dirs: list[Path]
    skipped: dict[str, str]  # model -> why

    def __str__(self):
        return f"{len(self.model_dirs)} model folders in {self.root / 'fmus'}"


_README = """# {model} ({fmi} {kind}, {platform})

Exported by {tool} {version}, the MountFMI project's own Modelica-to-FMU exporter (pymoca
front end, CasADi code generation, the project's C runtime, gcc).  FMI {fmi} with
Co-Simulation and Model Exchange in one FMU; the same FMU and references are in the cs/
and me/ folders.

{description}

Reference results `{model}_ref.csv`: fmpy {fmpy_version} `simulate_fmu`, Co-Simulation,
start 0 s, stop {stop} s, output interval {step} s, relative tolerance 1e-10 (the FMU's own
Dormand-Prince 5(4) integrator){inputs}.  The CI of the project checks every rebuilt FMU
against these data with |y - y_ref| <= 1e-6 (max y_ref - min y_ref) + 1e-14 at every sample.

Interface: positions in m, velocities in m/s, forces in N, all positive in the +s
(upward) direction.  Velocity inputs are the time derivatives of the position inputs
(v_a = der(s_a), v_b = der(s_b), v_base = der(s_base)); `{model}_in.csv` drives them
consistently.
"""


def _model_dirs(root: Path, fmi: str, model: str) -> list[Path]:
    return [root / "fmus" / fmi / kind / PLATFORMS[fmi] / TOOL_NAME / tool_version() / model
            for kind in ("cs", "me")]


def export_crosscheck(root, fmu_dir=FMU_DIR, ref_dir=regression.REFERENCE_DIR,
                      fmi_versions=(2,), models: list[str] | None = None) -> CrossCheckExport:
    """Write the cross-check tree under `root` for every FMU that has a reference."""
    root, fmu_dir, ref_dir = Path(root), Path(fmu_dir), Path(ref_dir)
    out, skipped = [], {}
    for v in fmi_versions:
        fmi = f"{v}.0"
        src_dir = fmu_dir / "fmi3" if v == 3 else fmu_dir
        paths = sorted(src_dir.glob("*.fmu"))
        if models:
            paths = [p for p in paths if p.stem in models]
        for fmu in paths:
            model = fmu.stem
            ref = ref_dir / f"{model}_ref.csv"
            opt = ref_dir / f"{model}_ref.opt"
            if not (ref.is_file() and opt.is_file()):
                skipped[f"{fmi}/{model}"] = (f"no reference {ref.name}/{opt.name} in {ref_dir} "
                                             "(create it with `python -m mountfmi references`)")
                continue
            md = fmpy.read_model_description(str(fmu))
            has_inputs = any(var.causality == "input" for var in md.modelVariables)
            inp = ref_dir / f"{model}_in.csv"
            if has_inputs and not inp.is_file():
                skipped[f"{fmi}/{model}"] = f"{model} has inputs but {inp} is missing"
                continue
            opts = dict(line.split(",", 1) for line in opt.read_text().splitlines() if "," in line)
            for d, kind in zip(_model_dirs(root, fmi, model), ("cs", "me")):
                d.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(fmu, d / f"{model}.fmu")
                shutil.copyfile(ref, d / f"{model}_ref.csv")
                shutil.copyfile(opt, d / f"{model}_ref.opt")
                if has_inputs:
                    shutil.copyfile(inp, d / f"{model}_in.csv")
                (d / "ReadMe.md").write_text(_README.format(
                    model=model, fmi=fmi, kind=kind.upper(), platform=PLATFORMS[fmi],
                    tool=TOOL_NAME, version=tool_version(), description=md.description or "",
                    fmpy_version=fmpy.__version__, stop=opts.get("StopTime", "").strip(),
                    step=opts.get("StepSize", "").strip(),
                    inputs=(f", inputs from `{model}_in.csv` (linear interpolation)"
                            if has_inputs else "")))
                out.append(d)
    return CrossCheckExport(root, out, skipped)


def validate(root) -> list[str]:
    """Problems found by fmpy's vendor-repository validator (FMI 1.0/2.0 folders), plus
    the same per-FMU checks for the 3.0 folders, which that validator skips."""
    from fmpy.cross_check.validate_vendor_repo import validate_repo, validate_test_fmu

    root = Path(root)
    _, _, problems = validate_repo(str(root))
    for d in sorted((root / "fmus" / "3.0").glob("*/*/*/*/*")):
        if d.is_dir():
            problems += validate_test_fmu(str(d))
    return problems


def register_cli(sub):
    from ..cli import VERBS
    p = sub.add_parser("export-crosscheck",
                       help=VERBS["export-crosscheck"].help,
                       description="Write DIR/fmus/2.0/<cs|me>/linux64/MountFMI/<version>/<Model>/ "
                                   "(FMU, _ref.csv, _in.csv, _ref.opt, ReadMe.md) from fmus/ and "
                                   "tests/regression/references/, then validate it with fmpy's "
                                   "vendor-repository validator. Example: python -m mountfmi "
                                   "export-crosscheck /tmp/xc")
    p.add_argument("dir", help="root of the vendor repository tree to write")
    p.add_argument("models", nargs="*", help="FMU names (default: every FMU with a reference)")
    p.add_argument("--fmu-dir", default=str(FMU_DIR), help="folder of the FMI 2 FMUs (FMI 3: its fmi3/)")
    p.add_argument("--ref-dir", default=str(regression.REFERENCE_DIR), help="reference folder")
    p.add_argument("--fmi", default="2", help="FMI versions: 2 (default), 3, '2,3' or 'all'")
    p.set_defaults(func=_cmd)


def _cmd(args) -> int:
    import sys

    from ..cli import UsageError
    from ..export.package import parse_fmi_versions

    try:
        versions = parse_fmi_versions(args.fmi)
    except ValueError as exc:
        raise UsageError(f"export-crosscheck: --fmi: {exc}") from None
    fmu_dir, ref_dir = Path(args.fmu_dir), Path(args.ref_dir)
    if not fmu_dir.is_dir():
        raise UsageError(f"export-crosscheck: --fmu-dir {fmu_dir} is not a folder")
    if not ref_dir.is_dir():
        raise UsageError(f"export-crosscheck: --ref-dir {ref_dir} is not a folder")
    if 3 in versions and not (fmu_dir / "fmi3").is_dir():
        raise UsageError(f"export-crosscheck: --fmi 3 needs {fmu_dir / 'fmi3'} (build it with "
                         "`python -m mountfmi build --fmi 3`)")
    from ..cli import check_out_dir
    check_out_dir(args.dir, "export-crosscheck", "DIR")
    res = export_crosscheck(args.dir, fmu_dir, ref_dir, versions, args.models or None)
    for k, why in res.skipped.items():
        print(f"skipped {k}: {why}", file=sys.stderr)
    print(res)
    if not res.model_dirs:
        print("nothing written", file=sys.stderr)
        return 1
    problems = validate(args.dir)
    for p in problems:
        print(p, file=sys.stderr)
    print("cross-check validation: " + ("no problems" if not problems else f"{len(problems)} problem(s)"))
    return 1 if problems else 0
