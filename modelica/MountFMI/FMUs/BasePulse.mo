within MountFMI.FMUs;
model BasePulse "Hammer-like base displacement pulse amplitude sin^4(pi (tau - start) / contact_time): no inputs, motion out"
  extends MountFMI.Sources.PartialBaseMotion;
  parameter Real amplitude(unit="m", quantity="Length") = 1e-3 "Peak base displacement";
  parameter Real contact_time(unit="s", quantity="Time", min=0) = 0.05 "Length of the pulse";
  parameter Real start(unit="s", quantity="Time") = 0.1 "Start of the pulse";
protected
  Real p(unit="s") "Time into the pulse";
  Real w1(unit="rad/s") "2 pi / contact_time";
  Real w2(unit="rad/s") "4 pi / contact_time";
equation
  p = tau - start;
  w1 = 2*pi*1/contact_time;
  w2 = 2*pi*2/contact_time;
  // sin^4 x = 3/8 - cos(2 x) / 2 + cos(4 x) / 8 (mountfmi.excitation.Pulse)
  g0 = if p > 0 and p < contact_time then amplitude*(3/8 - 0.5*cos(w1*p) + 0.125*cos(w2*p)) else 0;
  g1 = if p > 0 and p < contact_time then amplitude*(0.5*w1*sin(w1*p) - 0.125*w2*sin(w2*p)) else 0;
  g2 = if p > 0 and p < contact_time then amplitude*(0.5*w1^2*cos(w1*p) - 0.125*w2^2*cos(w2*p)) else 0;
  annotation(__MountFMI(role="baseExcitation", signal="pulse"),
    experiment(StartTime=0, StopTime=0.5, Tolerance=1e-8, Interval=0.0005),
    Documentation(info="<html>
<p>The base pulse of the impulse method (<code>mountfmi.excitation.Pulse</code>,
kind displacement): <code>g = amplitude sin<sup>4</sup>(pi (tau - start) / contact_time)</code>
during the contact, 0 outside. Not a half-sine: a half-sine displacement has a velocity jump
and a Dirac acceleration at contact; sin<sup>4</sup> is zero with its first three
derivatives at both ends (C<sup>3</sup>), so <code>s</code>, <code>v</code>, <code>a</code> stay
finite and continuous, with the flat spectrum of a hammer up to about
<code>1 / contact_time</code>. <code>v</code>, <code>a</code> are the exact derivatives of
<code>s</code>.</p>
</html>"));
end BasePulse;
