"""Build FMUs: flatten -> reduce -> generate -> zig cc per platform -> deterministic zip,
plus the manifest.

An FMU's bytes depend only on the `.mo` sources, the exporter and the pinned compiler
(toolchain.py): entries are sorted, timestamps fixed, binaries stripped and built for
explicit targets, and the GUID is a content hash (codegen.py).  The manifest
`fmus/manifest.json` records, per FMU, the hashes it was built from, so CI can tell a
stale FMU from a fresh one without a Modelica tool, and rebuilding gives the same bytes.

The manifest is also the catalogue of mounts (catalogue.py: the `__MountFMI(mount=...,
role=...)` declarations of the library) with, per linear force element and quarter car,
its exact transfer function (transfer.py):

    "models" / "fmi3_models": {<identifier>: {..., "catalogue": {"mount": "series",
        "role": "forceElement"} | null, "linear": true | false | null,
        "transfer": {"of", "variable", "definition", "parameters", "numerator",
                     "denominator"} | null}}
    "mounts": {<short name>: {"description": ..., "forceElement": <identifier> | null,
               "quarterCar": ..., "twoMassQuarterCar": ..., "rig": ...}}
    "roles": {"body": <identifier> | null, "baseExcitation": <identifier> | null}
    "sources": {<signal>: <identifier>}  (the baseExcitation sources by `signal=`:
               sine, multisine, random, logChirp, linearChirp, pulse)

`linear` is null for classes outside the catalogue and for roles that carry no transfer
function (twoMassQuarterCar, rig, body, baseExcitation); `transfer` is null unless linear.
"""
from __future__ import annotations

import atexit
import concurrent.futures
import contextlib
import dataclasses
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import zipfile
from pathlib import Path

import casadi
import fmpy
import pymoca

from .. import data
from ..atomic import write_zip
from . import catalogue, codegen, docpage, frontend, metadata, structure, toolchain, transfer

__all__ = ["BuildError", "BuildResult", "build_fmu", "build_all", "list_models", "read_catalogue",
           "library_hash", "exporter_hash", "RUNTIME_DIR", "DEFAULT_LIBRARY",
           "DEFAULT_PACKAGE", "fmu_sources", "FMI3_SUBDIR", "parse_fmi_versions"]

RUNTIME_DIR = data.package_file("export/runtime")
FMPY_HEADERS = Path(fmpy.__file__).parent / "c-code"
DEFAULT_LIBRARY = data.modelica_library()
DEFAULT_OUT = data.fmu_dir()        # the project's FMUs (`build` writes to data.default_build_out())
DEFAULT_PACKAGE = "MountFMI.FMUs"
FMI3_SUBDIR = "fmi3"        # FMI 3 variants live in <out>/fmi3/<Model>.fmu
MANIFEST_KEY3 = "fmi3_models"
_ZIP_METHOD = zipfile.ZIP_STORED   # see _zip
_HEADERS = ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h",
            "fmi3Functions.h", "fmi3FunctionTypes.h", "fmi3PlatformTypes.h")


class BuildError(Exception):
    """A build step failed; the message names the model and the step."""


@dataclasses.dataclass
class BuildResult:
    name: str  # Modelica class
    identifier: str
    path: Path
    guid: str
    seconds: float
    states: list[str]
    sources: dict[str, str]  # file name -> text, as put in sources/
    fmi_version: int = 2
    platforms: tuple[str, ...] = ()  # toolchain target names built into it
    described: dict | None = None  # {"catalogue", "linear", "transfer"} (manifest fields)


