"""Static checks of every platform binary of every FMU (issue #14).

Every FMU (FMI 2: <out>/<Model>.fmu, FMI 3: <out>/fmi3/<Model>.fmu) must carry the
binaries of all targets of mountfmi.export.toolchain, and each binary is checked without
running it:

* ELF (linux64, x86_64-linux, aarch64-linux): machine, ET_DYN, undefined symbols versioned
  GLIBC_2.x with x <= 17 only (aarch64: exactly GLIBC_2.17, its glibc baseline), DT_NEEDED
  only libc.so.6 / libm.so.6, exported dynamic symbols exactly the FMI functions of the
  FMU's version + `mf_stats`, no text relocations, no executable stack.
* PE (win64, x86_64-windows): AMD64 PE32+ DLL, export table exactly the FMI functions +
  `mf_stats`, imports only KERNEL32.dll and the Universal C Runtime (api-ms-win-crt-*).
* Mach-O (darwin64 = universal x86_64 + arm64, x86_64-darwin, aarch64-darwin): fat header
  (checked here byte by byte), CPU, MH_DYLIB, minimum macOS 10.15 (x86_64) / 11.0 (arm64),
  install name @rpath/<id>.dylib, only /usr/lib/libSystem.B.dylib linked and every import
  bound to it, exports (export trie and symbol table) exactly `_` + FMI names + `_mf_stats`,
  and a valid ad-hoc code signature on arm64.  The signature is verified by this file's
  own code (SuperBlob, CodeDirectory, SHA-256 of every code page and of the special slots
  present), not by a library.
* universal_macho() of the toolchain against llvm-lipo (Debian package `llvm`), byte for byte.

Parsing uses LIEF (PyPI `lief`, test extra).  The expected FMI function names come from
the FMI headers that fmpy ships (<fmpy>/c-code), the same ones the FMUs are compiled with.

Environment:
  MOUNTFMI_PLATFORM_FMUS=<dir>  check the FMUs in <dir> (same layout, e.g. the output of
                                `python -m mountfmi build --out <dir>`) instead of the
                                checked-in ones (mountfmi.export.package.DEFAULT_OUT).
  CI (set)                      a missing llvm-lipo or zig fails instead of skipping.
"""
from __future__ import annotations

import functools
import hashlib
import math
import os
import re
import shutil
import struct
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest

import fmpy

from mountfmi.export import package, toolchain

IN_CI = os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no")
try:
    import lief
except ImportError:
    if IN_CI:
        raise
    pytest.skip("LIEF is not installed: pip install 'lief>=1.0' (test extra)",
                allow_module_level=True)
lief.logging.disable()

FMU_DIR = Path(os.environ.get("MOUNTFMI_PLATFORM_FMUS") or package.DEFAULT_OUT)
FMI_HEADERS = Path(fmpy.__file__).resolve().parent / "c-code"
EXTRA_EXPORT = "mf_stats"          # the runtime's one documented extra export

# what each target must be (independent of toolchain.TARGETS' zig triples on purpose)
ELF_MACHINE = {"x86_64-linux": "X86_64", "aarch64-linux": "AARCH64"}
GLIBC_MAX = (2, 17)
GLIBC_EXACT = {"aarch64-linux": (2, 17)}
LINUX_LIBS = {"libc.so.6", "libm.so.6"}
CPU_X86_64, CPU_ARM64 = 0x01000007, 0x0100000C
MACHO = {   # target -> (cputype, cpusubtype, lipo alignment, minimum macOS, must be signed)
    "x86_64-darwin": (CPU_X86_64, 3, 12, (10, 15, 0), False),
    "aarch64-darwin": (CPU_ARM64, 0, 14, (11, 0, 0), True),
}
ARCH_NAME = {CPU_X86_64: "x86_64", CPU_ARM64: "arm64"}
LIBSYSTEM = "/usr/lib/libSystem.B.dylib"


def _skip_or_fail(msg: str):
    if IN_CI:
        pytest.fail(msg + " (required when CI is set)")
    pytest.skip(msg)


# ---- expected names ----------------------------------------------------------------------

@functools.lru_cache(maxsize=None)
def fmi_functions(version: int) -> frozenset[str]:
    """The FMI functions declared in fmi<v>Functions.h (`FMI<v>_Export <type> <name>;`)."""
    text = (FMI_HEADERS / f"fmi{version}Functions.h").read_text()
    names = re.findall(rf"^\s*FMI{version}_Export\s+fmi{version}\w+TYPE\s+(fmi{version}\w+)\s*;",
                       text, re.M)
    return frozenset(names)


MACHO_LINKER_SYMBOLS = frozenset({"___dso_handle", "__mh_dylib_header"})


def expected_exports(version: int, prefix: str = "") -> frozenset[str]:
    return frozenset(prefix + n for n in (*fmi_functions(version), EXTRA_EXPORT))


def _diff(what: str, found, expected) -> list[str]:
    found, expected = set(found), set(expected)
    out = []
    if found - expected:
        out.append(f"{what}: {len(found - expected)} unexpected: "
                   + ", ".join(sorted(found - expected)))
    if expected - found:
        out.append(f"{what}: {len(expected - found)} missing: "
                   + ", ".join(sorted(expected - found)))
    return out


# ---- the FMUs ------------------------------------------------------------------------------

