"""Write the ISO 8608 road source: MountFMI.Sources.RoadLines and MountFMI.FMUs.BaseRoad.

The exporter translates scalar Modelica only (no arrays, `for` or functions), so the
road's line slots are written out one by one; this script writes them, and
tests/modelica/test_library.py checks that the two .mo files are what it writes.  Run it
after changing BLOCKS, SLOTS or the formulas:

    python modelica/generate_base_road.py

Sources.RoadLines holds SLOTS consecutive line slots and BaseRoad BLOCKS of them: a class
written once and instantiated is little Modelica text, which pymoca parses slowly (about
30 ms per kB, whenever the library is loaded).  LINES is bounded by the build: the exporter
evaluates every slot's parameter arithmetic in each model evaluation and again in the
output derivatives, and the C compilers take superlinear time on such long functions
(zig's clang: 11 s a target for 300 slots, 1.2 s for BaseRandom's 128 plain lines; an
earlier 1500-slot version took 200 s a target, ten targets a build).  So the parameter
arithmetic is written to be short (the shared constants are final parameters: a literal
is one more statement of generated C at every use).

Line i = 1..n (n = k_max - k_min + 1 lines on the band) has spatial frequency
n_i = k dn, k = k_min + i - 1, and

    w_i   = 2 pi ((k dn) speed)                         [rad/s]
    A_i   = B k^(-waviness/2) = sqrt(2 Gd(n_i) dn),   B = sqrt(2 Gd(n0) dn) (dn/n0)^(-waviness/2)
    phi_i = x_i (2 pi / M),   x_i = mod(16807 x_(i-1), M),   M = 2^31 - 1
    x_0 = 16807^SKIP (seed + 1) mod M,   SKIP = 10000

(a slot past the last line has frequency, amplitude and phase 0, so its cos and sin take
the runtime's fast path).  x_i is the Park-Miller minimal standard generator, started
SKIP states after seed + 1: its first state from seed + 1 is 16807 (seed + 1), below 1e-5 M
for every seed under 1000, which would give the road's largest line the phase 0 for
every small seed.  Jumps are literal multipliers 16807^j mod M = hi 2^16 + lo:
x = mod(mod(y hi, M) 2^16 + y lo, M) is 16807^j y mod M; BaseRoad computes x_0 so from
seed + 1 and each block's own start x_o (o = its first slot - 1) so from x_0.  Every
product and sum there is an integer
below 2^48, so exact in IEEE double, and mod(a, M) = a - floor(a/M) M is exact for such a
(a/M is at least 1/M from an integer, more than its rounding error): the phases are the
same bits on every platform, and those of mountfmi.excitation.park_miller_states.
"""
from __future__ import annotations

import sys
from pathlib import Path

BLOCKS = 12             #: RoadLines instances in BaseRoad
SLOTS = 25              #: line slots in one RoadLines
LINES = BLOCKS * SLOTS  #: the most lines a road can have
A_LCG, M_LCG = 16807, 2**31 - 1
SKIP = 10_000           #: states skipped after seed + 1 (mountfmi.excitation.PARK_MILLER_SKIP)
SPLIT = 2**16

HERE = Path(__file__).resolve().parent / "MountFMI"
FILES = {"lines": HERE / "Sources" / "RoadLines.mo", "road": HERE / "FMUs" / "BaseRoad.mo"}

