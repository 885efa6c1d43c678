"""What a sweep computes: `Task`s (one mount at one full parameter set, one frequency
grid, one method and assembly), made from a `SweepSpec` (mounts x a grid of parameters)
or `article_study()` (Tables 1 and 2 of the article).

A task has a stable `key` (readable prefix + hash of its definition), runs
`mountfmi.experiment.transmissibility` once and yields one curve.  The experiment
package is imported on first use, so that describing a sweep (and `sweep --help`)
does not load the FMU machinery.
"""
from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Optional, Sequence

import numpy as np

from .. import closedform as cf
from .. import data
from .. import mounts as _catalogue
from .. import parameters

__all__ = ["DEFAULT_METHOD", "DEFAULT_ASSEMBLY", "DEFAULT_FREQ", "Task", "SweepSpec",
           "article_study", "required_fmus", "default_fmu_dir", "task_fmi",
           "parse_values", "parse_assignment"]


#: Method and assembly of `python -m mountfmi sweep` and of `article_study()`.
#: Measured on the 2-core machine (shared, load average 5-9) for the default study, 12
#: curves x 200 points: multisine 42 s (jobs=1) / 47 s (jobs=2) wall, 17 s / 20 s CPU;
#: linearize 4 s / 25 s wall (the pool start-up dominates), 5 s / 9 s CPU. Multisine
#: is a time-domain run of the FMUs (max |T| error ~2.5e-5); linearize uses their
#: directional derivatives (exact to ~1e-14), fastest for large grids.
DEFAULT_METHOD = "multisine"
DEFAULT_ASSEMBLY = "monolithic"
#: 200 log-spaced points from 0.1 to 100 Hz, the range of the article's figures.
DEFAULT_FREQ = "0.1:100:200:log"


def _experiment():
    from .. import experiment
    return experiment


def default_fmu_dir() -> Path:
    """Where the experiments look for FMUs by default (experiment.default_fmu_dir)."""
    fn = getattr(_experiment(), "default_fmu_dir", None)
    if callable(fn):
        return Path(fn())
    return data.default_fmu_dir()


def task_fmi(task) -> int:
    """FMI version of a task's FMUs: its option "fmi" (absent: 2)."""
    return int(dict(task.options).get("fmi", 2))


def _check_fmi(fmi) -> int:
    if isinstance(fmi, str) and fmi.strip() in ("2", "3"):
        return int(fmi.strip())
    if isinstance(fmi, int) and not isinstance(fmi, bool) and fmi in (2, 3):
        return fmi
    raise ValueError(f"--fmi {fmi!r}: expected 2 or 3 (the FMI version of the FMUs)")


def required_fmus(mount: str, assembly: str, fmi: int = 2, fmu_dir=None) -> list[str]:
    """File names of the FMUs one experiment of `mount` in `assembly` opens, from the
    catalogue of `fmu_dir` (mountfmi.mounts): the quarter car for "monolithic"; force
    element + body (+ the base-motion sources of the catalogue for "stitched": the
    method picks one by its signal) otherwise.
    fmi=3: the same names under fmi3/ (relative to the FMU folder)."""
    if _check_fmi(fmi) == 3:
        return ["fmi3/" + n for n in required_fmus(mount, assembly, 2, fmu_dir)]
    m = _catalogue.get(mount, fmu_dir)
    if assembly == "monolithic":
        return [m.fmu("quarterCar") + ".fmu"]
    names = [m.fmu("forceElement") + ".fmu", m.fmu("body") + ".fmu"]
    if assembly == "stitched":   # the base-motion source of every method's signal
        for ident in dict.fromkeys([m.fmu("baseExcitation"), *m.catalogue.sources.values()]):
            names.append(ident + ".fmu")
    return names


def _choices(name: str, fallback: Sequence[str]) -> tuple:
    exp = _experiment()
    v = getattr(exp, name, None)
    if v is None:
        return tuple(fallback)
    if name == "METHODS":   # those that need the user's record: a task carries none
        return tuple(x for x in v if x not in _choices("RECORD_METHODS", ()))
    return tuple(v)


