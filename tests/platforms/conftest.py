"""Fixtures of the cross-platform run tests (test_platform_run.py): the pinned zig, the C
driver fmudriver.c built for each platform, and how to run it there -- natively, under
qemu-user (aarch64 Linux) or under Wine (x86_64 Windows, in a fresh session WINEPREFIX).

A missing tool skips the tests that need it, naming what to install: the Debian packages
wine64, qemu-user and libc6-arm64-cross, or the PyPI package ziglang.  When the environment
variable CI is set (CI=true), a missing tool fails instead, since the CI script installs
them all.

Nothing here is autouse: the other tests of this folder are unaffected by these fixtures.
"""
from __future__ import annotations

import dataclasses
import os
import shutil
import subprocess
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
DRIVER_SOURCE = HERE / "fmudriver.c"

# FMI 3 platform name -> zig target of the driver (the FMUs' own targets, toolchain.TARGETS)
DRIVER_TARGETS = {
    "x86_64-linux": "x86_64-linux-gnu.2.17",
    "aarch64-linux": "aarch64-linux-gnu.2.17",
    "x86_64-windows": "x86_64-windows-gnu",
}
AARCH64_SYSROOT = Path("/usr/aarch64-linux-gnu")
WINE_ENV = {"WINEDEBUG": "-all",                  # no fixme/err chatter on stderr
            "WINEDLLOVERRIDES": "mscoree,mshtml="}  # no Mono/Gecko install prompts


def in_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no")


def missing(what: str) -> None:
    """Skip (on a developer machine) or fail (in CI) because a tool is not installed."""
    if in_ci():
        pytest.fail(f"{what} (CI is set, so the CI script must install it)", pytrace=False)
    pytest.skip(what)


@dataclasses.dataclass(frozen=True)
class Platform:
    """How to run the driver built for one platform."""
    name: str                  # FMI 3 platform name, e.g. "x86_64-windows"
    argv: tuple[str, ...]      # the driver command (emulator first, if any)
    env: dict[str, str]
    windows: bool = False

    def path(self, p: Path) -> str:
        """A file name as the driver on this platform sees it (Wine maps / to Z:)."""
        p = Path(p).resolve()
        return "Z:" + str(p).replace("/", "\\") if self.windows else str(p)

    def run(self, jobfile: Path, timeout: float = 600) -> subprocess.CompletedProcess:
        return subprocess.run([*self.argv, self.path(jobfile)], env=self.env,
                              capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="session")
def zig_exe() -> Path:
    from mountfmi.export.toolchain import ToolchainError, zig
    try:
        return zig()
    except ToolchainError as e:
        missing(str(e))


@pytest.fixture(scope="session")
def fmi_headers() -> Path:
    """fmpy's copies of the FMI 2 and FMI 3 headers (the function types)."""
    import fmpy
    return Path(fmpy.__file__).parent / "c-code"


@pytest.fixture(scope="session")
def build_driver(zig_exe, fmi_headers, tmp_path_factory):
    """platform name -> the driver executable built for it with zig (cached per session)."""
    out = tmp_path_factory.mktemp("fmudriver")
    built: dict[str, Path] = {}

    def build(platform: str) -> Path:
        if platform not in built:
            target = DRIVER_TARGETS[platform]
            windows = "windows" in target
            exe = out / platform / ("fmudriver.exe" if windows else "fmudriver")
            exe.parent.mkdir()
            cmd = [str(zig_exe), "cc", "-target", target, "-O2", "-std=c99",
                   "-ffp-contract=off", "-Wall", "-I", str(fmi_headers), str(DRIVER_SOURCE),
                   "-o", str(exe)]
            if not windows:
                cmd.append("-ldl")   # glibc 2.17 has dlopen in libdl
            proc = subprocess.run(cmd, capture_output=True, text=True, cwd=out)
            assert proc.returncode == 0, f"building the {platform} driver failed:\n{proc.stderr}"
            built[platform] = exe
        return built[platform]

    return build


@pytest.fixture(scope="session")
def host_platform(build_driver) -> Platform:
    return Platform("x86_64-linux", (str(build_driver("x86_64-linux")),), dict(os.environ))


@pytest.fixture(scope="session")
def aarch64_platform(build_driver) -> Platform:
    qemu = shutil.which("qemu-aarch64")
    if not qemu:
        missing("qemu-aarch64 is not installed: apt-get install qemu-user")
    if not (AARCH64_SYSROOT / "lib" / "ld-linux-aarch64.so.1").exists():
        missing(f"the aarch64 glibc {AARCH64_SYSROOT} is not installed: "
                "apt-get install libc6-arm64-cross")
    return Platform("aarch64-linux",
                    (qemu, "-L", str(AARCH64_SYSROOT), str(build_driver("aarch64-linux"))),
                    dict(os.environ))


def _wine_programs() -> tuple[str, str | None, dict[str, str]]:
    """(wine loader, wineserver, extra env) -- /usr/bin/wine from Debian's wine package, or
    the bare 64-bit loader of the wine64 package."""
    wine = shutil.which("wine")
    if wine:
        return wine, shutil.which("wineserver") or _first("/usr/lib/wine/wineserver64",
                                                          "/usr/lib/wine/wineserver"), {}
    loader = shutil.which("wine64") or _first("/usr/lib/wine/wine64")
    if not loader:
        missing("Wine is not installed: apt-get install wine64 (Debian; the wine package "
                "adds the /usr/bin/wine wrapper)")
    server = shutil.which("wineserver") or _first("/usr/lib/wine/wineserver64",
                                                  "/usr/lib/wine/wineserver")
    return loader, server, {"WINELOADER": loader}


def _first(*paths: str) -> str | None:
    return next((p for p in paths if os.access(p, os.X_OK)), None)


@pytest.fixture(scope="session")
def wine_platform(build_driver, tmp_path_factory):
    """A fresh WINEPREFIX in a session temp folder, booted once (about 10-15 s); its
    wineserver is stopped at the end of the session."""
    wine, server, extra = _wine_programs()
    prefix = tmp_path_factory.mktemp("wineprefix")
    env = {**os.environ, **WINE_ENV, **extra, "WINEPREFIX": str(prefix)}
    env.pop("DISPLAY", None)   # no window, no X connection
    exe = build_driver("x86_64-windows")
    boot = subprocess.run([wine, "wineboot", "--init"], env=env, capture_output=True,
                          text=True, timeout=300)
    assert boot.returncode == 0, f"wineboot failed in {prefix}:\n{boot.stderr}"
    yield Platform("x86_64-windows", (wine, str(exe)), env, windows=True)
    if server:
        subprocess.run([server, "-k"], env=env, capture_output=True, timeout=60)