def _fmu_paths() -> list[Path]:
    return sorted(FMU_DIR.glob("*.fmu")) + sorted(FMU_DIR.glob("fmi3/*.fmu"))


def _label(path: Path) -> str:
    return ("fmi3/" if path.parent.name == "fmi3" else "") + path.stem


@functools.lru_cache(maxsize=None)
def fmu_info(path: Path) -> tuple[str, int, tuple[str, ...]]:
    """(model identifier, FMI major version, binaries/ entries in the zip)."""
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
        names = tuple(n for n in z.namelist() if n.startswith("binaries/") and not n.endswith("/"))
    version = int(root.get("fmiVersion", "0").split(".")[0])
    ids = {el.get("modelIdentifier") for el in root if el.get("modelIdentifier")}
    assert len(ids) == 1, f"{path}: model identifiers {ids}"
    return ids.pop(), version, names


@functools.lru_cache(maxsize=None)
def fmu_binary(path: Path, entry: str) -> bytes | None:
    with zipfile.ZipFile(path) as z:
        try:
            return z.read(entry)
        except KeyError:
            return None


def _expected_entries(path: Path) -> dict[str, tuple[str, ...]]:
    identifier, version, _ = fmu_info(path)
    return toolchain.binary_entries(identifier, version, toolchain.TARGETS)


def _cases(kind: str) -> list:
    """pytest params (fmu path, entry, targets) of the expected binaries of one kind."""
    out = []
    for path in _fmu_paths():
        for entry, targets in _expected_entries(path).items():
            suffix = toolchain.TARGETS[targets[0]].suffix
            if {"elf": ".so", "pe": ".dll", "macho": ".dylib"}[kind] == suffix:
                out.append(pytest.param(path, entry, targets,
                                        id=f"{_label(path)}:{entry.removeprefix('binaries/')}"))
    return out


def _binary(path: Path, entry: str) -> bytes:
    data = fmu_binary(path, entry)
    if data is None:
        pytest.fail(f"{_label(path)}: the FMU has no {entry}")
    return data


def _assert_clean(path: Path, entry: str, problems: list[str]) -> None:
    if problems:
        pytest.fail(f"{_label(path)} {entry}:\n  - " + "\n  - ".join(problems), pytrace=False)


# ---- ELF -----------------------------------------------------------------------------------

def _glibc(version: str) -> tuple[int, ...] | None:
    m = re.fullmatch(r"GLIBC_(\d+(?:\.\d+)*)", version)
    return tuple(int(x) for x in m.group(1).split(".")) if m else None


def check_elf(data: bytes, target: str, fmi_version: int) -> tuple[list[str], dict]:
    """Problems of one ELF shared object, and what was found (for messages and reports)."""
    problems: list[str] = []
    elf = lief.ELF.parse(data)
    if elf is None:
        return ["not an ELF file LIEF can parse"], {}
    h = elf.header
    if h.identity_class != lief.ELF.Header.CLASS.ELF64:
        problems.append(f"ELF class {h.identity_class}, expected ELF64")
    if h.machine_type.name != ELF_MACHINE[target]:
        problems.append(f"machine {h.machine_type.name}, expected {ELF_MACHINE[target]}")
    if h.file_type != lief.ELF.Header.FILE_TYPE.DYN:
        problems.append(f"type {h.file_type.name}, expected ET_DYN")

    needed = list(elf.libraries)
    if not set(needed) <= LINUX_LIBS:
        problems.append(f"DT_NEEDED {needed}: only {sorted(LINUX_LIBS)} allowed")

    versions: dict[str, set[str]] = {}      # version -> undefined symbols needing it
    for s in elf.dynamic_symbols:
        if s.shndx != 0 or not s.name:
            continue
        sv = s.symbol_version
        if sv is None or not sv.has_auxiliary_version:
            problems.append(f"undefined symbol {s.name} has no symbol version")
            continue
        versions.setdefault(sv.symbol_version_auxiliary.name, set()).add(s.name)
    for req in elf.symbols_version_requirement:      # DT_VERNEED, also unreferenced ones
        if req.name not in LINUX_LIBS:
            problems.append(f"version requirement on {req.name}")
        for aux in req.get_auxiliary_symbols():
            versions.setdefault(aux.name, set())
    for v, syms in sorted(versions.items()):
        g = _glibc(v)
        exact = GLIBC_EXACT.get(target)
        bad = (g is None or g > GLIBC_MAX) if exact is None else (g != exact)
        if bad:
            want = (f"GLIBC_{'.'.join(map(str, exact))}" if exact
                    else f"GLIBC_2.x with x <= {GLIBC_MAX[1]}")
            problems.append(f"symbol version {v} ({', '.join(sorted(syms)) or 'unreferenced'}); "
                            f"expected {want}")

    B, V = lief.ELF.Symbol.BINDING, lief.ELF.Symbol.VISIBILITY
    exported = {s.name for s in elf.dynamic_symbols
                if s.shndx != 0 and s.name and s.binding in (B.GLOBAL, B.WEAK, B.GNU_UNIQUE)
                and s.visibility in (V.DEFAULT, V.PROTECTED)}
    problems += _diff("exported dynamic symbols", exported, expected_exports(fmi_version))

    T = lief.ELF.DynamicEntry.TAG
    if elf.has(T.TEXTREL) or (elf.has(T.FLAGS) and elf.get(T.FLAGS).value & 0x4):
        problems.append("has text relocations (DT_TEXTREL / DF_TEXTREL)")
    stacks = [seg for seg in elf.segments if seg.type == lief.ELF.Segment.TYPE.GNU_STACK]
    if not stacks:
        problems.append("no PT_GNU_STACK: the stack would be executable")
    elif any(seg.has(lief.ELF.Segment.FLAGS.X) for seg in stacks):
        problems.append("PT_GNU_STACK is executable")
    return problems, {"needed": needed, "versions": sorted(versions)}


