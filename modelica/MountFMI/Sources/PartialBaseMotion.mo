within MountFMI.Sources;
partial model PartialBaseMotion "Base motion s, v = der(s), a = der(v) as formulas of time, with a C^3 fade-in/out, a delay and repetition"
  parameter Real offset(unit="m", quantity="Length") = 0 "Mean base position (added after the envelope)";
  parameter Real fade_in(unit="s", quantity="Time", min=0) = 0 "Length of the C^3 fade-in from u = 0 (0: none)";
  parameter Real t_off(unit="s", quantity="Time") = -1 "Start of the C^3 fade-out (negative: no fade-out)";
  parameter Real fade_out(unit="s", quantity="Time", min=0) = 0 "Length of the fade-out (0: a step at t_off)";
  parameter Real delay(unit="s", quantity="Time") = 0 "The signal g is evaluated at tau = u - delay";
  parameter Real period(unit="s", quantity="Time", min=0) = 0 "Repeat everything every period: u = mod(time, period) (0: u = time)";
  output Real s(unit="m", quantity="Length") "Base position";
  output Real v(unit="m/s", quantity="Velocity") "Base velocity (exact derivative of s)";
  output Real a(unit="m/s2", quantity="Acceleration") "Base acceleration (exact derivative of v)";
protected
  constant Real pi(unit="1") = 3.14159265358979323846 "Ratio of a circle's circumference to its diameter";
  Real u(unit="s") "Time seen by the envelope";
  Real tau(unit="s") "Time seen by the signal g";
  Real g0(unit="m") "The signal, set by the extending class";
  Real g1(unit="m/s") "First time derivative of g0, set by the extending class";
  Real g2(unit="m/s2") "Second time derivative of g0, set by the extending class";
  Real T_in(unit="s") "fade_in, or 1 when there is no fade-in (a safe divisor)";
  Real x_in(unit="1") "Progress of the fade-in";
  Real r0(unit="1") "Fade-in ramp";
  Real r1(unit="1/s") "Its first derivative";
  Real r2(unit="1/s2") "Its second derivative";
  Real T_off(unit="s") "fade_out, or 1 when there is no fade-out (a safe divisor)";
  Real x_off(unit="1") "Progress of the fade-out";
  Real b0(unit="1") "1 minus the fade-out ramp";
  Real b1(unit="1/s") "Its first derivative";
  Real b2(unit="1/s2") "Its second derivative";
  Real e0(unit="1") "Envelope r b";
  Real e1(unit="1/s") "Its first derivative";
  Real e2(unit="1/s2") "Its second derivative";
equation
  u = if period > 0 then mod(time, period) else time;
  tau = u - delay;
  // C^3 smoothstep S(x) = x^4 (35 - 84 x + 70 x^2 - 20 x^3), S' = 140 x^3 (1 - x)^3,
  // S'' = 420 x^2 (1 - x)^2 (1 - 2 x): mountfmi.excitation.Faded's envelope
  T_in = if fade_in > 0 then fade_in else 1;
  x_in = u/T_in;
  r0 = if fade_in > 0 then (if x_in >= 1 then 1 else if x_in > 0 then x_in^4*(35 + x_in*(-84 + x_in*(70 - 20*x_in))) else 0) else (if u >= 0 then 1 else 0);
  r1 = if fade_in > 0 and x_in > 0 and x_in < 1 then 140*x_in^3*(1 - x_in)^3/T_in else 0;
  r2 = if fade_in > 0 and x_in > 0 and x_in < 1 then 420*x_in^2*(1 - x_in)^2*(1 - 2*x_in)/T_in^2 else 0;
  T_off = if fade_out > 0 then fade_out else 1;
  x_off = (u - t_off)/T_off;
  b0 = if t_off < 0 then 1 else if fade_out > 0 then (if x_off >= 1 then 0 else if x_off > 0 then 1 - x_off^4*(35 + x_off*(-84 + x_off*(70 - 20*x_off))) else 1) else (if u >= t_off then 0 else 1);
  b1 = if t_off >= 0 and fade_out > 0 and x_off > 0 and x_off < 1 then -140*x_off^3*(1 - x_off)^3/T_off else 0;
  b2 = if t_off >= 0 and fade_out > 0 and x_off > 0 and x_off < 1 then -420*x_off^2*(1 - x_off)^2*(1 - 2*x_off)/T_off^2 else 0;
  e0 = r0*b0;
  e1 = r1*b0 + r0*b1;
  e2 = r2*b0 + 2*r1*b1 + r0*b2;
  // Leibniz: the derivatives of e g
  s = offset + e0*g0;
  v = e1*g0 + e0*g1;
  a = e2*g0 + 2*e1*g1 + e0*g2;
  annotation(Documentation(info="<html>
<p>What every base-motion source of <code>MountFMI.FMUs</code> shares: the extending class sets
the signal <code>g0</code> and its exact derivatives <code>g1</code>, <code>g2</code> at the time
<code>tau</code>; this class multiplies them by an envelope <code>e(u)</code> (a C<sup>3</sup>
smoothstep fade-in over <code>fade_in</code> from <code>u = 0</code> and, when
<code>t_off &ge; 0</code>, a fade-out over <code>fade_out</code> from <code>t_off</code>) and
gives</p>
<pre>    s = offset + e g,   v = e' g + e g',   a = e'' g + 2 e' g' + e g''
    u = mod(time, period) (time when period = 0),   tau = u - delay</pre>
<p>so <code>v = der(s)</code> and <code>a = der(v)</code> exactly, as the mounts need. These are
the formulas of the harness's signal wrappers (<code>mountfmi.excitation</code>:
<code>Repeated(Faded(Shifted(signal, delay), fade_in, 0, t_off, fade_out), period)</code>).
Parameters at their defaults leave the signal unchanged.</p>
</html>"));
end PartialBaseMotion;
