within MountFMI.FMUs;
model BaseLinearChirp "Linear sine sweep as base motion: no inputs, motion out"
  extends MountFMI.Sources.PartialBaseMotion;
  parameter Real f0(unit="Hz", quantity="Frequency", min=0) = 0.5 "Frequency at tau = 0";
  parameter Real f1(unit="Hz", quantity="Frequency", min=0) = 50 "Frequency at tau = duration";
  parameter Real duration(unit="s", quantity="Time", min=0) = 20 "Sweep time from f0 to f1";
  parameter Real amplitude(unit="m", quantity="Length") = 1e-3 "Amplitude of the base displacement";
  parameter Real phase(unit="rad", quantity="Angle") = 0 "Phase at tau = 0";
protected
  Real k(unit="Hz/s") "Sweep rate (f1 - f0) / duration";
  Real w(unit="rad/s") "Instantaneous angular frequency 2 pi (f0 + k tau)";
  Real ph(unit="rad") "Phase 2 pi (f0 tau + k tau^2 / 2) + phase";
equation
  k = (f1 - f0)/duration;
  w = 2*pi*(f0 + k*tau);
  ph = 2*pi*(f0*tau + 0.5*k*(tau*tau)) + phase;
  g0 = amplitude*sin(ph);
  g1 = amplitude*cos(ph)*w;
  g2 = amplitude*(cos(ph)*(2*pi*k) - sin(ph)*w^2);
  annotation(__MountFMI(role="baseExcitation", signal="linearChirp"),
    experiment(StartTime=0, StopTime=20, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>The sweep of <code>mountfmi.excitation.LinearChirp</code>:
<code>g = amplitude sin(phi(tau) + phase)</code>, <code>f(tau) = f0 + (f1 - f0) tau / duration</code>,
<code>phi = 2 pi (f0 tau + (f1 - f0) tau^2 / (2 duration))</code>; envelope, delay and repetition
of <code>MountFMI.Sources.PartialBaseMotion</code>. <code>v</code>, <code>a</code> are the exact
derivatives of <code>s</code>.</p>
</html>"));
end BaseLinearChirp;