@pytest.mark.parametrize("path, entry, targets", _cases("elf"))
def test_elf_binary(path, entry, targets):
    _, version, _ = fmu_info(path)
    problems, _ = check_elf(_binary(path, entry), targets[0], version)
    _assert_clean(path, entry, problems)


# ---- PE ------------------------------------------------------------------------------------

_UCRT = re.compile(r"api-ms-win-crt-[a-z0-9]+-l\d+-\d+-\d+\.dll", re.I)


def check_pe(data: bytes, identifier: str, fmi_version: int) -> tuple[list[str], dict]:
    problems: list[str] = []
    pe = lief.PE.parse(data)
    if pe is None:
        return ["not a PE file LIEF can parse"], {}
    if pe.header.machine != lief.PE.Header.MACHINE_TYPES.AMD64:
        problems.append(f"machine {pe.header.machine.name}, expected AMD64")
    if pe.optional_header.magic != lief.PE.PE_TYPE.PE32_PLUS:
        problems.append(f"optional header {pe.optional_header.magic.name}, expected PE32+")
    if not pe.header.has_characteristic(lief.PE.Header.CHARACTERISTICS.DLL):
        problems.append("not a DLL (IMAGE_FILE_DLL unset)")

    exported: set[str] = set()
    if not pe.has_exports:
        problems.append("no export table")
    else:
        exp = pe.get_export()
        if exp.name != f"{identifier}.dll":
            problems.append(f"export table names the DLL {exp.name!r}, expected {identifier}.dll")
        for e in exp.entries:
            if not e.name:
                problems.append(f"export by ordinal only: #{e.ordinal}")
            elif e.is_forwarded:
                problems.append(f"forwarded export {e.name}")
            exported.add(e.name)
    problems += _diff("export table", {n for n in exported if n}, expected_exports(fmi_version))

    imports = [imp.name for imp in pe.imports]
    delayed = [imp.name for imp in pe.delay_imports] if pe.has_delay_imports else []
    for name in imports:
        if name.lower() != "kernel32.dll" and not _UCRT.fullmatch(name):
            problems.append(f"imports from {name}: only KERNEL32.dll and api-ms-win-crt-*.dll "
                            f"allowed (all imports: {', '.join(imports)})")
    if delayed:
        problems.append(f"delay-load imports: {', '.join(delayed)}")
    return problems, {"imports": imports}


@pytest.mark.parametrize("path, entry, targets", _cases("pe"))
def test_pe_binary(path, entry, targets):
    identifier, version, _ = fmu_info(path)
    problems, _ = check_pe(_binary(path, entry), identifier, version)
    _assert_clean(path, entry, problems)


# ---- Mach-O: own parsing of the fat header and load commands ------------------------------

FAT_MAGIC, MH_MAGIC_64, MH_DYLIB, MH_TWOLEVEL = 0xCAFEBABE, 0xFEEDFACF, 6, 0x80
LC_SEGMENT_64, LC_CODE_SIGNATURE = 0x19, 0x1D


def fat_slices(data: bytes) -> tuple[list[tuple[int, int, int, int, int]], list[str]]:
    """The fat_arch entries (cputype, cpusubtype, offset, size, align) of a universal file
    and the header's problems: magic, alignment, bounds, overlap, trailing bytes."""
    problems: list[str] = []
    magic, n = struct.unpack_from(">II", data, 0)
    if magic != FAT_MAGIC:
        return [], [f"magic {magic:#010x}, expected the fat magic {FAT_MAGIC:#010x}"]
    archs = [struct.unpack_from(">IIIII", data, 8 + 20 * i) for i in range(n)]
    end = 8 + 20 * n
    for cpu, sub, off, size, align in archs:
        name = ARCH_NAME.get(cpu, hex(cpu))
        if off % (1 << align):
            problems.append(f"{name} slice offset {off:#x} not aligned to 2^{align}")
        if off < end:
            problems.append(f"{name} slice at {off:#x} overlaps the header or the slice before")
        if off + size > len(data):
            problems.append(f"{name} slice [{off:#x}, {off + size:#x}) runs past the file "
                            f"end {len(data):#x}")
        elif struct.unpack_from("<I", data, off)[0] != MH_MAGIC_64:
            problems.append(f"{name} slice is not a 64-bit Mach-O file")
        elif struct.unpack_from("<II", data, off + 4) != (cpu, sub):
            problems.append(f"{name} slice's own CPU type differs from its fat_arch")
        end = off + size
    if archs and end != len(data):
        problems.append(f"{len(data) - end} bytes after the last slice")
    return archs, problems


