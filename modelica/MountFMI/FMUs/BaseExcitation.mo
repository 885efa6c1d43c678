within MountFMI.FMUs;
model BaseExcitation "Sinusoidal base (road) motion as a co-simulation part: no inputs, motion out"
  extends MountFMI.Sources.PartialBaseMotion;
  parameter Real amplitude(unit="m", quantity="Length") = 0.01 "Amplitude of the base displacement";
  parameter Real frequency(unit="Hz", quantity="Frequency", min=0) = 1 "Frequency of the base displacement";
  parameter Real phase(unit="rad", quantity="Angle") = 0 "Phase of the sine at tau = 0";
protected
  Real theta(unit="rad") "Phase angle in the cosine convention";
equation
  theta = 2*pi*frequency*tau + (phase - pi/2);
  g0 = amplitude*cos(theta);
  g1 = -amplitude*(2*pi*frequency)*sin(theta);
  g2 = -amplitude*(2*pi*frequency)^2*cos(theta);
  annotation(__MountFMI(role="baseExcitation", signal="sine"),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>The road input of the article's transmissibility studies:
<code>s = offset + e(u) amplitude sin(2 pi frequency tau + phase)</code> (written as the cosine
<code>cos(2 pi frequency tau + phase - pi/2)</code> of <code>mountfmi.excitation.Sine</code>), with
<code>v</code> and <code>a</code> its exact time derivatives (explicit formulas, no states) and the
optional fade-in, fade-out, delay and repetition of
<code>MountFMI.Sources.PartialBaseMotion</code> (off by default: a plain sine from time 0).
Connect <code>s</code>, <code>v</code> to the base-flange inputs <code>s_a</code>, <code>v_a</code> of
a mount FMU or to <code>s_base</code>, <code>v_base</code> of a quarter-car FMU.</p>
</html>"));
end BaseExcitation;
