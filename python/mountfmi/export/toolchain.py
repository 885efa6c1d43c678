"""The C toolchain of the FMU binaries: one pinned zig (PyPI `ziglang`) for every platform.

Why zig: it is pip-installable, cross-compiles from this Linux machine to Windows, macOS
(Intel and Apple silicon) and ARM Linux with its own libc headers and stubs, links x86_64
Linux binaries against an old glibc (2.17, so they load on RHEL/CentOS 7 and later), and
gives the same bytes in any build folder and with a fresh cache once the target is always
explicit (without `-target` it builds for this CPU: AVX2 and fused multiply-adds) and
debug info is stripped (`-s`).  Each ziglang release bundles a new clang and changes the
bytes, so the version is pinned exactly and checked before building.

Platform names are the FMI standards' own binaries/ folders: FMI 3 tuples
(`x86_64-linux`, `aarch64-linux`, `x86_64-windows`, `x86_64-darwin`, `aarch64-darwin`)
and FMI 2 names (`linux64`, `win64`, `darwin64`; darwin64 is one universal Mach-O with
both architectures; FMI 2 has no name for aarch64 Linux).
"""
from __future__ import annotations

import dataclasses
import os
import shutil
import struct
import subprocess
from pathlib import Path

__all__ = ["ZIGLANG_VERSION", "Target", "TARGETS", "FMI2_FOLDERS", "ToolchainError", "CompileError",
           "parse_platforms", "platform_names", "host_target", "zig", "compile_object", "link_shared",
           "universal_macho", "binary_entries", "COMMON_FLAGS"]

ZIGLANG_VERSION = "0.17.1"
_PIP = f"pip install ziglang=={ZIGLANG_VERSION}"


class ToolchainError(Exception):
    """The cross toolchain is missing or not the pinned one; the message says what to install."""


@dataclasses.dataclass(frozen=True)
class Target:
    """One binary: FMI 3 platform tuple, zig target triple, file suffix."""
    name: str        # FMI 3 binaries/ folder, e.g. "x86_64-linux"
    zig: str         # zig -target, always explicit (baseline CPU, libc version)
    suffix: str      # ".so", ".dll", ".dylib"
    fmi2: str | None  # the FMI 2 folder it goes into (darwin64: as one slice of two)

    def flags(self) -> list[str]:
        out = ["-target", self.zig]
        if self.suffix == ".dll":
            # CasADi's generated code marks its functions dllexport; the runtime keeps them
            # static, and this leaves the DLL exporting exactly the FMI functions.
            out.append("-DCASADI_SYMBOL_EXPORT=")
        else:
            out.append("-fPIC")
        return out


TARGETS: dict[str, Target] = {t.name: t for t in (
    Target("x86_64-linux", "x86_64-linux-gnu.2.17", ".so", "linux64"),
    Target("aarch64-linux", "aarch64-linux-gnu.2.17", ".so", None),
    Target("x86_64-windows", "x86_64-windows-gnu", ".dll", "win64"),
    Target("x86_64-darwin", "x86_64-macos.10.15", ".dylib", "darwin64"),
    Target("aarch64-darwin", "aarch64-macos.11.0", ".dylib", "darwin64"),
)}
FMI2_FOLDERS: dict[str, tuple[str, ...]] = {
    "linux64": ("x86_64-linux",), "win64": ("x86_64-windows",),
    "darwin64": ("x86_64-darwin", "aarch64-darwin")}
_SUFFIX2 = {"linux64": ".so", "win64": ".dll", "darwin64": ".dylib"}

# Compiler flags of every object: C99, hidden symbols, no fused multiply-add contraction
# (clang fuses a*b+c on ARM by default, which changes results in the last bits) and no
# debug info (zig cc emits it by default, with the absolute build folder in it).
COMMON_FLAGS = ["-O2", "-g0", "-std=c99", "-fvisibility=hidden", "-ffp-contract=off", "-Wall",
                "-Wno-unused-parameter", "-Wno-unused-function", "-Wno-unused-variable"]


def platform_names() -> list[str]:
    return [*FMI2_FOLDERS, *TARGETS]


def parse_platforms(spec) -> tuple[str, ...]:
    """"all", None, a comma-separated string or an iterable of FMI 2/FMI 3 folder names
    (or "host") -> the target names, in TARGETS order.  An FMI 2 name stands for its
    targets (darwin64: both macOS architectures)."""
    if spec is None:
        return tuple(TARGETS)
    items = spec.split(",") if isinstance(spec, str) else list(spec)
    items = [str(x).strip() for x in items if str(x).strip()]
    if not items:
        raise ValueError("no platform given; choose from " + ", ".join(platform_names())
                         + ", host or all")
    chosen: set[str] = set()
    for x in items:
        if x == "host":
            if host_target() is None:
                raise ValueError(f"this machine ({_host_tuple()}) is not one of the build "
                                 "platforms; choose from " + ", ".join(platform_names()))
            chosen.add(host_target())
        elif x == "all":
            chosen.update(TARGETS)
        elif x in FMI2_FOLDERS:
            chosen.update(FMI2_FOLDERS[x])
        elif x in TARGETS:
            chosen.add(x)
        else:
            raise ValueError(f"unknown platform {x!r}; choose from "
                             + ", ".join(platform_names()) + ", host or all")
    return tuple(t for t in TARGETS if t in chosen)


def _host_tuple() -> str:
    import fmpy
    return fmpy.platform_tuple


def host_target() -> str | None:
    """The target whose binary this machine loads (None: not a build platform)."""
    t = _host_tuple()
    return t if t in TARGETS else None