def load_commands(mach: bytes):
    """(cmd, bytes of the command) of a thin little-endian 64-bit Mach-O file."""
    ncmds, sizeofcmds = struct.unpack_from("<II", mach, 16)
    pos, end = 32, 32 + sizeofcmds
    for _ in range(ncmds):
        cmd, size = struct.unpack_from("<II", mach, pos)
        if size < 8 or pos + size > end:
            raise ValueError(f"load command {cmd:#x} at {pos:#x} has a bad size {size}")
        yield cmd, mach[pos:pos + size]
        pos += size


def _segment(mach: bytes, name: bytes) -> tuple[int, int] | None:
    """(fileoff, filesize) of a segment."""
    for cmd, body in load_commands(mach):
        if cmd == LC_SEGMENT_64 and body[8:24].rstrip(b"\0") == name:
            _, _, fileoff, filesize = struct.unpack_from("<QQQQ", body, 24)
            return fileoff, filesize
    return None


# ---- Mach-O: code signature verifier (independent of any library) --------------------------

CSMAGIC_EMBEDDED_SIGNATURE, CSMAGIC_CODEDIRECTORY = 0xFADE0CC0, 0xFADE0C02
CSMAGIC_BLOBWRAPPER = 0xFADE0B01
CSSLOT_CODEDIRECTORY, CSSLOT_ALTERNATE0, CSSLOT_SIGNATURESLOT = 0, 0x1000, 0x10000
CS_HASHTYPE_SHA256 = 2
CS_FLAGS = {0x1: "host", 0x2: "adhoc", 0x100: "hard", 0x200: "kill", 0x400: "expires",
            0x800: "restrict", 0x1000: "enforcement", 0x2000: "library-validation",
            0x10000: "runtime", 0x20000: "linker-signed"}
CS_ADHOC = 0x2
SPECIAL_SLOT = {1: "Info.plist", 2: "requirements", 3: "resource directory",
                4: "application specific", 5: "entitlements", 6: "rep specific",
                7: "DER entitlements"}


def flag_names(flags: int) -> list[str]:
    names = [n for bit, n in CS_FLAGS.items() if flags & bit]
    rest = flags & ~sum(CS_FLAGS)
    return names + ([f"{rest:#x}"] if rest else [])


def verify_code_signature(mach: bytes, identifier: str) -> tuple[dict, list[str]]:
    """Verify the embedded ad-hoc signature of one thin Mach-O slice.

    Returns (info, problems); info["signed"] is False when there is no LC_CODE_SIGNATURE
    (then problems is empty: whether that is allowed is the caller's business)."""
    sig = [body for cmd, body in load_commands(mach) if cmd == LC_CODE_SIGNATURE]
    if not sig:
        return {"signed": False}, []
    problems: list[str] = []
    if len(sig) > 1:
        problems.append(f"{len(sig)} LC_CODE_SIGNATURE commands")
    dataoff, datasize = struct.unpack_from("<II", sig[0], 8)
    info: dict = {"signed": True, "dataoff": dataoff, "datasize": datasize}
    if dataoff + datasize > len(mach):
        return info, [f"signature [{dataoff:#x}, {dataoff + datasize:#x}) runs past the "
                      f"slice end {len(mach):#x}"]
    linkedit = _segment(mach, b"__LINKEDIT")
    if linkedit is None or not (linkedit[0] <= dataoff
                                and dataoff + datasize <= linkedit[0] + linkedit[1]):
        problems.append("signature is not inside __LINKEDIT")
    blob = mach[dataoff:dataoff + datasize]
    magic, length, count = struct.unpack_from(">III", blob, 0)
    if magic != CSMAGIC_EMBEDDED_SIGNATURE:
        return info, problems + [f"SuperBlob magic {magic:#010x}, expected "
                                 f"{CSMAGIC_EMBEDDED_SIGNATURE:#010x}"]
    if length > datasize or 12 + 8 * count > length:
        return info, problems + [f"SuperBlob length {length} / count {count} do not fit in "
                                 f"the {datasize} bytes of LC_CODE_SIGNATURE"]
    blobs: dict[int, bytes] = {}
    for i in range(count):
        btype, boff = struct.unpack_from(">II", blob, 12 + 8 * i)
        if boff + 8 > length:
            problems.append(f"blob {btype:#x} at {boff} outside the SuperBlob")
            continue
        bmagic, blen = struct.unpack_from(">II", blob, boff)
        if boff + blen > length:
            problems.append(f"blob {btype:#x} ({bmagic:#010x}) runs past the SuperBlob")
            continue
        blobs[btype] = blob[boff:boff + blen]
    info["blobs"] = {t: hex(struct.unpack_from(">I", b)[0]) for t, b in blobs.items()}
    cds = {t: b for t, b in blobs.items()
           if t == CSSLOT_CODEDIRECTORY or CSSLOT_ALTERNATE0 <= t < CSSLOT_ALTERNATE0 + 5}
    if CSSLOT_CODEDIRECTORY not in cds:
        return info, problems + ["no CodeDirectory in slot 0"]
    cms = blobs.get(CSSLOT_SIGNATURESLOT)
    if cms is not None and (struct.unpack_from(">I", cms)[0] != CSMAGIC_BLOBWRAPPER
                            or len(cms) > 8):
        problems.append(f"a CMS signature blob of {len(cms)} bytes: not an ad-hoc signature")
    for slot, cd in sorted(cds.items()):
        cd_info, cd_problems = _verify_code_directory(cd, mach, dataoff, identifier, blobs)
        where = "" if slot == CSSLOT_CODEDIRECTORY else f"alternate CodeDirectory {slot:#x}: "
        problems += [where + p for p in cd_problems]
        if slot == CSSLOT_CODEDIRECTORY:
            info.update(cd_info)
    return info, problems