def _hash_files(paths: list[Path], root: Path) -> str:
    h = hashlib.sha256()
    for p in sorted(paths):
        h.update(str(p.relative_to(root)).encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()


def library_hash(library: Path = DEFAULT_LIBRARY) -> str:
    library = Path(library)
    return _hash_files([p for p in library.rglob("*") if p.is_file()
                        and p.suffix in (".mo", ".order", ".csv")], library)


def exporter_hash() -> str:
    here = data.package_file("export")
    files = [p for p in here.rglob("*") if p.is_file() and p.suffix in (".py", ".c", ".h")
             and "__pycache__" not in p.parts]
    return _hash_files(files, here)


def _runtime_files() -> dict[str, str]:
    files = {p.name: p.read_text() for p in sorted(RUNTIME_DIR.iterdir())
             if p.suffix in (".c", ".h")}
    for h in _HEADERS:
        files[h] = (FMPY_HEADERS / h).read_text()
    return files


def list_models(tree, package: str = DEFAULT_PACKAGE) -> list[str]:
    """Names of the exportable classes (models/blocks) of `package`, in package order."""
    pkg = frontend.find_class(tree, package)
    return [f"{package}.{n}" for n, c in pkg.classes.items()
            if c.type in ("model", "block") and not getattr(c, "partial", False)]


def parse_fmi_versions(spec) -> tuple[int, ...]:
    """2, 3, "2", "3", "2,3", "all" or an iterable of those -> sorted FMI major versions."""
    if isinstance(spec, int):
        items = [spec]
    elif isinstance(spec, str):
        items = ["2", "3"] if spec.strip().lower() == "all" else [x for x in spec.split(",") if x.strip()]
    else:
        items = list(spec)
    out = set()
    for x in items:
        try:
            v = int(str(x).strip().split(".")[0])
        except ValueError:
            v = None
        if v not in (2, 3):
            raise ValueError(f"FMI version {x!r} is not supported (2, 3, '2,3' or 'all')")
        out.add(v)
    if not out:
        raise ValueError("no FMI version given (2, 3, '2,3' or 'all')")
    return tuple(sorted(out))


def _explicit(name: str, tree) -> structure.ExplicitModel:
    try:
        flat = frontend.flatten(tree, name)
        explicit = structure.reduce(flat)
        if explicit.table:   # shipped as resources/<file>, which users replace
            explicit.table["resources"] = {
                explicit.table["file"]: frontend.resource_text(tree, explicit.table["default"])}
        return explicit
    except frontend.ModelicaError as exc:
        raise BuildError(f"{name}: {exc}") from exc


def read_catalogue(tree, package: str = DEFAULT_PACKAGE) -> catalogue.Catalogue:
    """The checked catalogue declarations of the whole package (BuildError if bad)."""
    try:
        return catalogue.read(tree, package)
    except frontend.ModelicaError as exc:
        raise BuildError(str(exc)) from exc


_UNDESCRIBED = {"catalogue": None, "linear": None, "transfer": None}


def _describe(name: str, explicit: structure.ExplicitModel, cat: catalogue.Catalogue) -> dict:
    """The manifest/modelDescription fields of class `name`: its declaration, checked
    against its role's interface, and (force element, quarter car) its transfer function."""
    decl = cat.get(name)
    if decl is None:
        return dict(_UNDESCRIBED)
    try:
        catalogue.check_interface(decl, explicit, cat)
    except frontend.ModelicaError as exc:
        raise BuildError(str(exc)) from exc
    out = {"catalogue": decl.manifest(), "linear": None, "transfer": None}
    if decl.role in transfer.ROLE_TRANSFER:
        try:
            d = transfer.derive(explicit, decl.role)
        except transfer.TransferError as exc:
            raise BuildError(f"{name} (__MountFMI(role=\"{decl.role}\")): {exc}") from exc
        out["linear"], out["transfer"] = d.linear, d.transfer
    return out


def _generate(explicit: structure.ExplicitModel, identifier: str, runtime: dict[str, str],
              runtime_digest: str, fmi_version: int, described: dict | None,
              about: metadata.About):
    attrs = about.attributes()
    if fmi_version == 2:
        c_sources = ["model.c"] + sorted(k for k in runtime if k.endswith(".c"))
        gen = codegen.generate(explicit, identifier, c_sources, attrs, runtime_digest, described)
        return gen, {"model.c": gen.model_c, **runtime,
                     "CMakeLists.txt": cmakelists(identifier, c_sources, 2)}
    # FMI 3: the same runtime without the FMI 2 glue and headers, plus buildDescription.xml
    files3 = {k: v for k, v in runtime.items() if not k.startswith("fmi2")}
    c_sources = ["model.c"] + sorted(k for k in files3 if k.endswith(".c"))
    gen = codegen.generate3(explicit, identifier, c_sources, attrs, runtime_digest, described)
    return gen, {"model.c": gen.model_c, **files3, "buildDescription.xml": gen.build_description,
                 "CMakeLists.txt": cmakelists(identifier, c_sources, 3)}


def cmakelists(identifier: str, c_sources: list[str], fmi_version: int) -> str:
    """sources/CMakeLists.txt: builds the FMU's binary anywhere with CMake and installs it
    into the FMU's binaries/<platform>/ folder under the standard's platform name."""
    define = (f"\ntarget_compile_definitions({identifier} PRIVATE {codegen.FMI3_DEFINE})"
              if fmi_version == 3 else "")
    if fmi_version == 3:
        platform = """if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64|x64)$")
  set(_arch x86_64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(_arch aarch64)
else()
  set(_arch ${CMAKE_SYSTEM_PROCESSOR})
endif()
if(CMAKE_OSX_ARCHITECTURES MATCHES ";")
  message(FATAL_ERROR "FMI 3 has one folder per architecture: build each of "
                      "${CMAKE_OSX_ARCHITECTURES} separately")
elseif(CMAKE_OSX_ARCHITECTURES STREQUAL "arm64")
  set(_arch aarch64)
elseif(CMAKE_OSX_ARCHITECTURES STREQUAL "x86_64")
  set(_arch x86_64)
endif()
if(WIN32)
  set(FMI_PLATFORM ${_arch}-windows)
elseif(APPLE)
  set(FMI_PLATFORM ${_arch}-darwin)
else()
  set(FMI_PLATFORM ${_arch}-linux)
endif()"""
    else:
        platform = """if(CMAKE_SIZEOF_VOID_P EQUAL 8)
  set(_bits 64)
else()
  set(_bits 32)
endif()
if(WIN32)
  set(FMI_PLATFORM win${_bits})
elseif(APPLE)
  set(FMI_PLATFORM darwin${_bits})   # CMAKE_OSX_ARCHITECTURES="x86_64;arm64": universal
else()
  set(FMI_PLATFORM linux${_bits})    # FMI 2 names only x86 Linux
endif()"""
    return f"""# Builds the binary of the FMU {identifier} (FMI {fmi_version}) from this folder and
# installs it into the FMU's binaries/<platform>/ folder.  From the unzipped FMU:
#
#   cmake -S sources -B build -DCMAKE_BUILD_TYPE=Release
#   cmake --build build --config Release
#   cmake --install build --config Release --prefix .
#
# Generated by the MountFMI exporter; the shipped binaries are built from the same files
# with the same options by zig cc (C99, hidden symbols, no fused multiply-add).
cmake_minimum_required(VERSION 3.13)
project({identifier} LANGUAGES C)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

add_library({identifier} SHARED {" ".join(c_sources)})
set_target_properties({identifier} PROPERTIES PREFIX "" C_STANDARD 99 C_STANDARD_REQUIRED ON
                      C_EXTENSIONS OFF C_VISIBILITY_PRESET hidden)
target_include_directories({identifier} PRIVATE ${{CMAKE_CURRENT_SOURCE_DIR}})
# CasADi's generated functions stay internal (they are static; this stops dllexport)
target_compile_definitions({identifier} PRIVATE CASADI_SYMBOL_EXPORT=){define}
if(MSVC)
  target_compile_options({identifier} PRIVATE /fp:precise)
else()
  # fused multiply-adds (clang's default on ARM) change results in the last bits
  target_compile_options({identifier} PRIVATE -ffp-contract=off)
endif()
if(UNIX AND NOT APPLE)
  target_link_libraries({identifier} PRIVATE m)
endif()

{platform}
install(TARGETS {identifier} LIBRARY DESTINATION binaries/${{FMI_PLATFORM}}
                RUNTIME DESTINATION binaries/${{FMI_PLATFORM}})
"""


def _runtime_digest(runtime: dict[str, str]) -> str:
    return hashlib.sha256("".join(runtime[k] for k in sorted(runtime)).encode()).hexdigest()


def fmu_sources(name: str, tree, runtime_digest: str | None = None, fmi_version: int = 2) -> tuple[codegen.GeneratedModel, structure.ExplicitModel, dict[str, str]]:
    """Generated sources of one FMU (model.c, runtime, headers; FMI 3: buildDescription.xml)
    and its description."""
    (prep,) = _prepare(name, tree, (fmi_version,))
    return prep[1], prep[2], prep[3]


_OBJECT_CACHE: dict[str, Path] = {}
_OBJECT_LOCK = threading.Lock()
_OBJECT_DIR: Path | None = None


#: entries of the user's object cache kept (the least recently used go beyond it, checked
#: at the first object a process stores)
OBJECT_CACHE_ENTRIES = 4000
_OBJECTS_PRUNED = False


def _object_cache() -> Path | None:
    """The user's cache of compiled objects (`<cache>/objects`, private like every cache
    of native code: mountfmi.cache), or None: MOUNTFMI_OBJECT_CACHE=0, or not usable."""
    if os.environ.get("MOUNTFMI_OBJECT_CACHE", "1") == "0":
        return None
    from .. import cache
    try:
        return cache.owned_dir(cache.cache_home() / "objects")
    except OSError:
        return None


def _cached_object(folder: Path | None, key: str) -> bytes | None:
    """The object stored under `key` if its bytes still have the SHA-256 stored with
    them (a truncated or altered entry is removed and compiled again), else None."""
    if folder is None:
        return None
    from .. import cache
    obj, sha = folder / f"{key}.o", folder / f"{key}.o.sha256"
    try:
        data = cache.read_private(obj)
        ok = cache.sha256_bytes(data) == cache.read_private(sha, limit=128).decode().strip()
    except (OSError, UnicodeDecodeError):
        return None
    if not ok:
        for f in (obj, sha):
            with contextlib.suppress(OSError):
                f.unlink()
        return None
    with contextlib.suppress(OSError):
        os.utime(obj)   # used: the pruning keeps it
    return data


def _store_object(folder: Path | None, key: str, data: bytes) -> None:
    if folder is None:
        return
    from .. import cache
    try:
        cache.write_private(folder / f"{key}.o", data)
        cache.write_private(folder / f"{key}.o.sha256", cache.sha256_bytes(data).encode())
        global _OBJECTS_PRUNED
        if _OBJECTS_PRUNED:   # once per process: not a listing of the folder per compile
            return
        _OBJECTS_PRUNED = True
        objs = list(folder.glob("*.o"))
        if len(objs) > OBJECT_CACHE_ENTRIES:   # the least recently used quarter goes
            objs.sort(key=lambda f: f.stat().st_mtime)
            for f in objs[:len(objs) - OBJECT_CACHE_ENTRIES * 3 // 4]:
                for g in (f, f.with_name(f.name + ".sha256")):
                    with contextlib.suppress(OSError):
                        g.unlink()
    except OSError:
        pass   # a cache that cannot be written only costs compile time


def _object(target: str, flags: list[str], name: str, text: str, src: Path,
            what: str | None = None) -> Path:
    """Compile one C source once per content: once per process (every FMU links the same
    runtime objects; compiling the shared runtime was ~90 % of the build time) and, through
    the user's object cache, once across builds (keyed by zig's version, the target, the
    flags and the text with the headers), so a rebuild compiles only what changed."""
    global _OBJECT_DIR
    key = hashlib.sha256("\0".join([toolchain.ZIGLANG_VERSION, target, *flags, name, text])
                         .encode()).hexdigest()
    with _OBJECT_LOCK:
        if key in _OBJECT_CACHE and _OBJECT_CACHE[key].is_file():
            return _OBJECT_CACHE[key]
        if _OBJECT_DIR is None:
            _OBJECT_DIR = Path(tempfile.mkdtemp(prefix="mountfmi-objects-"))
            atexit.register(shutil.rmtree, _OBJECT_DIR, True)
        obj = _OBJECT_DIR / f"{key[:24]}-{Path(name).stem}.o"
    # compiled outside the lock (threads build other FMUs meanwhile); a race compiles the
    # same bytes twice, and the rename makes the cached file appear whole
    tmp = obj.with_suffix(f".{threading.get_ident()}.tmp.o")
    folder = _object_cache()
    data = _cached_object(folder, key)
    if data is not None:   # the verified bytes, linked from this process's own folder
        tmp.write_bytes(data)
    else:
        try:
            toolchain.compile_object(target, src / name, tmp, flags,
                                     what or f"{name} ({target})")
        except toolchain.CompileError as exc:
            raise BuildError(str(exc)) from None
        _store_object(folder, key, tmp.read_bytes())
    os.replace(tmp, obj)
    with _OBJECT_LOCK:
        _OBJECT_CACHE[key] = obj
    return obj


def _compile(files: dict[str, str], identifier: str, workdir: Path, extra_flags=(),
             fmi_version: int = 2, targets=tuple(toolchain.TARGETS)) -> dict[str, bytes]:
    """The FMU's binaries/ entries, one per platform folder (darwin64: universal)."""
    try:
        return _compile_targets(files, identifier, workdir, extra_flags, fmi_version, targets)
    except toolchain.CompileError as exc:
        raise BuildError(str(exc)) from None


def _compile_targets(files, identifier, workdir, extra_flags, fmi_version, targets):
    src = workdir / "sources"
    src.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        (src / name).write_text(text)
    version_flags = [f"-D{codegen.FMI3_DEFINE}"] if fmi_version == 3 else []
    flags = version_flags + list(extra_flags)
    header_text = "".join(files[h] for h in sorted(files) if h.endswith(".h"))
    built: dict[str, bytes] = {}
    for target in targets:
        objects = []
        for name in sorted(n for n in files if n.endswith(".c")):
            # the model's own code and the shared runtime alike, the headers part of the key
            obj = _object(target, flags, name, files[name] + header_text, src,
                          f"{identifier} ({target})" if name == "model.c" else None)
            objects.append(obj)
        lib = workdir / target / "out" / f"{identifier}{toolchain.TARGETS[target].suffix}"
        built[target] = toolchain.link_shared(target, objects, lib, identifier).read_bytes()
    entries = {}
    for entry, parts in toolchain.binary_entries(identifier, fmi_version, targets).items():
        entries[entry] = (built[parts[0]] if len(parts) == 1
                          else toolchain.universal_macho([built[t] for t in parts]))
    return entries


def _zip(path: Path, entries: dict[str, bytes]) -> None:
    """The FMU's zip: sorted entries, fixed dates and modes, and every entry *stored*
    (not deflated): successive builds then differ in a few bytes where their contents do,
    which git deltas to almost nothing, where deflate's output changes after the first
    changed byte of each entry.  The wheel and the release archive deflate the FMUs again."""
    write_zip(path, entries, method=_ZIP_METHOD)   # atomic: never a half-written FMU


def _resources(explicit: structure.ExplicitModel) -> dict[str, str]:
    """resources/ of the FMU: a table's default data (the runtime reads it there)."""
    return dict(explicit.table["resources"]) if explicit.table else {}


def _entries(gen: codegen.GeneratedModel, explicit: structure.ExplicitModel,
             files: dict[str, str], about: metadata.About, family: dict | None) -> dict[str, bytes]:
    """Every entry of the FMU but its binaries: the modelDescription, the documentation
    page and the licence, resources/ and sources/ (what check_fresh compares without a
    compiler)."""
    try:
        page = docpage.page(gen.model_description, explicit.info, family)
    except docpage.DocumentationError as exc:
        raise BuildError(str(exc)) from None
    return {"modelDescription.xml": gen.model_description.encode(),
            docpage.PAGE_ENTRY: page.encode(),
            metadata.LICENSE_ENTRY: about.license_text.encode(),
            **{f"resources/{k}": v.encode() for k, v in _resources(explicit).items()},
            **{f"sources/{k}": v.encode() for k, v in files.items()}}


def build_fmu(name: str, tree, out_dir: Path, extra_flags=(), fmi_version: int = 2,
              platforms=None) -> BuildResult:
    """Build one FMU from Modelica class `name` into out_dir/<Identifier>.fmu (FMI 2) or
    out_dir/fmi3/<Identifier>.fmu (FMI 3), with binaries for `platforms` (default all)."""
    (prep,) = _prepare(name, tree, (fmi_version,))
    return _finish(prep, _version_dir(out_dir, fmi_version), extra_flags,
                   toolchain.parse_platforms(platforms))


def _version_dir(out_dir: Path, fmi_version: int) -> Path:
    return Path(out_dir) / FMI3_SUBDIR if fmi_version == 3 else Path(out_dir)


def _prepare(name: str, tree, versions=(2,), cat: catalogue.Catalogue | None = None):
    """Front end and catalogue once, then the sources of every requested FMI version:
    [(name, generated, explicit model, files, seconds, described, entries)], `entries`
    the FMU's entries but its binaries (`_entries`)."""
    t0 = time.perf_counter()
    if cat is None:
        cat = read_catalogue(tree, name.rsplit(".", 1)[0])
    runtime = _runtime_files()
    digest = _runtime_digest(runtime)
    identifier = name.rsplit(".", 1)[-1]
    explicit = _explicit(name, tree)
    described = _describe(name, explicit, cat)
    try:
        about = metadata.about()
    except metadata.MetadataError as exc:
        raise BuildError(str(exc)) from None
    decl = cat.get(name)
    family = cat.mounts().get(decl.mount) if decl is not None and decl.mount else None
    t_front = time.perf_counter() - t0
    out = []
    for v in versions:
        t1 = time.perf_counter()
        gen, files = _generate(explicit, identifier, runtime, digest, v, described, about)
        entries = _entries(gen, explicit, files, about, family)
        out.append((name, gen, explicit, files, t_front + time.perf_counter() - t1, described,
                    entries))
    return out


def _finish(prepared, out_dir: Path, extra_flags=(), targets=tuple(toolchain.TARGETS)) -> BuildResult:
    """Compile and zip: the part that runs in parallel (it is subprocess-bound)."""
    name, gen, explicit, files, seconds, described, entries = prepared
    t0 = time.perf_counter()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    if gen.fmi_version == 2:   # FMI 2 has no folder for aarch64 Linux
        targets = tuple(t for t in targets if toolchain.TARGETS[t].fmi2)
    if not targets:
        raise BuildError(f"{gen.model_identifier}: none of the chosen platforms has an FMI "
                         f"{gen.fmi_version} binaries folder")
    with tempfile.TemporaryDirectory(prefix="mountfmi-build-") as tmp:
        binaries = _compile(files, gen.model_identifier, Path(tmp), extra_flags,
                            gen.fmi_version, targets)
        path = out_dir / f"{gen.model_identifier}.fmu"
        _zip(path, {**entries, **binaries})
    left = codegen.platform_math(gen.model_c)
    if left:
        print(f"warning: {gen.model_identifier} calls {', '.join(left)} from the platform's C "
              "library: its results may differ between platforms in the last bits",
              file=sys.stderr)
    return BuildResult(name, gen.model_identifier, path, gen.guid,
                       seconds + time.perf_counter() - t0,
                       [v.name for v in explicit.states], files, gen.fmi_version, targets,
                       described)


def _manifest_entry(res: BuildResult) -> dict:
    return _entry_of(res.path, res.name, res.guid, res.states, res.described)


def generator() -> dict:
    """The tools whose versions decide the FMUs' bytes and the stored transfer functions
    (all pinned in pyproject.toml); the manifest records them and check_fresh compares.
    SymPy is needed to derive them: without it, a ToolchainError naming the package."""
    try:
        import sympy
    except ImportError:
        raise toolchain.ToolchainError(
            "the exporter derives the mounts' transfer functions with SymPy, which is not "
            "installed: pip install sympy==1.14.0 (or pip install -e '.[build]')") from None
    return {"pymoca": pymoca.__version__, "casadi": casadi.__version__,
            "sympy": sympy.__version__, "ziglang": toolchain.ZIGLANG_VERSION}


def built_from(library: Path = DEFAULT_LIBRARY) -> dict:
    """What the FMUs were last built from: the library, the exporter, the package's
    version and its licence (all go into every FMU; one record for the whole folder, so a
    rebuild that leaves the FMUs as they are changes a few lines, and a version bump
    makes the folder stale)."""
    from .. import __version__
    return {"version": __version__, "library_sha256": library_hash(library),
            "exporter_sha256": exporter_hash(),
            "license_sha256": hashlib.sha256(metadata.about().license_text.encode()).hexdigest()}


def _entry_of(path: Path, name: str, guid: str, states: list[str],
              described: dict | None = None) -> dict:
    with zipfile.ZipFile(path) as z:
        md = z.read("modelDescription.xml")
        model_c = z.read("sources/model.c")
        binaries = {n: hashlib.sha256(z.read(n)).hexdigest() for n in sorted(z.namelist())
                    if n.startswith("binaries/")}
    return {"class": name, "guid": guid,
            "model_description_sha256": hashlib.sha256(md).hexdigest(),
            "model_c_sha256": hashlib.sha256(model_c).hexdigest(),
            "binaries_sha256": binaries,
            # libm functions without a deterministic twin (results may then differ by
            # platform in the last bits); empty for every shipped FMU
            "platform_libm": codegen.platform_math(model_c.decode()),
            "states": states, **(described or _UNDESCRIBED)}


def build_all(library: Path = DEFAULT_LIBRARY, out_dir: Path = DEFAULT_OUT,
              names: list[str] | None = None, package: str = DEFAULT_PACKAGE,
              progress=None, jobs: int | None = None, extra_flags=(),
              fmi_version=2, platforms=None) -> list[BuildResult]:
    """Build every FMU of `package` (or `names`), and update out_dir/manifest.json.

    `fmi_version` is 2 (default: out_dir/<Model>.fmu), 3 (out_dir/fmi3/<Model>.fmu) or
    both ((2, 3), "2,3", "all"); both versions come from one front-end pass and share
    model.c's equations and the runtime.  FMI 3 entries go to the manifest's
    "fmi3_models" key.  `platforms` (default all, see toolchain.parse_platforms) chooses
    the binaries."""
    try:
        versions = parse_fmi_versions(fmi_version)
        targets = toolchain.parse_platforms(platforms)
    except ValueError as exc:
        raise BuildError(str(exc)) from None
    toolchain.zig()   # a missing toolchain is one message before any work
    generator()
    tree = frontend.load_library(library)
    cat = read_catalogue(tree, package)   # the whole package, even for one class
    all_names = list_models(tree, package)
    if names:
        wanted = []
        for n in names:
            full = n if "." in n else f"{package}.{n}"
            if full not in all_names:
                raise BuildError(f"unknown model {n!r}; available: "
                                 + ", ".join(a.rsplit('.', 1)[-1] for a in all_names))
            wanted.append(full)
    else:
        wanted = all_names
    results = []
    jobs = jobs or os.cpu_count() or 1
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(_finish, prep, _version_dir(out_dir, prep[1].fmi_version),
                               extra_flags, targets)
                   for n in wanted for prep in _prepare(n, tree, versions, cat)]
        for fut in futures:
            res = fut.result()
            results.append(res)
            if progress:
                progress(res)
    manifest_path = Path(out_dir) / "manifest.json"
    manifest = {"models": {}}
    if manifest_path.is_file():
        try:
            manifest = json.loads(manifest_path.read_text())
        except json.JSONDecodeError:
            pass
    manifest.setdefault("models", {})
    manifest["generator"] = generator()
    manifest["built_from"] = built_from(library)
    for r in results:
        key = MANIFEST_KEY3 if r.fmi_version == 3 else "models"
        entry = _manifest_entry(r)
        if r.fmi_version == 3:
            entry["path"] = f"{FMI3_SUBDIR}/{r.identifier}.fmu"
        manifest.setdefault(key, {})[r.identifier] = entry
    manifest["models"] = dict(sorted(manifest["models"].items()))
    if MANIFEST_KEY3 in manifest:
        manifest[MANIFEST_KEY3] = dict(sorted(manifest[MANIFEST_KEY3].items()))
    manifest["mounts"], manifest["roles"] = cat.mounts(), cat.roles()
    manifest["sources"] = cat.sources()
    order = ("generator", "built_from", "mounts", "roles", "sources", "models", MANIFEST_KEY3)
    manifest = {**{k: manifest[k] for k in order if k in manifest},
                **{k: v for k, v in manifest.items() if k not in order}}
    tmp = manifest_path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(manifest, indent=2, sort_keys=False) + "\n")
    os.replace(tmp, manifest_path)
    return results


