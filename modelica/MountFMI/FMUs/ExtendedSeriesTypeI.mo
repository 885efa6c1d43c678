within MountFMI.FMUs;
model ExtendedSeriesTypeI "Extended series mount type I (body - (K parallel Cd) - node - C - base) as a force element"
  parameter Real K(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 16000 "Main spring stiffness";
  parameter Real C(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 1000 "Main damper coefficient";
  parameter Real Cd(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 1000 "Sub-mount damper coefficient, parallel to the main spring";
  input Real s_a(unit="m", quantity="Length") "Position of the base flange (flange_a)";
  input Real v_a(unit="m/s", quantity="Velocity") "Velocity of the base flange, der(s_a)";
  input Real s_b(unit="m", quantity="Length") "Position of the body flange (flange_b)";
  input Real v_b(unit="m/s", quantity="Velocity") "Velocity of the body flange, der(s_b)";
  output Real f_a(unit="N", quantity="Force") "Force the mount applies to the base (+ in +s direction)";
  output Real f_b(unit="N", quantity="Force") "Force the mount applies to the body (+ in +s direction)";
  MountFMI.Mounts.ExtendedSeriesTypeI mount(K=K, C=C, Cd=Cd) "The mount";
  MountFMI.Sources.Position base "Moves the base flange of the mount to s_a";
  MountFMI.Sources.Position body "Moves the body flange of the mount to s_b";
equation
  base.s_ref = s_a;
  body.s_ref = s_b;
  connect(base.flange, mount.flange_a);
  connect(mount.flange_b, body.flange);
  f_a = -mount.flange_a.f;
  f_b = -mount.flange_b.f;
  annotation(__MountFMI(mount="typeI", role="forceElement", inputDerivatives(s_a = v_a, s_b = v_b)),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>The mount <code>Mounts.ExtendedSeriesTypeI</code> as a force element for co-simulation: the importer
supplies the motion of both flanges, the FMU returns the forces.</p>
<ul>
<li>Inputs: <code>s_a</code>, <code>v_a</code> (base flange), <code>s_b</code>, <code>v_b</code>
(body flange); positions in m, velocities in m/s.</li>
<li>Outputs: <code>f_b</code>, the force the mount applies to the body, and <code>f_a = -f_b</code>,
the force it applies to the base; both in N, positive in the +s direction. Inside,
<code>f_b = -mount.flange_b.f</code> (the flow variable is the cut force <i>into</i> the mount).</li>
<li>In the Laplace domain <code>F_b(s) = -k(s) (S_b(s) - S_a(s))</code> with
<i>k(s) = (K + Cd s) C s / (K + (Cd + C) s)</i>.</li>
</ul>
<p>Static stiffness zero. One state, the relative position of one of the two dampers; the other damper's is the prescribed flange distance minus it, so the dampers need the relative flange velocity v_b - v_a, which the exporter takes from the velocity inputs.</p>
<p>The velocity inputs are declared as derivatives of the position inputs by
<code>__MountFMI(inputDerivatives(s_a = v_a, s_b = v_b))</code>.</p>
</html>"));
end ExtendedSeriesTypeI;
