within MountFMI.FMUs;
model BaseExcitation "Sinusoidal base (road) motion as a co-simulation part: no inputs, motion out"
  parameter Real amplitude(unit="m", quantity="Length") = 0.01 "Amplitude of the base displacement";
  parameter Real frequency(unit="Hz", quantity="Frequency", min=0) = 1 "Frequency of the base displacement";
  parameter Real phase(unit="rad", quantity="Angle") = 0 "Phase of the sine at time = 0";
  parameter Real offset(unit="m", quantity="Length") = 0 "Mean base position";
  output Real s(unit="m", quantity="Length") "Base position";
  output Real v(unit="m/s", quantity="Velocity") "Base velocity";
  output Real a(unit="m/s2", quantity="Acceleration") "Base acceleration";
  MountFMI.Sources.SineMotion sine(amplitude=amplitude, frequency=frequency, phase=phase, offset=offset) "The sinusoidal motion";
equation
  s = sine.s;
  v = sine.v;
  a = sine.a;
  annotation(__MountFMI(role="baseExcitation"),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>The road input of the article's transmissibility studies:
<code>s = offset + amplitude sin(2 pi frequency time + phase)</code>, with <code>v</code> and
<code>a</code> its exact time derivatives (explicit formulas, no states). Connect
<code>s</code>, <code>v</code> to the base-flange inputs <code>s_a</code>, <code>v_a</code> of a
mount FMU or to <code>s_base</code>, <code>v_base</code> of a quarter-car FMU.</p>
</html>"));
end BaseExcitation;
