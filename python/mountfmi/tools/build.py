"""The `build` verb: the FMUs from the Modelica library, and what follows from them.

`python -m mountfmi build` runs the exporter (mountfmi.export.package: FMI 2 and 3, every
platform, fmus/manifest.json -- the catalogue of mounts) and, when it builds into the
checked-in fmus/, regenerates the regression references of the FMUs it built
(mountfmi.tools.regression: tests/regression/references/, and the reference transmissibility
curves of their mounts), so that adding a mount is: write the .mo classes, run this.
The exporter itself knows nothing of the harness; this verb orchestrates the two.
"""
from __future__ import annotations

import sys

__all__ = ["register_cli"]


def _usage():
    from ..cli import UsageError
    return UsageError


def _failed():
    from ..cli import ComputationError
    return ComputationError


def register_cli(sub):
    from ..cli import VERBS
    p = sub.add_parser("build", help=VERBS["build"].help,
                       description="Regenerate the FMUs in fmus/ (FMI 2) and fmus/fmi3/ (FMI 3) from "
                                   "modelica/MountFMI (pymoca -> index reduction -> CasADi C -> zig cc for "
                                   "every platform -> .fmu), and fmus/manifest.json, the catalogue of mounts "
                                   "read from the classes' __MountFMI(mount=..., role=...) declarations "
                                   "with the exact transfer function of every linear force element and "
                                   "quarter car. A bad declaration is a build error naming the class. "
                                   "Into fmus/ (the default --out) it also regenerates the "
                                   "regression references of the FMUs it built "
                                   "(tests/regression/references/, and the reference curves "
                                   "of their mounts). Mounts now: "
                                   f"{_mount_list()}. "
                                   "Example: python -m mountfmi build SeriesMount --out /tmp/fmus")
    p.add_argument("models", nargs="*", help="model names (default: every class of MountFMI.FMUs)")
    p.add_argument("--list", action="store_true",
                   help="list the exportable models with their catalogue declaration (mount, role) and exit")
    p.add_argument("--check", action="store_true",
                   help="do not write: check that the FMUs in --out (and in --out/fmi3/ when "
                        "that folder exists) are fresh (CI's check)")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output folder (default: in a checkout its fmus/, the checked-in FMUs, "
                        "whose regression references are then regenerated too; from an installed "
                        "package ./fmus; with --check the project's own FMUs). "
                        "Example: --out /tmp/fmus")
    p.add_argument("--library", default=None, metavar="DIR",
                   help="Modelica library folder (default: the project's modelica/MountFMI, "
                        "which an installed package carries)")
    p.add_argument("--no-references", action="store_true",
                   help="do not regenerate the regression references after a build into fmus/")
    p.add_argument("--tool", choices=["mountfmi", "omc"], default="mountfmi",
                   help="exporter: the project's own (default) or OpenModelica through OMPython")
    p.add_argument("--fmi", default=None, metavar="VERSIONS",
                   help="FMI versions to build: 2 (into OUT/), 3 (into OUT/fmi3/), '2,3' or 'all' "
                        "(both, from one front-end pass; the default, except with --tool omc: 2)")
    p.add_argument("--platforms", default="all", metavar="NAMES",
                   help="binaries to build, comma-separated FMI platform folders: linux64, win64, "
                        "darwin64 (universal x86_64 + arm64), x86_64-linux, aarch64-linux, "
                        "x86_64-windows, x86_64-darwin, aarch64-darwin, 'host' (this machine) or "
                        "'all' (default); an FMI 2 name also selects its FMI 3 twin. "
                        "Example: --platforms host")
    p.set_defaults(func=_cmd_build)


def _mount_list() -> str:
    from .. import mounts
    return mounts.help_list()