_LINES_HEADER = '''within MountFMI.Sources;
model RoadLines "{J} consecutive line slots of an ISO 8608 road (the building block of FMUs.BaseRoad)"
  parameter Real k0(unit="1") = 0 "Grid index k of the line before the first slot (line k has n = k dn)";
  parameter Real k_max(unit="1") = 0 "Grid index of the road's highest line: slot j is a line if k0 + j <= k_max";
  parameter Real xs(unit="1") = 1 "State of the Park-Miller generator before the first slot";
  parameter Real dn(unit="1/m") = 0.01 "Spacing of the spatial-frequency lines [cycles/m]";
  parameter Real speed(unit="m/s", quantity="Velocity") = 20 "Vehicle speed over the road";
  parameter Real B(unit="m") = 0 "Amplitude line k = 1 would have: line k has B k^mh";
  parameter Real mh(unit="1") = -1 "Exponent of the line amplitudes, minus half the waviness";
  input Real tau(unit="s") "Time seen by the signal";
  output Real y0(unit="m") "Displacement of these lines";
  output Real y1(unit="m/s") "Its time derivative";
  output Real y2(unit="m/s2") "Its second time derivative";
protected
  constant Real pi(unit="1") = 3.14159265358979323846 "Ratio of a circle's circumference to its diameter";
  // final parameters, not constants: one value the slots share (a literal is one more
  // statement in the generated C at every use, and the C compilers take superlinear time)
  final parameter Real two_pi(unit="1") = 2*pi "2 pi";
  final parameter Real a_lcg(unit="1") = 16807 "Multiplier 7^5 of the Park-Miller generator";
  final parameter Real M_lcg(unit="1") = 2147483647 "Modulus 2^31 - 1 of the Park-Miller generator";
  final parameter Real c_phi(unit="rad") = 2*pi/2147483647 "Phase of a generator state 1, 2 pi / M";
'''

_LINES_FOOTER = '''  annotation(Documentation(info="<html>
<p>{J} line slots j = 1..{J} of the ISO 8608 road of <code>MountFMI.FMUs.BaseRoad</code>:
<code>y0 = sum_j A_j cos(w_j tau + phi_j)</code> and its exact time derivatives
<code>y1</code>, <code>y2</code>, where slot j is the line of grid index <code>k = k0 + j</code>:</p>
<pre>    k = k0 + j,   w_j = 2 pi ((k dn) speed),   A_j = B k^mh,   phi_j = x_j (2 pi / M)
    x_j = mod(16807 x_(j-1), M),   x_0 = xs,   M = 2^31 - 1</pre>
<p>A slot past the road's last line (<code>k &gt; k_max</code>) has frequency, amplitude and phase
0, so its cos and sin take the fast path of the runtime's deterministic trigonometry.
<code>x_j</code> is the Park-Miller minimal standard generator: integers below 2^46, so
<code>mod</code> (<code>a - floor(a/M) M</code>) is exact in IEEE double on every platform.
Written by <code>modelica/generate_base_road.py</code>.</p>
</html>"));
end RoadLines;
'''

_ROAD_HEADER = '''within MountFMI.FMUs;
model BaseRoad "ISO 8608 road of a class, speed and seed, generated inside the FMU (up to {N} lines): no inputs, motion out"
  extends MountFMI.Sources.PartialBaseMotion;
  parameter Real road_class(unit="1", min=1, max=8) = 3 "ISO 8608 road class, an integer 1..8 for A..H: Gd(n0) = 16e-6*4^(road_class - 1) m3";
  parameter Real speed(unit="m/s", quantity="Velocity", min=0) = 20 "Vehicle speed over the road";
  parameter Real seed(unit="1", min=0, max=2147483645) = 0 "Seed of the phases, an integer: the Park-Miller generator starts {SKIP} states after seed + 1";
  parameter Real n_min(unit="1/m", min=0) = 0.011 "Lowest spatial frequency of the road [cycles/m]";
  parameter Real n_max(unit="1/m", min=0) = 2.83 "Highest spatial frequency of the road [cycles/m]";
  parameter Real dn(unit="1/m", min=0) = 0.01 "Spacing of the lines n = k dn [cycles/m]: at most {N} lines in [n_min, n_max]; the road repeats every 1/dn metres";
  parameter Real waviness(unit="1") = 2 "Exponent w of Gd(n) = Gd(n0) (n/n0)^-w";
protected
  constant Real n0(unit="1/m") = 0.1 "Reference spatial frequency of ISO 8608 [cycles/m]";
  constant Real M_lcg(unit="1") = 2147483647 "Modulus 2^31 - 1 of the Park-Miller generator";
  parameter Real Gd0(unit="m3") = 16e-6*4^(road_class - 1) "Displacement PSD Gd(n0) of the class (its geometric mean)";
  parameter Real k_min(unit="1") = ceil(n_min/dn - 1e-9) "Grid index of the lowest line, the first k with k dn >= n_min";
  parameter Real k_max(unit="1") = floor(n_max/dn + 1e-9) "Grid index of the highest line, the last k with k dn <= n_max";
  parameter Real n_lines(unit="1") = k_max - k_min + 1 "Number of lines of the road";
  parameter Real x0(unit="1") = mod(mod((seed + 1)*{hi0}, M_lcg)*{SPLIT} + (seed + 1)*{lo0}, M_lcg) "State x_0 of the Park-Miller generator, 16807^{SKIP} (seed + 1) mod M";
  parameter Real mh(unit="1") = -waviness/2 "Exponent of the line amplitudes, A = B k^mh";
  parameter Real B(unit="m") = sqrt(2*Gd0*dn)*(dn/n0)^mh "Amplitude line k = 1 would have, sqrt(2 Gd(dn) dn)";
'''

