within MountFMI.FMUs;
model BaseRoad "ISO 8608 road of a class, speed and seed, generated inside the FMU (up to 300 lines): no inputs, motion out"
  extends MountFMI.Sources.PartialBaseMotion;
  parameter Real road_class(unit="1", min=1, max=8) = 3 "ISO 8608 road class, an integer 1..8 for A..H: Gd(n0) = 16e-6*4^(road_class - 1) m3";
  parameter Real speed(unit="m/s", quantity="Velocity", min=0) = 20 "Vehicle speed over the road";
  parameter Real seed(unit="1", min=0, max=2147483645) = 0 "Seed of the phases, an integer: the Park-Miller generator starts 10000 states after seed + 1";
  parameter Real n_min(unit="1/m", min=0) = 0.011 "Lowest spatial frequency of the road [cycles/m]";
  parameter Real n_max(unit="1/m", min=0) = 2.83 "Highest spatial frequency of the road [cycles/m]";
  parameter Real dn(unit="1/m", min=0) = 0.01 "Spacing of the lines n = k dn [cycles/m]: at most 300 lines in [n_min, n_max]; the road repeats every 1/dn metres";
  parameter Real waviness(unit="1") = 2 "Exponent w of Gd(n) = Gd(n0) (n/n0)^-w";
protected
  constant Integer n = 300 "Number of line slots (the fixed maximum of lines)";
  constant Real n0(unit="1/m") = 0.1 "Reference spatial frequency of ISO 8608 [cycles/m]";
  constant Real M_lcg(unit="1") = 2147483647 "Modulus 2^31 - 1 of the Park-Miller generator";
  parameter Real Gd0(unit="m3") = 16e-6*4^(road_class - 1) "Displacement PSD Gd(n0) of the class (its geometric mean)";
  parameter Real k_min(unit="1") = ceil(n_min/dn - 1e-9) "Grid index of the lowest line, the first k with k dn >= n_min";
  parameter Real k_max(unit="1") = floor(n_max/dn + 1e-9) "Grid index of the highest line, the last k with k dn <= n_max";
  parameter Real mh(unit="1") = -waviness/2 "Exponent of the line amplitudes, A = B k^mh";
  parameter Real B(unit="m") = sqrt(2*Gd0*dn)*(dn/n0)^mh "Amplitude line k = 1 would have, sqrt(2 Gd(dn) dn)";
  // 16807^10000 mod M = 1043618065 = 15924*2^16 + 22801: x0 is 10000 states after seed + 1
  parameter Real x0(unit="1") = mod(mod((seed + 1)*15924, M_lcg)*65536 + (seed + 1)*22801, M_lcg) "State x_0 of the Park-Miller generator, 16807^10000 (seed + 1) mod M";
  // per line only the frequency, amplitude, generator state and phase angle (one angle for
  // cos and sin: one mf_sincos) are named: the exporter writes every named value out as a
  // variable of the FMU, which costs the C compilers more than repeated arithmetic (that
  // the sources' one pass of values and output derivatives merges anyway)
  parameter Real w[n](each unit="rad/s") = {2*pi*((k_min + i - 1)*dn*speed*max(0, min(1, k_max - k_min + 2 - i))) for i in 1:n} "Angular frequencies of the lines, 2 pi k dn speed with k = k_min + i - 1 (0 past the last line)";
  parameter Real A[n](each unit="m") = {sign(w[i])*B*(k_min + i - 1)^mh for i in 1:n} "Displacement amplitudes of the lines, sqrt(2 Gd(k dn) dn) (0 past the last line)";
  parameter Real x[n](each unit="1") = MountFMI.Sources.parkMillerStates(x0, n) "States x_1..x_n of the Park-Miller generator: line i has the phase x_i (2 pi / M)";
  Real th[n](each unit="rad") "Phase angles of the lines, w tau + phi, the phase phi = x (2 pi / M) (0 past the last line)";