def _cmd_build(args) -> int:
    from pathlib import Path

    from .. import data
    from ..export import package

    library = Path(args.library) if args.library else package.DEFAULT_LIBRARY
    out = Path(args.out) if args.out else (package.DEFAULT_OUT if args.check
                                           else data.default_build_out())
    if not (library / "package.mo").is_file():
        raise _usage()(f"build: --library {library} is not a Modelica package folder")
    try:
        versions = package.parse_fmi_versions(
            args.fmi if args.fmi is not None else ("2" if args.tool == "omc" else "2,3"))
    except ValueError as exc:
        raise _usage()(f"build: --fmi: {exc}") from None
    from ..export import toolchain
    try:
        platforms = toolchain.parse_platforms(args.platforms)
    except ValueError as exc:
        raise _usage()(f"build: --platforms: {exc}") from None
    if args.tool == "omc" and versions != (2,):
        raise _usage()("build: --tool omc exports FMI 2 only; drop --fmi or use --fmi 2")
    if args.tool == "omc":
        from ..export import omc
        return omc.build_with_omc(library, out, args.models)
    if args.check:
        _check_archives(out, args.models, versions)
        try:
            problems = package.check_fresh(out, library, models=args.models or None)
        except package.BuildError as exc:
            raise _usage()(f"build: {exc}") from None
        for p in problems:
            print(p, file=sys.stderr)
        print("FMUs are fresh" if not problems else f"stale: {len(problems)} problem(s), each with the command that fixes it")
        return 1 if problems else 0
    if args.list:
        from ..export import frontend
        tree = frontend.load_library(library)
        try:
            cat = package.read_catalogue(tree)
        except package.BuildError as exc:
            raise _failed()(str(exc)) from None
        for n in package.list_models(tree):
            d = cat.get(n)
            what = "-" if d is None else (f"{d.mount}/{d.role}" if d.mount else d.role)
            print(f"{n.rsplit('.', 1)[-1]:28s} {what:28s} {n}")
        return 0

    from ..cli import check_out_dir
    check_out_dir(out, "build")

    def report(res):
        ident = res.identifier if res.fmi_version == 2 else f"{res.identifier} (FMI 3)"
        print(f"{ident:28s} {res.seconds:5.2f} s  states: {', '.join(res.states) or '-'}")

    try:
        results = package.build_all(library, out, args.models or None, progress=report,
                                    fmi_version=versions, platforms=platforms)
    except toolchain.ToolchainError as exc:
        raise _usage()(f"build: {exc}") from None
    except package.BuildError as exc:
        if "unknown model" in str(exc):
            raise _usage()(f"build: {exc}") from None
        raise _failed()(str(exc)) from None
    where = f"{out}" if versions == (2,) else (f"{out / package.FMI3_SUBDIR}" if versions == (3,)
                                               else f"{out} (FMI 3 in {out / package.FMI3_SUBDIR})")
    print(f"{len(results)} FMUs written to {where}")
    if (2 in versions and not args.no_references and data.checkout() is not None
            and _same(out, package.DEFAULT_OUT)):
        # the checked-in FMUs: their references follow them (CI compares against these)
        from . import regression
        built = [r.identifier for r in results if r.fmi_version == 2]
        try:
            regression.write_build_references(out, built)
        except Exception as exc:   # the FMUs are written; say what is missing, fail
            raise _failed()(
                f"the regression references were not written: "
                f"{str(exc).splitlines()[0] if str(exc) else type(exc).__name__}; run "
                "`python -m mountfmi references --overwrite --curves`") from None
    return 0


def _check_archives(out, models, versions) -> None:
    """A damaged FMU in --out (truncated, bit-flipped, refused by mountfmi.fmu's checks)
    is bad input, not a stale build: one line naming it, exit 2 (fmu.FMUError)."""
    from pathlib import Path

    from .. import fmu
    from ..export import package
    for v in versions:
        folder = Path(out) / package.FMI3_SUBDIR if v == 3 else Path(out)
        paths = ([folder / f"{m.rsplit('.', 1)[-1]}.fmu" for m in models] if models
                 else sorted(folder.glob("*.fmu")))
        for p in paths:
            if p.is_file():
                try:
                    fmu.check_archive(p)
                except fmu.FMUError as exc:
                    raise fmu.FMUError(f"{p}: {exc}; rebuild it: python -m mountfmi build "
                                       f"{p.stem}{' --fmi 3' if v == 3 else ''}"
                                       + (f" --out {out}" if not _same(out, package.DEFAULT_OUT) else "")
                                       ) from None


def _same(a, b) -> bool:
    from pathlib import Path
    try:
        return Path(a).resolve() == Path(b).resolve()
    except OSError:
        return False
