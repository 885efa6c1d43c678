"""Build zig's C runtimes for every FMU platform once (a fresh zig cache needs minutes for
MinGW's), so that the tests find a warm cache.  Run by ci/test.sh in the background."""
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import ziglang

ZIG = Path(ziglang.__file__).parent / "zig"
TARGETS = ["x86_64-windows-gnu", "x86_64-linux-gnu.2.17", "aarch64-linux-gnu.2.17",
           "x86_64-macos.10.15", "aarch64-macos.11.0"]

with tempfile.TemporaryDirectory() as tmp:
    src = Path(tmp) / "warm.c"
    src.write_text("#include <math.h>\n#include <stdio.h>\n"
                   "double warm(double x) { char b[32]; snprintf(b, sizeof b, \"%g\", x);"
                   " return sqrt(x) + b[0]; }\n")
    main = Path(tmp) / "main.c"
    main.write_text("#include <stdio.h>\nint main(void) { puts(\"ok\"); return 0; }\n")
    for t in TARGETS:
        t0 = time.perf_counter()
        subprocess.run([str(ZIG), "cc", "-target", t, "-shared", "-O2", "-s", str(src),
                        "-o", str(Path(tmp) / f"warm-{t}.so"), "-lm"], check=True)
        if "macos" not in t:   # the test drivers and mathcheck are executables: zig caches
            extra = [] if "windows" in t else ["-ldl"]   # their C runtime separately
            subprocess.run([str(ZIG), "cc", "-target", t, "-O2", str(main),
                            "-o", str(Path(tmp) / f"main-{t}.exe"), *extra, "-lm"], check=True)
        print(f"{t}: {time.perf_counter() - t0:.1f} s", flush=True)
sys.exit(0)