def copy_tree(src: Path, dst: Path) -> None:
    shutil.copytree(src, dst, dirs_exist_ok=True)


def check_fresh(fmu_dir: Path = DEFAULT_OUT, library: Path = DEFAULT_LIBRARY,
                compare_binaries: bool = True, models: list[str] | None = None) -> list[str]:
    """Problems that make the checked-in FMUs stale, one line per model (empty: fresh).

    Regenerates every FMU's sources from `library` and compares them byte for byte with
    what is inside the checked-in FMU; with `compare_binaries`, also rebuilds every FMU
    for every platform with the pinned toolchain and compares the files byte for byte
    (the build is reproducible, so any difference is a stale or foreign binary).  The
    FMI 3 variants in fmu_dir/fmi3/ are covered too when that folder exists.  `models`
    limits the check to those classes (FMUs without a class are then not reported).
    """
    fmu_dir = Path(fmu_dir)
    tree = frontend.load_library(library)
    cat = read_catalogue(tree)
    versions = (2, 3) if (fmu_dir / FMI3_SUBDIR).is_dir() else (2,)
    problems = []
    fix = "python -m mountfmi build"

    def fix_for(ident, vs):
        cmds = [f"{fix} {ident}" if v == 2 else f"{fix} --fmi 3 {ident}" for v in vs]
        return " and ".join(f"`{c}`" for c in cmds)

    def rel(ident, v):
        return f"{FMI3_SUBDIR}/{ident}.fmu" if v == 3 else f"{ident}.fmu"

    prepared = []
    entries_now = {}   # (version, identifier) -> what its manifest entry is made of
    all_models = list_models(tree)
    if models:
        wanted = {m if "." in m else f"{DEFAULT_PACKAGE}.{m}" for m in models}
        unknown = sorted(wanted - set(all_models))
        if unknown:
            raise BuildError(f"unknown model {unknown[0].rsplit('.', 1)[-1]!r}; available: "
                             + ", ".join(a.rsplit('.', 1)[-1] for a in all_models))
        models = [m for m in all_models if m in wanted]
    else:
        models = all_models
    for name in models:
        ident = name.rsplit(".", 1)[-1]
        paths = {v: _version_dir(fmu_dir, v) / f"{ident}.fmu" for v in versions}
        missing = [v for v in versions if not paths[v].is_file()]
        if missing:
            where = " and ".join(str(paths[v]) for v in missing)
            problems.append(f"{ident}: no checked-in FMU {where} -- run {fix_for(ident, missing)}")
        present = [v for v in versions if v not in missing]
        if not present:
            continue
        stale = {}
        for prep in _prepare(name, tree, present, cat):
            _, gen, _, _, _, described, expected = prep
            v, path = gen.fmi_version, paths[gen.fmi_version]
            with zipfile.ZipFile(path) as z:
                names = set(z.namelist())
                differ = [e for e, data in expected.items()
                          if e not in names or z.read(e) != data]
            if differ:
                stale[v] = differ
            else:
                prepared.append((prep, path))
                entries_now[(v, ident)] = (path, name, gen.guid,
                                           [x.name for x in prep[2].states], described)
        if stale:   # one line per model, whichever FMI versions are stale
            parts = [f"{rel(ident, v)} is stale: {', '.join(d)} differ" for v, d in stale.items()]
            problems.append("; ".join(parts) + " from what modelica/ and the exporter generate "
                            f"now -- run {fix_for(ident, list(stale))}")
    known = {n.rsplit(".", 1)[-1] for n in all_models}
    for v in versions if models is all_models else ():
        for e in sorted(p.stem for p in _version_dir(fmu_dir, v).glob("*.fmu")):
            if e not in known:
                problems.append(f"{e}: {rel(e, v)} has no Modelica class in {DEFAULT_PACKAGE}; "
                                "remove it")
    if compare_binaries and prepared:
        try:
            toolchain.zig()
        except toolchain.ToolchainError as exc:
            return problems + [f"cannot check the binaries: {exc}"]   # (nor their hashes)
        with tempfile.TemporaryDirectory(prefix="mountfmi-fresh-") as tmp:
            def rebuild(pp):
                prep, checked_in = pp
                out = _version_dir(Path(tmp), prep[1].fmi_version)
                return _finish(prep, out), checked_in

            with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
                rebuilt = list(pool.map(rebuild, prepared))
            for res, checked_in in rebuilt:
                differ = _differing_entries(checked_in, res.path)
                if differ:
                    entries_now.pop((res.fmi_version, res.identifier), None)
                    cmd = fix_for(res.identifier, [res.fmi_version])
                    problems.append(f"{rel(res.identifier, res.fmi_version)} is stale: "
                                    f"{', '.join(differ)} differ from a rebuild with the pinned "
                                    f"toolchain (ziglang {toolchain.ZIGLANG_VERSION}) -- run {cmd}")
    # last, and only for FMUs found fresh: a stale FMU's entry is stale too, one line is enough
    problems += _check_manifest(fmu_dir, entries_now, fix_for,
                                known if models is all_models else None, cat, library,
                                others=bool(problems))
    return problems


