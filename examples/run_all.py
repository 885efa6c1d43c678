"""Run every example (``examples/[0-9]*.py``) as the handbook's build needs them.

Each runs in its own process, as ``python examples/<name>.py --out DIR`` (default
``examples/output/``, where the handbook's build finds the figures); the run stops with
exit 1 after naming every example that failed or did not write its figure.  CI runs it
before ``mkdocs build --strict``.
"""
import argparse
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=HERE / "output")
    args = parser.parse_args()
    failed = []
    for script in sorted(HERE.glob("[0-9]*.py")):
        t0 = time.perf_counter()
        done = subprocess.run([sys.executable, str(script), "--out", str(args.out)],
                              capture_output=True, text=True)
        seconds = time.perf_counter() - t0
        figure = args.out / f"{script.stem}.png"
        ok = done.returncode == 0 and figure.is_file()
        print(f"{'ok    ' if ok else 'FAILED'} {script.name:34s} {seconds:6.1f} s")
        if not ok:
            failed.append(script.name)
            print(done.stdout[-3000:] + done.stderr[-3000:], file=sys.stderr)
    if failed:
        print(f"examples failed: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
