#!/usr/bin/env bash
# The README's test command: a fresh virtual environment, the project installed from
# pyproject.toml with its test extras, the Debian tools the platform tests run the
# cross-compiled FMU binaries with (Wine, qemu-user, the aarch64 C library, llvm-lipo,
# MinGW gcc, CMake for the source-code builds), then the whole suite on every core and `python -m mountfmi regress` on
# fmus/.  Nothing relies on packages that happen to be installed on the machine.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV="${MOUNTFMI_VENV:-.venv-ci}"
PY="${PYTHON:-python3}"
APT_PACKAGES="wine wine64 qemu-user libc6-arm64-cross llvm gcc-mingw-w64-x86-64 cmake"

rm -rf "$VENV"
"$PY" -m venv "$VENV"
"$VENV/bin/python" -m pip install -q --upgrade pip >/dev/null
# The pinned zig first: building its MinGW C runtime (minutes on a fresh cache) then runs
# on the second core while the rest installs.
"$VENV/bin/python" -m pip install -q "ziglang==0.17.1"
mkdir -p ci-output
"$VENV/bin/python" ci/warm_zig.py > ci-output/warm-zig.log 2>&1 &
warm=$!

missing=""
command -v wine >/dev/null || missing="$missing wine wine64"
command -v qemu-aarch64 >/dev/null || missing="$missing qemu-user"
[ -e /usr/aarch64-linux-gnu/lib/ld-linux-aarch64.so.1 ] || missing="$missing libc6-arm64-cross"
command -v llvm-lipo-14 >/dev/null || command -v llvm-lipo >/dev/null || missing="$missing llvm"
command -v x86_64-w64-mingw32-gcc >/dev/null || missing="$missing gcc-mingw-w64-x86-64"
command -v cmake >/dev/null || missing="$missing cmake"   # sources/ builds (fmpy's builder, CMake)
if [ -n "$missing" ]; then
  if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
    echo "installing Debian packages:$missing"
    apt-get update -q >/dev/null
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $missing >/dev/null
  else
    echo "warning: missing Debian packages:$missing (apt-get install $APT_PACKAGES);" \
         "the platform tests that need them will skip (or fail under CI=true)" >&2
  fi
fi

"$VENV/bin/python" -m pip install -q -e ".[test]"

# The warm-up may still run: tests that need a C runtime it is building wait on zig's
# cache lock, the others go ahead.
set +e
"$VENV/bin/python" -m pytest tests -n "${MOUNTFMI_TEST_JOBS:-auto}" "$@"
rc=$?
# The regression check an importer's CI runs, on this repository's FMUs (FMI 2 and 3):
# JUnit report in ci-output/regress.xml, a figure of any failure in ci-output/regress-plots/.
"$VENV/bin/python" -m mountfmi regress fmus --junit ci-output/regress.xml
regress_rc=$?
[ "$rc" -ne 0 ] || rc=$regress_rc
# The handbook and the examples (issue #26): every example runs and checks itself, then
# the site builds with --strict (a broken link, a missing figure or a stale reference
# fails). Not in the quick tier. The site goes to ci-output/site (a build output).
if [[ " $* " != *" --quick "* ]]; then
  "$VENV/bin/python" -m pip install -q -e ".[docs]" &&
  "$VENV/bin/python" examples/run_all.py &&
  MOUNTFMI_DOCS_REQUIRE_FIGURES=1 NO_MKDOCS_2_WARNING=1 "$VENV/bin/python" -m mkdocs build --strict -q --site-dir ci-output/site
  docs_rc=$?
  [ "$rc" -ne 0 ] || rc=$docs_rc
fi
wait "$warm" || { echo "zig warm-up failed (see ci-output/warm-zig.log)"; [ "$rc" -ne 0 ] || rc=1; }
set -e
if [ "$rc" -eq 5 ]; then
  echo "pytest collected no tests"
  exit 1
fi
exit "$rc"