# What a manifest entry says about the FMU (all of it: the entry is a function of the FMU
# and the library's declarations; what the folder was built from is one top-level record)
_CONTENT_FIELDS = ("class", "guid", "model_description_sha256", "model_c_sha256",
                   "binaries_sha256", "platform_libm", "states", "path", "catalogue",
                   "linear", "transfer")


def _check_manifest(fmu_dir: Path, entries_now: dict, fix_for, known: set | None,
                    cat: catalogue.Catalogue | None = None,
                    library: Path = DEFAULT_LIBRARY, others: bool = False) -> list[str]:
    """The manifest is the catalogue of the FMUs: every checked FMU's entry must describe
    it as a build does now (class, GUID, hashes of the modelDescription, model.c and every
    binary, catalogue declaration, linearity and transfer function), its "mounts" and
    "roles" must be the library's declarations now (`cat`), and (whole check: `known`,
    the library's model identifiers) no entry may name a model the library does not have,
    every entry must hold exactly the content fields, and "generator" and "built_from" must
    be the installed tools and the library and exporter now: the whole manifest is what
    `python -m mountfmi build` would write."""
    path = fmu_dir / "manifest.json"
    if not path.is_file():
        return [f"{path} is missing -- run `python -m mountfmi build`"]
    try:
        manifest = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        return [f"{path} is unreadable ({exc}) -- run `python -m mountfmi build`"]
    out = []
    for (v, ident), (fmu, name, guid, states, described) in sorted(entries_now.items()):
        key = MANIFEST_KEY3 if v == 3 else "models"
        want = _entry_of(fmu, name, guid, states, described)
        if v == 3:
            want["path"] = f"{FMI3_SUBDIR}/{ident}.fmu"
        have = manifest.get(key, {}).get(ident)
        fields = (["the whole entry"] if not isinstance(have, dict) else
                  [k for k in _CONTENT_FIELDS if want.get(k) != have.get(k)]
                  + sorted(f"unknown field {k}" for k in set(have) - set(_CONTENT_FIELDS)))
        if fields:
            out.append(f"manifest.json: the entry of {ident}{' (FMI 3)' if v == 3 else ''} is "
                       f"stale ({', '.join(fields)}) -- run {fix_for(ident, [v])}")
    if cat is not None:
        for key, now in (("mounts", cat.mounts()), ("roles", cat.roles()),
                         ("sources", cat.sources())):
            if manifest.get(key) != now:
                out.append(f"manifest.json: the catalogue's \"{key}\" is not what the library "
                           f"declares now -- run `python -m mountfmi build`")
    if known is not None:
        for key, v in (("models", 2), (MANIFEST_KEY3, 3)):
            for ident in sorted(manifest.get(key, {})):
                if ident not in known:
                    out.append(f"manifest.json: {ident}{' (FMI 3)' if v == 3 else ''} has an "
                               f"entry but no Modelica class in {DEFAULT_PACKAGE}; remove it")
        gen_now, gen = generator(), manifest.get("generator") or {}
        differ = [f"{k} {gen.get(k)} (installed: {v})" for k, v in gen_now.items()
                  if gen.get(k) != v]
        if differ or set(gen) - set(gen_now):
            out.append("manifest.json: \"generator\" is not the pinned tools installed here ("
                       + ", ".join(differ + sorted(set(gen) - set(gen_now))) + ") -- install "
                       "them (pip install -e '.[build]') and run `python -m mountfmi build`")
        elif not (others or out) and manifest.get("built_from") != built_from(library):
            # (only when nothing else is stale: the fix of the other lines refreshes it)
            out.append("manifest.json: \"built_from\" is not the library, exporter, version "
                       "and licence now "
                       "(the FMUs are byte-fresh; the record of what built them is not) -- run "
                       "`python -m mountfmi build`")
    return out


def _differing_entries(a: Path, b: Path) -> list[str]:
    """Entries that differ between two FMUs (missing on either side included); empty
    when the files are byte-identical."""
    if a.read_bytes() == b.read_bytes():
        return []
    with zipfile.ZipFile(a) as za, zipfile.ZipFile(b) as zb:
        na, nb = set(za.namelist()), set(zb.namelist())
        out = sorted(n for n in na ^ nb)
        out += sorted(n for n in na & nb if za.read(n) != zb.read(n))
    return out or ["the zip container"]
