within MountFMI.FMUs;
model BaseMultisine "Multisine base motion, up to 32 lines given as parameters: no inputs, motion out"
  extends MountFMI.Sources.PartialBaseMotion;
  parameter Real f[n](each unit="Hz", each quantity="Frequency", each min=0) = cat(1, {1}, zeros(n - 1)) "Frequencies of the lines";
  parameter Real A[n](each unit="m", each quantity="Length") = cat(1, {0.001}, zeros(n - 1)) "Displacement amplitudes of the lines (0: unused)";
  parameter Real phi[n](each unit="rad", each quantity="Angle") = zeros(n) "Phases of the lines (cosine convention)";
protected
  constant Integer n = 32 "Number of lines (the fixed maximum)";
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
  annotation(__MountFMI(role="baseExcitation", signal="multisine"),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>A sum of cosines <code>g = sum_k A[k] cos(2 pi f[k] tau + phi[k])</code>, k = 1..32 (the
parameter arrays <code>f</code>, <code>A</code>, <code>phi</code>; a line with
<code>A[k] = 0</code> is unused), the formula of <code>mountfmi.excitation.Multisine</code> (and of
every line-spectrum signal of the harness), with the envelope, delay and repetition of
<code>MountFMI.Sources.PartialBaseMotion</code>. <code>v</code>, <code>a</code> are the exact
derivatives of <code>s</code>.</p>
<p>32 lines is a fixed maximum (the constant <code>n</code>: one FMU has a fixed set of
variables); <code>BaseRandom</code> takes up to 128. In FMI 3 the lines are the array variables
<code>f</code>, <code>A</code>, <code>phi</code> (dimension 32); FMI 2 has no arrays, so there they
are the 96 scalar parameters <code>f[1]</code> ... <code>f[32]</code>, <code>A[1]</code> ...
<code>A[32]</code>, <code>phi[1]</code> ... <code>phi[32]</code>.</p>
</html>"));
end BaseMultisine;
