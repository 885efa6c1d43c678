#!/usr/bin/env python3
"""Thin wrapper: `python benchmarks/run_bench.py [--quick] [--repeat N] [--out F.json]`
runs exactly `python -m mountfmi bench ...` (the code lives in python/mountfmi/bench.py)."""
import sys
from pathlib import Path

try:
    import mountfmi  # noqa: F401  (installed, or on PYTHONPATH)
except ImportError:
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "python"))

from mountfmi.tools.bench import main

if __name__ == "__main__":
    sys.exit(main())