def _verify_code_directory(cd: bytes, mach: bytes, dataoff: int, identifier: str,
                           blobs: dict[int, bytes]) -> tuple[dict, list[str]]:
    problems: list[str] = []
    (magic, length, version, flags, hash_off, ident_off, n_special, n_code, code_limit,
     hash_size, hash_type, _platform, page_log2, _spare2) = struct.unpack_from(">9I4BI", cd, 0)
    if magic != CSMAGIC_CODEDIRECTORY:
        return {}, [f"CodeDirectory magic {magic:#010x}, expected {CSMAGIC_CODEDIRECTORY:#010x}"]
    if length != len(cd):
        problems.append(f"CodeDirectory length {length} != blob size {len(cd)}")
    scatter = struct.unpack_from(">I", cd, 44)[0] if version >= 0x20100 else 0
    team = struct.unpack_from(">I", cd, 48)[0] if version >= 0x20200 else 0
    if version >= 0x20300 and code_limit == 0:
        code_limit = struct.unpack_from(">Q", cd, 56)[0]
    ident = cd[ident_off:cd.index(b"\0", ident_off)].decode("utf-8", "replace")
    info = {"version": hex(version), "flags": flags, "flag_names": flag_names(flags),
            "identifier": ident, "page_size": 1 << page_log2 if page_log2 else 0,
            "code_limit": code_limit, "code_slots": n_code, "special_slots": n_special}
    if not flags & CS_ADHOC:
        problems.append(f"flags {flags:#x} ({', '.join(flag_names(flags))}) lack adhoc")
    if hash_type != CS_HASHTYPE_SHA256 or hash_size != 32:
        problems.append(f"hash type {hash_type} size {hash_size}, expected SHA-256 (2, 32)")
        return info, problems
    if ident != identifier:
        problems.append(f"identifier {ident!r}, expected {identifier!r}")
    if team:
        problems.append(f"a team identifier {cd[team:cd.index(bytes(1), team)]!r}")
    if scatter:
        problems.append("scatter vector present (not verified here)")
    if page_log2 not in (12, 14):
        problems.append(f"page size 2^{page_log2}, expected 4 KiB or 16 KiB")
        return info, problems
    if code_limit != dataoff:
        problems.append(f"codeLimit {code_limit:#x} != signature offset {dataoff:#x}")
    page = 1 << page_log2
    if n_code != math.ceil(code_limit / page):
        problems.append(f"{n_code} code slots for codeLimit {code_limit:#x} and {page}-byte "
                        f"pages (expected {math.ceil(code_limit / page)})")
    if hash_off - 32 * n_special < 44 or hash_off + 32 * n_code > len(cd):
        return info, problems + ["hash slots outside the CodeDirectory"]
    bad = []
    for i in range(min(n_code, math.ceil(code_limit / page))):
        start, stop = i * page, min((i + 1) * page, code_limit)
        if hashlib.sha256(mach[start:stop]).digest() != cd[hash_off + 32 * i:hash_off + 32 * i + 32]:
            bad.append(f"{i} [{start:#x}, {stop:#x})")
    if bad:
        problems.append(f"SHA-256 differs for code page(s) {', '.join(bad)} of {n_code}")
    for k in range(1, n_special + 1):
        stored = cd[hash_off - 32 * k:hash_off - 32 * (k - 1)]
        name = SPECIAL_SLOT.get(k, f"special slot {k}")
        if k in blobs:
            if hashlib.sha256(blobs[k]).digest() != stored:
                problems.append(f"special slot -{k} ({name}): hash differs from its blob")
        elif stored != bytes(32):
            problems.append(f"special slot -{k} ({name}) hashes a component not in the "
                            "signature (an external file)")
    if version >= 0x20400:
        base, limit, seg_flags = struct.unpack_from(">QQQ", cd, 64)
        text = _segment(mach, b"__TEXT")
        if text is not None and (base, limit) != text:
            problems.append(f"execSeg [{base:#x}, +{limit:#x}) is not __TEXT "
                            f"[{text[0]:#x}, +{text[1]:#x})")
        if seg_flags:
            problems.append(f"execSegFlags {seg_flags:#x} (a dylib has none)")
        info["exec_seg"] = (base, limit)
    return info, problems


# ---- Mach-O: per-slice checks -------------------------------------------------------------

def _trie_exports(b) -> set[str]:
    if b.has_dyld_exports_trie:
        return {e.symbol.name for e in b.dyld_exports_trie.exports}
    if b.has_dyld_info:
        return {e.symbol.name for e in b.dyld_info.exports}
    return set()