def _canon(x: float) -> float:
    return float(x)


@dataclass(frozen=True)
class Task:
    """One curve to compute. `params` holds every parameter of the mount (defaults
    filled in) in the catalogue's order (mountfmi.mounts: the body's, then the mount's);
    `options` extra keyword arguments of `experiment.transmissibility` (sorted (name,
    value) pairs of JSON scalars)."""

    mount: str
    params: tuple
    frequency_hz: tuple
    method: str = DEFAULT_METHOD
    assembly: str = DEFAULT_ASSEMBLY
    options: tuple = ()

    @classmethod
    def make(cls, mount, params: Mapping, frequency_hz, method=DEFAULT_METHOD,
             assembly=DEFAULT_ASSEMBLY, options: Optional[Mapping] = None,
             fmu_dir=None) -> "Task":
        p = parameters.check(mount, dict(params), arrays=True, fmu_dir=fmu_dir)
        if any(np.ndim(v) for v in p.values()):
            raise ValueError("task parameters must be scalars")
        freq = tuple(_canon(f) for f in np.asarray(frequency_hz, float).ravel())
        if len(freq) < 3:
            raise ValueError("a sweep needs at least 3 frequencies per curve")
        if not all(np.isfinite(freq)) or min(freq) <= 0 or any(
                b <= a for a, b in zip(freq, freq[1:])):
            raise ValueError("frequencies must be positive, finite and strictly increasing")
        opts = tuple(sorted((str(k), v) for k, v in (options or {}).items()))
        return cls(mount, tuple((n, _canon(v)) for n, v in p.items()), freq,
                   str(method), str(assembly), opts)

    @property
    def param_dict(self) -> dict:
        return dict(self.params)

    def to_dict(self) -> dict:
        return {"mount": self.mount, "params": dict(self.params),
                "frequency_hz": list(self.frequency_hz), "method": self.method,
                "assembly": self.assembly, "options": dict(self.options)}

    @classmethod
    def from_dict(cls, d: Mapping, fmu_dir=None) -> "Task":
        return cls.make(d["mount"], d["params"], d["frequency_hz"], d["method"],
                        d["assembly"], d.get("options") or {}, fmu_dir)

    @property
    def key(self) -> str:
        """Stable id: readable prefix + first 12 hex digits of the definition's SHA-256."""
        canon = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"))
        digest = hashlib.sha256(canon.encode()).hexdigest()[:12]
        readable = "_".join(f"{n}{v:g}".replace("+", "") for n, v in self.params)
        return f"{self.mount}_{readable}_{digest}"


def parse_values(text: str) -> list[float]:
    """Values of one --vary: "v1,v2,..." or "lin:START:STOP:N" or "log:START:STOP:N"."""
    t = text.strip()
    if t.startswith(("lin:", "log:")):
        parts = t.split(":")
        if len(parts) != 4:
            raise ValueError(f"malformed range {text!r}: expected lin:START:STOP:N or "
                             "log:START:STOP:N")
        kind = parts[0]
        try:
            a, b = float(parts[1]), float(parts[2])
            n = int(parts[3])
        except ValueError:
            raise ValueError(f"malformed range {text!r}: START and STOP must be numbers, "
                             "N an integer") from None
        if n < 1:
            raise ValueError(f"malformed range {text!r}: N must be >= 1")
        if not (np.isfinite(a) and np.isfinite(b)):
            raise ValueError(f"malformed range {text!r}: START and STOP must be finite")
        if kind == "log":
            if a <= 0 or b <= 0:
                raise ValueError(f"malformed range {text!r}: a log range needs START, STOP > 0")
            vals = np.geomspace(a, b, n) if n > 1 else np.array([a])
        else:
            vals = np.linspace(a, b, n) if n > 1 else np.array([a])
        return [float(v) for v in vals]
    if not t:
        raise ValueError("empty value list")
    out = []
    for item in t.split(","):
        try:
            out.append(float(item))
        except ValueError:
            raise ValueError(f"malformed value {item!r} in {text!r}: expected numbers "
                             "separated by commas, or lin:/log:START:STOP:N") from None
    return out


