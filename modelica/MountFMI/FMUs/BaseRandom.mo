within MountFMI.FMUs;
model BaseRandom "Random-phase line-spectrum base motion (band-limited random, ISO 8608 road), up to 128 lines given as parameters: no inputs, motion out"
  extends MountFMI.Sources.PartialBaseMotion;
  parameter Real f[n](each unit="Hz", each quantity="Frequency", each min=0) = cat(1, {1}, zeros(n - 1)) "Frequencies of the lines";
  parameter Real A[n](each unit="m", each quantity="Length") = cat(1, {0.001}, zeros(n - 1)) "Displacement amplitudes of the lines (0: unused)";
  parameter Real phi[n](each unit="rad", each quantity="Angle") = zeros(n) "Phases of the lines (cosine convention)";
protected
  constant Integer n = 128 "Number of lines (the fixed maximum)";
  Real th[n](each unit="rad") "Phase angles of the lines";
  Real c[n](each unit="1") "cos(th)";
  Real sn[n](each unit="1") "sin(th)";
equation
  for k in 1:n loop
    th[k] = 2*pi*f[k]*tau + phi[k];
    c[k] = cos(th[k]);
    sn[k] = sin(th[k]);
  end for;
  g0 = sum(A[k]*c[k] for k in 1:n);
  g1 = -sum(A[k]*(2*pi*f[k])*sn[k] for k in 1:n);
  g2 = -sum(A[k]*(2*pi*f[k])^2*c[k] for k in 1:n);
  annotation(__MountFMI(role="baseExcitation", signal="random"),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>The same sum of cosines as <code>BaseMultisine</code>,
<code>g = sum_k A[k] cos(2 pi f[k] tau + phi[k])</code>, with up to 128 lines (parameter arrays
<code>f</code>, <code>A</code>, <code>phi</code>; <code>A[k] = 0</code>: unused):
the band-limited random signal and the ISO 8608 road of the harness
(<code>mountfmi.excitation.BandLimitedRandom</code>, <code>ISO8608Road</code>: equal or
<code>sqrt(2 G_d(n_k) dn)</code> amplitudes on a uniform grid, random phases from a seed) are
such sums, and the harness passes their lines as these parameters, so the FMU reproduces
them exactly whatever the seed. <code>v</code>, <code>a</code> are the exact derivatives of
<code>s</code>.</p>
<p>128 lines is a fixed maximum (the constant <code>n</code>: one FMU has a fixed set of
variables). In FMI 3 the lines are the array variables <code>f</code>, <code>A</code>,
<code>phi</code> (dimension 128); FMI 2 has no arrays, so there they are the 384 scalar
parameters <code>f[1]</code> ... <code>f[128]</code>, <code>A[1]</code> ... <code>A[128]</code>,
<code>phi[1]</code> ... <code>phi[128]</code>.</p>
</html>"));
end BaseRandom;