def check_macho_slice(mach: bytes, target: str, identifier: str,
                      fmi_version: int) -> tuple[list[str], dict]:
    """Problems of one thin Mach-O slice (without its signature), and what was found."""
    cputype, cpusubtype, _align, minos, _signed = MACHO[target]
    problems: list[str] = []
    magic, cpu, sub, ftype, _n, _s, hflags = struct.unpack_from("<7I", mach, 0)
    if magic != MH_MAGIC_64:
        return [f"magic {magic:#010x}, expected MH_MAGIC_64"], {}
    if (cpu, sub & 0x00FFFFFF) != (cputype, cpusubtype):
        problems.append(f"CPU {cpu:#x}/{sub:#x}, expected {ARCH_NAME[cputype]} "
                        f"({cputype:#x}/{cpusubtype})")
    if ftype != MH_DYLIB:
        problems.append(f"file type {ftype}, expected MH_DYLIB ({MH_DYLIB})")
    if not hflags & MH_TWOLEVEL:
        problems.append("not MH_TWOLEVEL (imports would be looked up flat)")

    fat = lief.MachO.parse(mach)     # keep the FatBinary alive while its Binary is used
    if fat is None or fat.size != 1:
        return problems + ["not a Mach-O file LIEF can parse"], {}
    b = fat.at(0)
    found: dict = {}
    if b.has_build_version:
        bv = b.build_version
        found["minos"] = tuple(bv.minos)
        if bv.platform != lief.MachO.BuildVersion.PLATFORMS.MACOS:
            problems.append(f"LC_BUILD_VERSION platform {bv.platform.name}, expected MACOS")
    elif b.has_version_min:
        found["minos"] = tuple(b.version_min.version)
    else:
        problems.append("neither LC_BUILD_VERSION nor LC_VERSION_MIN_MACOSX")
    if "minos" in found and found["minos"] != minos:
        problems.append(f"minimum macOS {'.'.join(map(str, found['minos']))}, expected "
                        f"{'.'.join(map(str, minos))}")

    T = lief.MachO.LoadCommand.TYPE
    ids = [c.name for c in b.commands if c.command == T.ID_DYLIB]
    if ids != [f"@rpath/{identifier}.dylib"]:
        problems.append(f"install name {ids}, expected ['@rpath/{identifier}.dylib']")
    linked = [(c.command.name, c.name) for c in b.commands
              if c.command in (T.LOAD_DYLIB, T.LOAD_WEAK_DYLIB, T.REEXPORT_DYLIB,
                               T.LAZY_LOAD_DYLIB, T.LOAD_UPWARD_DYLIB)]
    found["linked"] = linked
    if linked != [("LOAD_DYLIB", LIBSYSTEM)]:
        problems.append(f"linked dylibs {linked}, expected only LOAD_DYLIB {LIBSYSTEM}")
    imports = {}
    for bi in b.bindings:
        sym = bi.symbol.name if bi.has_symbol else "?"
        imports[sym] = bi.library.name if bi.has_library else f"ordinal {bi.library_ordinal}"
    for s in b.symbols:      # undefined external symbols: two-level library ordinal
        if s.raw_type & 0x0E == 0 and s.raw_type & 0x01 and not s.raw_type & 0xE0:
            ordinal = (s.description >> 8) & 0xFF
            if ordinal != 1:
                imports.setdefault(s.name, f"ordinal {ordinal}")
    found["imports"] = imports
    foreign = {k: v for k, v in imports.items() if v != LIBSYSTEM}
    if foreign:
        problems.append("imports not from libSystem: "
                        + ", ".join(f"{k} ({v})" for k, v in sorted(foreign.items())))

    # zig's Mach-O linker (ziglang 0.17.1) puts ___dso_handle and __mh_dylib_header into
    # every dylib's export trie and makes them external; ld64 keeps them private.  They
    # are the linker's own data symbols (the image's header and its atexit handle), not
    # functions and not the model's code, and no zig option removes them: they are the
    # only allowed exports besides the FMI functions and mf_stats (docs/importing/fmu-files.md).
    expected = expected_exports(fmi_version, "_") | MACHO_LINKER_SYMBOLS
    problems += _diff("export trie", _trie_exports(b), expected)
    nlist_ext = {s.name for s in b.symbols      # N_EXT, not N_PEXT, N_SECT / N_ABS / N_INDR
                 if not s.raw_type & 0xF0 and s.raw_type & 0x01
                 and s.raw_type & 0x0E in (0x2, 0xA, 0xE)}
    problems += _diff("external symbols of the symbol table", nlist_ext, expected)
    return problems, found


def macho_slices(data: bytes, targets: tuple[str, ...]) -> tuple[list[tuple[str, int, bytes]],
                                                                 list[str]]:
    """[(target, offset in the file, slice bytes)] and the container's problems: darwin64
    must be universal with exactly the slices of `targets` at lipo's alignments (lipo's
    order: test_darwin64_is_what_llvm_lipo_writes), a single target a thin file of that CPU."""
    if len(targets) == 1:
        if struct.unpack_from("<I", data, 0)[0] != MH_MAGIC_64:
            return [], [f"not a thin 64-bit Mach-O file (magic {data[:4].hex()})"]
        return [(targets[0], 0, data)], []
    archs, problems = fat_slices(data)
    by_cpu = {MACHO[t][0]: t for t in targets}
    found = [ARCH_NAME.get(a[0], hex(a[0])) for a in archs]
    want = [ARCH_NAME[MACHO[t][0]] for t in targets]
    if sorted(found) != sorted(want) or len(found) != len(set(found)):
        problems.append(f"universal file with slices {found}, expected exactly {want}")
    out = []
    for cpu, sub, off, size, align in archs:
        t = by_cpu.get(cpu)
        if t is None:
            continue
        if align != MACHO[t][2]:
            problems.append(f"{ARCH_NAME[cpu]} slice aligned to 2^{align}, expected "
                            f"2^{MACHO[t][2]} (what lipo writes)")
        if (sub & 0x00FFFFFF) != MACHO[t][1]:
            problems.append(f"{ARCH_NAME[cpu]} fat_arch CPU subtype {sub:#x}")
        out.append((t, off, data[off:off + size]))
    return out, problems