def parse_assignment(text: str) -> tuple:
    """ "NAME=VALUE" -> (NAME, VALUE) with VALUE a string."""
    if "=" not in text:
        raise ValueError(f"expected NAME=VALUE, got {text!r}")
    name, value = text.split("=", 1)
    name = name.strip()
    if not name:
        raise ValueError(f"expected NAME=VALUE, got {text!r}")
    return name, value.strip()


def _parse_freq(freq) -> np.ndarray:
    if isinstance(freq, str):
        return np.asarray(_experiment().parse_freq(freq), float)
    return np.asarray(freq, float)


@dataclass
class SweepSpec:
    """A parameter study: `mounts` x (cartesian product of `varied`), at `fixed`.

    `mounts` are names of the catalogue (mountfmi.mounts; default: the four of the
    article's study). `varied` is an ordered mapping name -> values; the first name
    varies slowest. Every fixed or varied name must be a parameter of every mount. With
    neither `fixed` nor `varied` given, each mount of the article gets the article's own
    sweep (Tables 1 and 2), any other mount one curve at its FMUs' defaults.
    `freq` is a frequency spec ("0.1:100:200:log", see experiment.parse_freq) or an
    array of frequencies in Hz. `fmu_dir`: whose catalogue checks the names (default
    fmus/).
    """

    mounts: Sequence[str] = tuple(cf.ARTICLE_SWEEPS)
    fixed: Mapping[str, float] = field(default_factory=dict)
    varied: Mapping[str, Sequence[float]] = field(default_factory=dict)
    freq: Any = DEFAULT_FREQ
    method: str = DEFAULT_METHOD
    assembly: str = DEFAULT_ASSEMBLY
    options: Mapping[str, Any] = field(default_factory=dict)
    fmu_dir: Any = None

    def tasks(self) -> list[Task]:
        mounts = list(self.mounts)
        if not mounts:
            raise ValueError("no mount chosen")
        for m in mounts:
            _catalogue.get(m, self.fmu_dir)   # ValueError listing the known mounts
        if len(set(mounts)) != len(mounts):
            raise ValueError("a mount is listed twice")
        both = set(self.fixed) & set(self.varied)
        if both:
            raise ValueError(f"parameter {sorted(both)[0]!r} is both fixed and varied")
        given = {**self.fixed, **{n: list(v) for n, v in self.varied.items()}}
        for m in mounts:
            parameters.check(m, given, defaults=False, arrays=True, fmu_dir=self.fmu_dir)
        for name, vals in self.varied.items():
            if len(list(vals)) == 0:
                raise ValueError(f"no values for {name!r}")
        freq = _parse_freq(self.freq)
        out = []
        for m in mounts:
            if not self.fixed and not self.varied:
                article = cf.ARTICLE_SWEEPS.get(m, {})   # not the article's: its defaults
                grids = [dict(zip(article, combo)) for combo in
                         itertools.product(*article.values())]
            else:
                names = list(self.varied)
                grids = [dict(zip(names, combo)) for combo in
                         itertools.product(*[list(self.varied[n]) for n in names])]
            for g in grids:
                params = {**{k: float(v) for k, v in self.fixed.items()},
                          **{k: float(v) for k, v in g.items()}}
                out.append(Task.make(m, params, freq, self.method, self.assembly,
                                     self.options, self.fmu_dir))
        return out


def article_study(freq=DEFAULT_FREQ, method: str = DEFAULT_METHOD,
                  assembly: str = DEFAULT_ASSEMBLY, **options) -> list[Task]:
    """The article's 12 curves: parallel and series at C = 400, 1000, 2000 (Table 1),
    type I at Cd = 200, 1000, 2000 and type II at Kd = 1600, 8000, 16000 (Table 2;
    M = 250, K = 16000, C = 1000)."""
    return SweepSpec(tuple(cf.ARTICLE_SWEEPS), freq=freq, method=method, assembly=assembly,
                     options=options).tasks()