_ASSERTS = '''equation
  assert(road_class >= 1 and road_class <= 8 and road_class == floor(road_class), "road_class must be an integer 1..8 (the ISO 8608 classes A..H)");
  assert(speed > 0, "speed > 0 required: the vehicle speed must be positive");
  assert(dn > 0, "dn > 0 required: the spacing of the lines must be positive");
  assert(n_min > 0 and n_max >= n_min, "0 < n_min <= n_max required: the band of spatial frequencies");
  assert(k_min >= 1 and k_max >= k_min, "no line k dn (k >= 1) falls in [n_min, n_max]: use a smaller dn");
  assert(n_lines <= {N}, "too many lines: floor(n_max/dn) - ceil(n_min/dn) + 1 must not exceed {N}, the line slots of BaseRoad; use a larger dn or a narrower band");
  assert(seed >= 0 and seed <= 2147483645 and seed == floor(seed), "seed must be an integer 0..2147483645");
'''

_ROAD_FOOTER = '''  annotation(__MountFMI(role="baseExcitation", signal="road"),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>An ISO 8608 road profile under a vehicle at constant <code>speed</code>, generated inside the
FMU from its class, speed and seed (no line table to pass):</p>
<pre>    g = sum_i A_i cos(w_i tau + phi_i),   i = 1..n,   n = k_max - k_min + 1
    k = k_min + i - 1,   k_min = ceil(n_min/dn),   k_max = floor(n_max/dn)
    n_i = k dn,   w_i = 2 pi n_i speed,   A_i = sqrt(2 Gd(n_i) dn),   Gd(n) = Gd(n0) (n/n0)^-waviness
    Gd(n0) = 16e-6 4^(road_class - 1) m3 (A = 1 .. H = 8),   n0 = 0.1 cycles/m
    phi_i = x_i (2 pi / M),   x_i = mod(16807 x_(i-1), M),   M = 2^31 - 1
    x_0 = 16807^{SKIP} (seed + 1) mod M</pre>
<p>These are the lines of <code>mountfmi.excitation.ISO8608Road</code>, whose one-sided time
PSD is <code>Gd(f/speed)/speed</code>. The phases come from the Park-Miller minimal standard
generator, started {SKIP} states after <code>seed + 1</code> (its first states from a small
seed are small: the largest line would start in phase for every small seed); every step is
an integer operation below 2^48, exact in IEEE double, so a seed
gives the same road, bit for bit, on every platform and in the harness
(<code>mountfmi.excitation.park_miller_states</code>). The road repeats every
<code>1/dn</code> metres, <code>1/(dn speed)</code> seconds.</p>
<p>The FMU has {N} line slots ({B} <code>Sources.RoadLines</code> of {J}: one FMU has a fixed
set of scalar variables, and every slot costs evaluation and build time), so a road has at
most {N} lines: the default <code>dn = 0.01</code> cycles/m over ISO 8608's 0.011..2.83
cycles/m (282 lines, a 100 m road) fits, <code>dn = 0.002</code> (1410 lines) does not.
Slots past the last line have frequency, amplitude and phase 0: their cos and sin return
at once, so they cost about half a line (the parameter arithmetic).
<code>road_class</code> and <code>seed</code> are integers; the parameter checks refuse
anything else, a speed or <code>dn</code> that is not positive, an empty band and too many
lines. <code>v</code>, <code>a</code> are the exact derivatives of <code>s</code>, with the
envelope, delay and repetition of <code>MountFMI.Sources.PartialBaseMotion</code>.</p>
</html>"));
end BaseRoad;
'''