equation
  assert(road_class >= 1 and road_class <= 8 and road_class == floor(road_class), "road_class must be an integer 1..8 (the ISO 8608 classes A..H)");
  assert(speed > 0, "speed > 0 required: the vehicle speed must be positive");
  assert(dn > 0, "dn > 0 required: the spacing of the lines must be positive");
  assert(n_min > 0 and n_max >= n_min, "0 < n_min <= n_max required: the band of spatial frequencies");
  assert(k_min >= 1 and k_max >= k_min, "no line k dn (k >= 1) falls in [n_min, n_max]: use a smaller dn");
  assert(k_max - k_min + 1 <= n, "too many lines: floor(n_max/dn) - ceil(n_min/dn) + 1 must not exceed 300, the line slots of BaseRoad; use a larger dn or a narrower band");
  assert(seed >= 0 and seed <= 2147483645 and seed == floor(seed), "seed must be an integer 0..2147483645");
  for i in 1:n loop
    th[i] = w[i]*tau + sign(w[i])*x[i]*(2*pi/M_lcg);
  end for;
  g0 = sum(A[i]*cos(th[i]) for i in 1:n);
  g1 = -sum(A[i]*w[i]*sin(th[i]) for i in 1:n);
  g2 = -sum(A[i]*w[i]^2*cos(th[i]) for i in 1:n);
  annotation(__MountFMI(role="baseExcitation", signal="road"),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>An ISO 8608 road profile under a vehicle at constant <code>speed</code>, generated inside the
FMU from its class, speed and seed (no line table to pass):</p>
<pre>    g = sum_i A[i] cos(w[i] tau + phi_i),   i = 1..k_max - k_min + 1
    k = k_min + i - 1,   k_min = ceil(n_min/dn),   k_max = floor(n_max/dn)
    w[i] = 2 pi (k dn) speed,   A[i] = sqrt(2 Gd(k dn) dn),   Gd(n) = Gd(n0) (n/n0)^-waviness
    Gd(n0) = 16e-6 4^(road_class - 1) m3 (A = 1 .. H = 8),   n0 = 0.1 cycles/m
    phi_i = x[i] (2 pi / M),   x[i] = mod(16807 x[i-1], M),   M = 2^31 - 1
    x0 = 16807^10000 (seed + 1) mod M</pre>
<p>These are the lines of <code>mountfmi.excitation.ISO8608Road</code>, whose one-sided time
PSD is <code>Gd(f/speed)/speed</code>. The phases come from the Park-Miller minimal standard
generator, started 10000 states after <code>seed + 1</code> (its first states from a small
seed are small: the largest line would start in phase for every small seed); every product
is an integer below 2^48 and <code>mod(a, M) = a - floor(a/M) M</code> is exact in IEEE double
for those, so a seed gives the same road, bit for bit, on every platform and in the harness
(<code>mountfmi.excitation.park_miller_states</code>). The road repeats every
<code>1/dn</code> metres, <code>1/(dn speed)</code> seconds.</p>
<p>The FMU has 300 line slots (the constant <code>n</code>: one FMU has a fixed set of
variables, and every slot costs evaluation and build time), so a road has at most 300 lines:
the default <code>dn = 0.01</code> cycles/m over ISO 8608's 0.011..2.83 cycles/m (282 lines,
a 100 m road) fits, <code>dn = 0.002</code> (1410 lines) does not. A slot past the last line
has frequency, amplitude and phase 0: its cos and sin return at once, so it costs about half
a line (its parameter arithmetic). <code>road_class</code> and <code>seed</code> are integers;
the parameter checks refuse anything else, a speed or <code>dn</code> that is not positive, an
empty band and too many lines. <code>v</code>, <code>a</code> are the exact derivatives of
<code>s</code>, with the envelope, delay and repetition of
<code>MountFMI.Sources.PartialBaseMotion</code>. The lines' angular frequencies
<code>w</code>, amplitudes <code>A</code> and generator states <code>x</code> are calculated
parameters, their phase angles <code>th</code> locals: in FMI 3 arrays of 300, in FMI 2
the scalars <code>w[1]</code> ... <code>w[300]</code> and so on.</p>
</html>"));
end BaseRoad;