@pytest.mark.parametrize("path, entry, targets", _cases("macho"))
def test_macho_binary(path, entry, targets):
    identifier, version, _ = fmu_info(path)
    slices, problems = macho_slices(_binary(path, entry), targets)
    for t, off, mach in slices:
        p, _ = check_macho_slice(mach, t, identifier, version)
        where = f"{ARCH_NAME[MACHO[t][0]]} slice: " if len(targets) > 1 else ""
        problems += [where + x for x in p]
    _assert_clean(path, entry, problems)


@pytest.mark.parametrize("path, entry, targets", _cases("macho"))
def test_macho_code_signature(path, entry, targets):
    identifier, _, _ = fmu_info(path)
    slices, problems = macho_slices(_binary(path, entry), targets)
    for t, off, mach in slices:
        info, p = verify_code_signature(mach, f"{identifier}.dylib")
        where = f"{ARCH_NAME[MACHO[t][0]]} slice: "
        if not info["signed"] and MACHO[t][4]:
            p = ["no code signature (arm64 needs a valid ad-hoc signature)"]
        problems += [where + x for x in p]
    _assert_clean(path, entry, problems)


# ---- every FMU carries every platform --------------------------------------------------------

def test_fmus_present():
    fmi2 = [p for p in _fmu_paths() if p.parent.name != "fmi3"]
    fmi3 = [p for p in _fmu_paths() if p.parent.name == "fmi3"]
    assert fmi2 and fmi3, f"no FMI 2 or no FMI 3 FMUs in {FMU_DIR}"
    assert {p.stem for p in fmi2} == {p.stem for p in fmi3}, "FMI 2 and FMI 3 models differ"
    for p in _fmu_paths():
        assert fmu_info(p)[1] == (3 if p.parent.name == "fmi3" else 2), p


@pytest.mark.parametrize("path", _fmu_paths(), ids=_label)
def test_fmu_carries_every_platform_binary(path):
    _, _, names = fmu_info(path)
    problems = _diff("binaries/", names, _expected_entries(path))
    _assert_clean(path, "binaries/", problems)


def test_fmi_function_lists():
    assert len(fmi_functions(2)) == 44 and len(fmi_functions(3)) == 75
    assert "fmi2DoStep" in fmi_functions(2) and "fmi3InstantiateCoSimulation" in fmi_functions(3)


# ---- universal_macho() and the darwin64 files against llvm-lipo -----------------------------

def _lipo() -> str:
    for name in ("llvm-lipo-14", "llvm-lipo"):
        if shutil.which(name):
            return shutil.which(name)
    if Path("/usr/lib/llvm-14/bin/llvm-lipo").is_file():
        return "/usr/lib/llvm-14/bin/llvm-lipo"
    _skip_or_fail("llvm-lipo not found: apt-get install llvm")


def _run(cmd) -> subprocess.CompletedProcess:
    return subprocess.run([str(c) for c in cmd], capture_output=True, text=True)


def _fmi3_thin_cases():
    out = []
    for path in _fmu_paths():
        if path.parent.name == "fmi3":
            out.append(pytest.param(path, id=_label(path)))
    return out


@pytest.mark.parametrize("path", _fmi3_thin_cases())
def test_universal_macho_matches_llvm_lipo(path, tmp_path):
    lipo = _lipo()
    identifier = fmu_info(path)[0]
    thin = {t: _binary(path, f"binaries/{t}/{identifier}.dylib")
            for t in ("x86_64-darwin", "aarch64-darwin")}
    for t, data in thin.items():
        (tmp_path / f"{t}.dylib").write_bytes(data)
    out = tmp_path / "fat.dylib"
    r = _run([lipo, "-create", tmp_path / "x86_64-darwin.dylib",
              tmp_path / "aarch64-darwin.dylib", "-output", out])
    assert r.returncode == 0, r.stderr
    ours = toolchain.universal_macho(list(thin.values()))
    theirs = out.read_bytes()
    assert ours == theirs, (
        f"{_label(path)}: universal_macho() of the FMI 3 thin dylibs differs from llvm-lipo's "
        f"({len(ours)} vs {len(theirs)} bytes, first difference at byte "
        f"{next((i for i, (a, b) in enumerate(zip(ours, theirs)) if a != b), min(len(ours), len(theirs)))})")
    # and the order of the inputs does not matter
    assert toolchain.universal_macho(list(thin.values())[::-1]) == theirs


@pytest.mark.parametrize("path, entry, targets",
                         [c for c in _cases("macho") if len(c.values[2]) == 2])
