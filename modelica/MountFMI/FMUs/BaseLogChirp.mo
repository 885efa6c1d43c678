within MountFMI.FMUs;
model BaseLogChirp "Exponential (logarithmic) sine sweep as base motion: no inputs, motion out"
  extends MountFMI.Sources.PartialBaseMotion;
  parameter Real f0(unit="Hz", quantity="Frequency", min=0) = 0.5 "Frequency at tau = 0";
  parameter Real f1(unit="Hz", quantity="Frequency", min=0) = 50 "Frequency at tau = duration";
  parameter Real duration(unit="s", quantity="Time", min=0) = 20 "Sweep time from f0 to f1";
  parameter Real amplitude(unit="m", quantity="Length") = 1e-3 "Amplitude of the base displacement";
  parameter Real phase(unit="rad", quantity="Angle") = 0 "Phase at tau = 0";
protected
  Real L(unit="s") "Time constant of the sweep, duration / ln(f1 / f0)";
  Real w(unit="rad/s") "Instantaneous angular frequency 2 pi f0 exp(tau / L)";
  Real ph(unit="rad") "Phase 2 pi f0 L (exp(tau / L) - 1) + phase";
equation
  L = duration/log(f1/f0);
  w = 2*pi*f0*exp(tau/L);
  ph = 2*pi*f0*L*(exp(tau/L) - 1) + phase;
  g0 = amplitude*sin(ph);
  g1 = amplitude*cos(ph)*w;
  g2 = amplitude*(cos(ph)*(w/L) - sin(ph)*w^2);
  annotation(__MountFMI(role="baseExcitation", signal="logChirp"),
    experiment(StartTime=0, StopTime=20, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>The sweep of <code>mountfmi.excitation.LogChirp</code>:
<code>g = amplitude sin(phi(tau) + phase)</code>, <code>f(tau) = f0 exp(tau / L)</code>,
<code>L = duration / ln(f1 / f0)</code>, <code>phi = 2 pi f0 L (exp(tau / L) - 1)</code>: equal
time per octave. With the envelope, delay and repetition of
<code>MountFMI.Sources.PartialBaseMotion</code> it makes the harness's chirp bursts
(a faded sweep and a quiet tail, repeated). <code>v</code>, <code>a</code> are the exact
derivatives of <code>s</code>.</p>
</html>"));
end BaseLogChirp;