def _jump(i: int) -> tuple[int, int]:
    """(hi, lo) of 16807^i mod M = hi 2^16 + lo."""
    return divmod(pow(A_LCG, i, M_LCG), SPLIT)


def road_lines(J: int = SLOTS) -> str:
    """The text of Sources.RoadLines with J line slots."""
    out = [_LINES_HEADER.format(J=J)]
    for j in range(1, J + 1):
        prev = "xs" if j == 1 else f"x{j - 1}"
        kprev = "k0" if j == 1 else f"k{j - 1}"
        out.append(
            f'  parameter Real k{j}(unit="1") = {kprev} + 1 "Grid index of slot {j}";\n'
            f'  parameter Real g{j}(unit="1") = max(0, min(1, k_max - k{j} + 1)) '
            f'"1 if slot {j} is a line of the road, else 0";\n'
            f'  parameter Real w{j}(unit="rad/s") = two_pi*(k{j}*dn*speed*g{j}) '
            f'"Angular frequency of slot {j}";\n'
            f'  parameter Real A{j}(unit="m") = g{j}*B*k{j}^mh "Amplitude of slot {j}";\n'
            f'  parameter Real x{j}(unit="1") = mod(a_lcg*{prev}, M_lcg) '
            f'"Generator state of slot {j}";\n'
            f'  parameter Real phi{j}(unit="rad") = g{j}*x{j}*c_phi "Phase of slot {j}";\n')
    for j in range(1, J + 1):
        out.append(f'  Real P{j}(unit="m") "Displacement of slot {j}";\n')
    out.append("equation\n")
    for j in range(1, J + 1):
        out.append(f"  P{j} = A{j}*cos(w{j}*tau + phi{j});\n")
    out.append("  y0 = " + "\n    + ".join(f"P{j}" for j in range(1, J + 1)) + ";\n")
    out.append("  y1 = -(" + "\n    + ".join(
        f"A{j}*w{j}*sin(w{j}*tau + phi{j})" for j in range(1, J + 1)) + ");\n")
    out.append("  y2 = -(" + "\n    + ".join(f"w{j}^2*P{j}" for j in range(1, J + 1)) + ");\n")
    out.append(_LINES_FOOTER.format(J=J))
    return "".join(out)


def base_road(blocks: int = BLOCKS, J: int = SLOTS) -> str:
    """The text of FMUs.BaseRoad with `blocks` RoadLines of J slots."""
    n = blocks * J
    hi0, lo0 = _jump(SKIP)
    out = [_ROAD_HEADER.format(N=n, SKIP=SKIP, hi0=hi0, lo0=lo0, SPLIT=SPLIT)]
    out.append('  parameter Real xs0(unit="1") = x0 "Generator state before line 1, x_0";\n')
    for b in range(1, blocks):
        hi, lo = _jump(b * J)
        out.append(f'  parameter Real xs{b}(unit="1") = mod(mod(x0*{hi}, M_lcg)*{SPLIT} + x0*{lo}, '
                   f'M_lcg) "Generator state x_{b * J} = 16807^{b * J} x_0 mod M";\n')
    for b in range(blocks):
        o = b * J
        k0 = "k_min - 1" if o == 0 else f"k_min + {o - 1}"
        out.append(f'  MountFMI.Sources.RoadLines l{b}(k0={k0}, k_max=k_max, xs=xs{b}, dn=dn, '
                   f'speed=speed, B=B, mh=mh) "Lines {o + 1}..{o + J}";\n')
    out.append(_ASSERTS.format(N=n))
    for b in range(blocks):
        out.append(f"  l{b}.tau = tau;\n")
    for i in range(3):
        out.append(f"  g{i} = " + " + ".join(f"l{b}.y{i}" for b in range(blocks)) + ";\n")
    out.append(_ROAD_FOOTER.format(N=n, B=blocks, J=J, SKIP=SKIP))
    return "".join(out)


def texts() -> dict:
    """{file: text} of both classes as this script writes them."""
    return {FILES["lines"]: road_lines(), FILES["road"]: base_road()}


def main() -> int:
    for path, text in texts().items():
        path.write_text(text)
        print(f"wrote {path} ({len(text)} characters)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
