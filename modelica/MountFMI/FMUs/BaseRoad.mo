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
  constant Real n0(unit="1/m") = 0.1 "Reference spatial frequency of ISO 8608 [cycles/m]";
  constant Real M_lcg(unit="1") = 2147483647 "Modulus 2^31 - 1 of the Park-Miller generator";
  parameter Real Gd0(unit="m3") = 16e-6*4^(road_class - 1) "Displacement PSD Gd(n0) of the class (its geometric mean)";
  parameter Real k_min(unit="1") = ceil(n_min/dn - 1e-9) "Grid index of the lowest line, the first k with k dn >= n_min";
  parameter Real k_max(unit="1") = floor(n_max/dn + 1e-9) "Grid index of the highest line, the last k with k dn <= n_max";
  parameter Real n_lines(unit="1") = k_max - k_min + 1 "Number of lines of the road";
  parameter Real x0(unit="1") = mod(mod((seed + 1)*15924, M_lcg)*65536 + (seed + 1)*22801, M_lcg) "State x_0 of the Park-Miller generator, 16807^10000 (seed + 1) mod M";
  parameter Real mh(unit="1") = -waviness/2 "Exponent of the line amplitudes, A = B k^mh";
  parameter Real B(unit="m") = sqrt(2*Gd0*dn)*(dn/n0)^mh "Amplitude line k = 1 would have, sqrt(2 Gd(dn) dn)";
  parameter Real xs0(unit="1") = x0 "Generator state before line 1, x_0";
  parameter Real xs1(unit="1") = mod(mod(x0*27727, M_lcg)*65536 + x0*12888, M_lcg) "Generator state x_25 = 16807^25 x_0 mod M";
  parameter Real xs2(unit="1") = mod(mod(x0*14300, M_lcg)*65536 + x0*21557, M_lcg) "Generator state x_50 = 16807^50 x_0 mod M";
  parameter Real xs3(unit="1") = mod(mod(x0*17358, M_lcg)*65536 + x0*49977, M_lcg) "Generator state x_75 = 16807^75 x_0 mod M";
  parameter Real xs4(unit="1") = mod(mod(x0*13611, M_lcg)*65536 + x0*42648, M_lcg) "Generator state x_100 = 16807^100 x_0 mod M";
  parameter Real xs5(unit="1") = mod(mod(x0*880, M_lcg)*65536 + x0*44715, M_lcg) "Generator state x_125 = 16807^125 x_0 mod M";
  parameter Real xs6(unit="1") = mod(mod(x0*16007, M_lcg)*65536 + x0*42254, M_lcg) "Generator state x_150 = 16807^150 x_0 mod M";
  parameter Real xs7(unit="1") = mod(mod(x0*2328, M_lcg)*65536 + x0*40036, M_lcg) "Generator state x_175 = 16807^175 x_0 mod M";
  parameter Real xs8(unit="1") = mod(mod(x0*27023, M_lcg)*65536 + x0*44824, M_lcg) "Generator state x_200 = 16807^200 x_0 mod M";
  parameter Real xs9(unit="1") = mod(mod(x0*23377, M_lcg)*65536 + x0*27695, M_lcg) "Generator state x_225 = 16807^225 x_0 mod M";
  parameter Real xs10(unit="1") = mod(mod(x0*20196, M_lcg)*65536 + x0*37275, M_lcg) "Generator state x_250 = 16807^250 x_0 mod M";
  parameter Real xs11(unit="1") = mod(mod(x0*22680, M_lcg)*65536 + x0*65084, M_lcg) "Generator state x_275 = 16807^275 x_0 mod M";
  MountFMI.Sources.RoadLines l0(k0=k_min - 1, k_max=k_max, xs=xs0, dn=dn, speed=speed, B=B, mh=mh) "Lines 1..25";
  MountFMI.Sources.RoadLines l1(k0=k_min + 24, k_max=k_max, xs=xs1, dn=dn, speed=speed, B=B, mh=mh) "Lines 26..50";
  MountFMI.Sources.RoadLines l2(k0=k_min + 49, k_max=k_max, xs=xs2, dn=dn, speed=speed, B=B, mh=mh) "Lines 51..75";
  MountFMI.Sources.RoadLines l3(k0=k_min + 74, k_max=k_max, xs=xs3, dn=dn, speed=speed, B=B, mh=mh) "Lines 76..100";
  MountFMI.Sources.RoadLines l4(k0=k_min + 99, k_max=k_max, xs=xs4, dn=dn, speed=speed, B=B, mh=mh) "Lines 101..125";
  MountFMI.Sources.RoadLines l5(k0=k_min + 124, k_max=k_max, xs=xs5, dn=dn, speed=speed, B=B, mh=mh) "Lines 126..150";
  MountFMI.Sources.RoadLines l6(k0=k_min + 149, k_max=k_max, xs=xs6, dn=dn, speed=speed, B=B, mh=mh) "Lines 151..175";
  MountFMI.Sources.RoadLines l7(k0=k_min + 174, k_max=k_max, xs=xs7, dn=dn, speed=speed, B=B, mh=mh) "Lines 176..200";
  MountFMI.Sources.RoadLines l8(k0=k_min + 199, k_max=k_max, xs=xs8, dn=dn, speed=speed, B=B, mh=mh) "Lines 201..225";
  MountFMI.Sources.RoadLines l9(k0=k_min + 224, k_max=k_max, xs=xs9, dn=dn, speed=speed, B=B, mh=mh) "Lines 226..250";
  MountFMI.Sources.RoadLines l10(k0=k_min + 249, k_max=k_max, xs=xs10, dn=dn, speed=speed, B=B, mh=mh) "Lines 251..275";
  MountFMI.Sources.RoadLines l11(k0=k_min + 274, k_max=k_max, xs=xs11, dn=dn, speed=speed, B=B, mh=mh) "Lines 276..300";