def test_darwin64_is_what_llvm_lipo_writes(path, entry, targets, tmp_path):
    lipo = _lipo()
    data = _binary(path, entry)
    f = tmp_path / Path(entry).name
    f.write_bytes(data)
    problems = []
    r = _run([lipo, "-info", f])
    archs = r.stdout.rsplit(":", 1)[-1].split()
    if r.returncode or "fat file" not in r.stdout or sorted(archs) != ["arm64", "x86_64"]:
        problems.append(f"llvm-lipo -info: {r.stdout.strip()} {r.stderr.strip()}")
    r = _run([lipo, f, "-verify_arch", "x86_64", "arm64"])
    if r.returncode:
        problems.append(f"llvm-lipo -verify_arch x86_64 arm64 failed: {r.stderr.strip()}")
    slices, p = macho_slices(data, targets)
    problems += p
    if not problems:
        files = []
        for t, _, mach in slices:
            files.append(tmp_path / f"{t}.slice")
            files[-1].write_bytes(mach)
        r = _run([lipo, "-create", *files, "-output", tmp_path / "again"])
        if r.returncode:
            problems.append(f"llvm-lipo -create of the slices failed: {r.stderr.strip()}")
        elif (tmp_path / "again").read_bytes() != data:
            problems.append("differs from llvm-lipo -create of its own slices")
        if toolchain.universal_macho([m for _, _, m in slices]) != data:
            problems.append("differs from universal_macho() of its own slices")
    _assert_clean(path, entry, problems)


# ---- the checks can fail -------------------------------------------------------------------

def _a_signed_arm64(fmi3: bool) -> tuple[Path, str, bytes, str]:
    for path in _fmu_paths():
        if (path.parent.name == "fmi3") == fmi3:
            identifier = fmu_info(path)[0]
            entry = f"binaries/{'aarch64-darwin' if fmi3 else 'darwin64'}/{identifier}.dylib"
            data = fmu_binary(path, entry)
            if data is not None:
                return path, entry, data, identifier
    pytest.fail(f"no FMU with a macOS binary in {FMU_DIR}")


@pytest.mark.parametrize("fat", [False, True], ids=["aarch64-darwin", "darwin64"])
def test_signature_check_reports_a_changed_code_page(fat):
    path, entry, data, identifier = _a_signed_arm64(fmi3=not fat)
    targets = ("x86_64-darwin", "aarch64-darwin") if fat else ("aarch64-darwin",)
    (arm,) = [(off, m) for t, off, m in macho_slices(data, targets)[0] if t == "aarch64-darwin"]
    off, mach = arm
    info, problems = verify_code_signature(mach, f"{identifier}.dylib")
    assert info["signed"] and not problems, (entry, problems)
    page = info["page_size"]
    assert info["code_slots"] >= 2
    changed = bytearray(data)
    changed[off + page + 123] ^= 0x01          # in code page 1 of the arm64 slice
    (m2,) = [m for t, _, m in macho_slices(bytes(changed), targets)[0] if t == "aarch64-darwin"]
    _, problems = verify_code_signature(m2, f"{identifier}.dylib")
    assert len(problems) == 1 and f"code page(s) 1 [{page:#x}, {2 * page:#x})" in problems[0], \
        problems
    # a changed identifier and a dropped ad-hoc flag are noticed too
    _, problems = verify_code_signature(mach, "Other.dylib")
    assert any("identifier" in p for p in problems), problems
    sig_off = info["dataoff"]
    cd = sig_off + struct.unpack_from(">I", mach, sig_off + 16)[0]
    flags = bytearray(mach)
    struct.pack_into(">I", flags, cd + 12, info["flags"] & ~CS_ADHOC)
    _, problems = verify_code_signature(bytes(flags), f"{identifier}.dylib")
    assert any("lack adhoc" in p for p in problems), problems


_TINY = r"""
#ifdef _WIN32
#define EXPORT __declspec(dllexport)
int __stdcall DllMainCRTStartup(void *h, unsigned r, void *p) { return 1; }
#else
#define EXPORT __attribute__((visibility("default")))
#endif
EXPORT int fmi3GetVersion(void) { return 3; }
EXPORT int extra_export(int x) { return x + 1; }
"""


@pytest.mark.parametrize("target", ["aarch64-darwin", "x86_64-linux", "x86_64-windows"])
def test_export_checks_report_an_extra_symbol(target, tmp_path):
    """A tiny library exporting one FMI function and one other symbol, built with the
    pinned zig (no libc: builds in well under a second even with an empty zig cache)."""
    try:
        zig = toolchain.zig()
    except toolchain.ToolchainError as e:
        _skip_or_fail(str(e))
    src = tmp_path / "x.c"
    src.write_text(_TINY)
    t = toolchain.TARGETS[target]
    out = tmp_path / f"x{t.suffix}"
    r = _run([zig, "cc", "-target", t.zig, "-O2", "-shared", "-s", "-nostdlib", src, "-o", out])
    assert r.returncode == 0, r.stderr
    data = out.read_bytes()
    if t.suffix == ".so":
        problems, _ = check_elf(data, target, 3)
    elif t.suffix == ".dll":
        problems, _ = check_pe(data, "x", 3)
    else:
        problems, _ = check_macho_slice(data, target, "x", 3)
        info, sig = verify_code_signature(data, "x.dylib")     # zig signs it: valid
        assert info["signed"] and not sig, sig
    prefix = "_" if t.suffix == ".dylib" else ""
    assert any("unexpected" in p and f"{prefix}extra_export" in p for p in problems), problems
    assert any("missing" in p and f"{prefix}fmi3DoStep" in p for p in problems), problems