def binary_entries(identifier: str, fmi_version: int, targets) -> dict[str, tuple[str, ...]]:
    """binaries/ entry of the FMU -> the targets it is made of (two for darwin64)."""
    out: dict[str, tuple[str, ...]] = {}
    if fmi_version == 3:
        for t in targets:
            out[f"binaries/{t}/{identifier}{TARGETS[t].suffix}"] = (t,)
        return out
    for folder, parts in FMI2_FOLDERS.items():
        have = tuple(t for t in parts if t in targets)
        if have:
            out[f"binaries/{folder}/{identifier}{_SUFFIX2[folder]}"] = have
    return out


_ZIG: Path | None = None


def zig() -> Path:
    """The pinned zig executable, or a ToolchainError naming the pip package."""
    global _ZIG
    if _ZIG is not None:
        return _ZIG
    try:
        import ziglang
    except ImportError:
        raise ToolchainError("the FMU binaries are built with zig from PyPI, which is not "
                             f"installed: {_PIP}") from None
    from importlib import metadata
    try:
        version = metadata.version("ziglang")
    except metadata.PackageNotFoundError:
        version = "unknown"
    if version != ZIGLANG_VERSION:
        raise ToolchainError(f"ziglang {version} is installed but the FMU binaries are pinned "
                             f"to {ZIGLANG_VERSION} (another clang gives other bytes): {_PIP}")
    exe = Path(ziglang.__file__).parent / ("zig.exe" if os.name == "nt" else "zig")
    if not exe.is_file():
        raise ToolchainError(f"the ziglang package has no zig executable at {exe}: "
                             f"reinstall it ({_PIP})")
    _ZIG = exe
    return exe


class CompileError(Exception):
    """zig cc failed; the message names what was compiled and carries its output (the
    exporter reports it as a BuildError)."""


def _run(cmd: list[str], what: str, cwd: Path | None = None) -> None:
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    if proc.returncode != 0:
        raise CompileError(f"{what}: zig cc failed:\n{proc.stderr.strip()}")


def compile_object(target: str, source: Path, obj: Path, flags=(), what: str = "") -> None:
    """One C file -> one object for `target`.  Compiled from inside its folder with
    relative names (`-I.`): objects record their source path, and on Windows that path
    reaches the DLL's header, so an absolute build folder would change the bytes."""
    t = TARGETS[target]
    if t.suffix == ".dll":
        # clang writes a CodeView object-name record even without debug info, and zig
        # names the object after a hash of the command and folder: fix the name
        flags = [*flags, "-Xclang", f"-object-file-name={source.stem}.obj"]
    _run([str(zig()), "cc", *t.flags(), *COMMON_FLAGS, *flags, "-I.", "-c", source.name,
          "-o", str(Path(obj).resolve())], what or source.name, cwd=source.parent)


def link_shared(target: str, objects, out: Path, identifier: str) -> Path:
    """Objects -> the shared library `out` (stripped, reproducible).  The link runs in a
    folder of its own: zig drops an import library (<id>.lib) next to a DLL."""
    t = TARGETS[target]
    flags = ["-shared", "-s"]
    if t.suffix == ".dylib":
        flags.append(f"-Wl,-install_name,@rpath/{identifier}.dylib")
    elif t.suffix == ".dll":
        # the PE header's TimeDateStamp is the link time unless /Brepro makes it a hash
        flags.append("-Wl,/Brepro")
    out.parent.mkdir(parents=True, exist_ok=True)
    # the linker hashes its input paths into the Windows header: link copies with fixed
    # relative names, so the bytes do not depend on where the objects were compiled
    names = []
    for obj in objects:
        name = f"{len(names):02d}.o"
        shutil.copyfile(obj, out.parent / name)
        names.append(name)
    _run([str(zig()), "cc", "-target", t.zig, *flags, "-o", out.name, *names, "-lm"],
         f"{identifier} ({target})", cwd=out.parent)
    return out


# ---- universal (fat) Mach-O -----------------------------------------------------------
_FAT_MAGIC = 0xCAFEBABE
_MH_MAGIC_64 = 0xFEEDFACF
_CPU_ALIGN = {0x01000007: 12, 0x0100000C: 14}   # x86_64: 4 KiB pages, arm64: 16 KiB


def universal_macho(slices: list[bytes]) -> bytes:
    """The universal binary of thin 64-bit Mach-O files (what `lipo -create` writes:
    fat header, one fat_arch per slice, each slice aligned to its CPU's page size).
    Written here because lipo is not pip-installable; the tests compare it with
    llvm-lipo's output byte for byte."""
    archs = []
    for data in slices:
        magic, cputype, cpusubtype = struct.unpack_from("<III", data, 0)
        if magic != _MH_MAGIC_64:
            raise ValueError("not a thin 64-bit little-endian Mach-O file")
        if cputype not in _CPU_ALIGN:
            raise ValueError(f"unsupported Mach-O CPU type {cputype:#x}")
        archs.append((cputype, cpusubtype, _CPU_ALIGN[cputype], data))
    archs.sort(key=lambda a: (a[2], a[0]))   # llvm-lipo orders slices by alignment
    header = struct.pack(">II", _FAT_MAGIC, len(archs))
    offset = len(header) + 20 * len(archs)
    table, body = [], []
    for cputype, cpusubtype, align, data in archs:
        pad = (-offset) % (1 << align)
        offset += pad
        table.append(struct.pack(">IIIII", cputype, cpusubtype, offset, len(data), align))
        body.append(b"\0" * pad + data)
        offset += len(data)
    return header + b"".join(table) + b"".join(body)


def which_zig() -> str | None:
    """Path of the pinned zig, or None (for messages and skips)."""
    try:
        return str(zig())
    except ToolchainError:
        return None