equation
  assert(road_class >= 1 and road_class <= 8 and road_class == floor(road_class), "road_class must be an integer 1..8 (the ISO 8608 classes A..H)");
  assert(speed > 0, "speed > 0 required: the vehicle speed must be positive");
  assert(dn > 0, "dn > 0 required: the spacing of the lines must be positive");
  assert(n_min > 0 and n_max >= n_min, "0 < n_min <= n_max required: the band of spatial frequencies");
  assert(k_min >= 1 and k_max >= k_min, "no line k dn (k >= 1) falls in [n_min, n_max]: use a smaller dn");
  assert(n_lines <= 300, "too many lines: floor(n_max/dn) - ceil(n_min/dn) + 1 must not exceed 300, the line slots of BaseRoad; use a larger dn or a narrower band");
  assert(seed >= 0 and seed <= 2147483645 and seed == floor(seed), "seed must be an integer 0..2147483645");
  l0.tau = tau;
  l1.tau = tau;
  l2.tau = tau;
  l3.tau = tau;
  l4.tau = tau;
  l5.tau = tau;
  l6.tau = tau;
  l7.tau = tau;
  l8.tau = tau;
  l9.tau = tau;
  l10.tau = tau;
  l11.tau = tau;
  g0 = l0.y0 + l1.y0 + l2.y0 + l3.y0 + l4.y0 + l5.y0 + l6.y0 + l7.y0 + l8.y0 + l9.y0 + l10.y0 + l11.y0;
  g1 = l0.y1 + l1.y1 + l2.y1 + l3.y1 + l4.y1 + l5.y1 + l6.y1 + l7.y1 + l8.y1 + l9.y1 + l10.y1 + l11.y1;
  g2 = l0.y2 + l1.y2 + l2.y2 + l3.y2 + l4.y2 + l5.y2 + l6.y2 + l7.y2 + l8.y2 + l9.y2 + l10.y2 + l11.y2;
  annotation(__MountFMI(role="baseExcitation", signal="road"),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>An ISO 8608 road profile under a vehicle at constant <code>speed</code>, generated inside the
FMU from its class, speed and seed (no line table to pass):</p>
<pre>    g = sum_i A_i cos(w_i tau + phi_i),   i = 1..n,   n = k_max - k_min + 1
    k = k_min + i - 1,   k_min = ceil(n_min/dn),   k_max = floor(n_max/dn)
    n_i = k dn,   w_i = 2 pi n_i speed,   A_i = sqrt(2 Gd(n_i) dn),   Gd(n) = Gd(n0) (n/n0)^-waviness
    Gd(n0) = 16e-6 4^(road_class - 1) m3 (A = 1 .. H = 8),   n0 = 0.1 cycles/m
    phi_i = x_i (2 pi / M),   x_i = mod(16807 x_(i-1), M),   M = 2^31 - 1
    x_0 = 16807^10000 (seed + 1) mod M</pre>
<p>These are the lines of <code>mountfmi.excitation.ISO8608Road</code>, whose one-sided time
PSD is <code>Gd(f/speed)/speed</code>. The phases come from the Park-Miller minimal standard
generator, started 10000 states after <code>seed + 1</code> (its first states from a small
seed are small: the largest line would start in phase for every small seed); every step is
an integer operation below 2^48, exact in IEEE double, so a seed
gives the same road, bit for bit, on every platform and in the harness
(<code>mountfmi.excitation.park_miller_states</code>). The road repeats every
<code>1/dn</code> metres, <code>1/(dn speed)</code> seconds.</p>
<p>The FMU has 300 line slots (12 <code>Sources.RoadLines</code> of 25: one FMU has a fixed
set of scalar variables, and every slot costs evaluation and build time), so a road has at
most 300 lines: the default <code>dn = 0.01</code> cycles/m over ISO 8608's 0.011..2.83
cycles/m (282 lines, a 100 m road) fits, <code>dn = 0.002</code> (1410 lines) does not.
Slots past the last line have frequency, amplitude and phase 0: their cos and sin return
at once, so they cost about half a line (the parameter arithmetic).
<code>road_class</code> and <code>seed</code> are integers; the parameter checks refuse
anything else, a speed or <code>dn</code> that is not positive, an empty band and too many
lines. <code>v</code>, <code>a</code> are the exact derivatives of <code>s</code>, with the
envelope, delay and repetition of <code>MountFMI.Sources.PartialBaseMotion</code>.</p>
</html>"));
end BaseRoad;
