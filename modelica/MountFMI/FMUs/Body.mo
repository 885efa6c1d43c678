within MountFMI.FMUs;
model Body "Body (sprung mass M) as a co-simulation part: force in, motion out"
  parameter Real M(unit="kg", quantity="Mass", min=0) = 250 "Sprung (body) mass";
  input Real f(unit="N", quantity="Force") "Force on the mass (+ in +s direction), e.g. the f_b output of a mount FMU";
  output Real s(unit="m", quantity="Length") "Position of the mass";
  output Real v(unit="m/s", quantity="Velocity") "Velocity of the mass";
  output Real a(unit="m/s2", quantity="Acceleration") "Acceleration of the mass";
  MountFMI.Components.Mass mass(m=M) "The sprung mass";
  MountFMI.Sources.Force force "Applies the input force to the mass";
equation
  force.f = f;
  connect(force.flange, mass.flange_a);
  s = mass.s;
  v = mass.v;
  a = mass.a;
  annotation(__MountFMI(role="body"),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>The body of the quarter car for co-simulation: <i>M a = f</i>. Connect its outputs
<code>s</code>, <code>v</code> to the body-flange inputs <code>s_b</code>, <code>v_b</code> of a
mount FMU and that FMU's output <code>f_b</code> to <code>f</code>. States <code>mass.s</code>
and <code>mass.v</code>, starting at zero.</p>
<p>The output <code>a</code> depends directly on the input <code>f</code> (direct feedthrough):
in a co-simulation loop use <code>s</code> and <code>v</code>, which do not.</p>
</html>"));
end Body;
