within MountFMI.FMUs;
model TwoMassQuarterCarTypeII "Two-mass quarter car with the extended series mount type II: road motion in; body, wheel, travel and tyre load out"
  parameter Real M(unit="kg", quantity="Mass", min=0) = 250 "Sprung (body) mass";
  parameter Real K(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 16000 "Main spring stiffness";
  parameter Real C(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 1000 "Main damper coefficient";
  parameter Real Kd(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 8000 "Sub-mount spring stiffness, parallel to the main damper";
  parameter Real m_u(unit="kg", quantity="Mass", min=0) = 40 "Unsprung (wheel) mass";
  parameter Real kt(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 200000 "Vertical tyre stiffness";
  parameter Real ct(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 50 "Vertical tyre damping";
  parameter Real g(unit="m/s2", quantity="Acceleration", min=0) = 0 "Gravitational acceleration (0: no gravity, as in the article; 9.81 for the static load)";
  input Real s_road(unit="m", quantity="Length") "Road position under the tyre";
  input Real v_road(unit="m/s", quantity="Velocity") "Road velocity, der(s_road)";
  output Real s_body(unit="m", quantity="Length") "Body position";
  output Real a_body(unit="m/s2", quantity="Acceleration") "Body acceleration";
  output Real s_wheel(unit="m", quantity="Length") "Wheel (unsprung mass) position";
  output Real travel(unit="m", quantity="Length") "Suspension travel, s_body - s_wheel";
  output Real f_tyre(unit="N", quantity="Force") "Force the tyre applies to the wheel (+ upwards): dynamic tyre load (plus (M + m_u) g when g > 0)";
  MountFMI.Vehicles.TwoMassQuarterCar car(M=M, m_u=m_u, kt=kt, ct=ct, g=g, redeclare model Mount = MountFMI.Mounts.ExtendedSeriesTypeII(K=K, C=C, Kd=Kd)) "Two-mass quarter car with the ExtendedSeriesTypeII mount";
  MountFMI.Sources.Position road "Moves the tyre contact point to s_road";
equation
  road.s_ref = s_road;
  connect(road.flange, car.flange_road);
  s_body = car.body.s;
  a_body = car.body.a;
  s_wheel = car.wheel.s;
  travel = car.travel;
  f_tyre = car.f_tyre;
  annotation(__MountFMI(mount="typeII", role="twoMassQuarterCar", inputDerivatives(s_road = v_road)),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>The two-mass quarter car (<code>Vehicles.TwoMassQuarterCar</code>) with the mount <code>Mounts.ExtendedSeriesTypeII</code>,
<i>k(s) = K (Kd + C s) / (K + Kd + C s)</i>, in one FMU: body <i>M</i> on the mount, wheel <i>m_u</i> on the tyre
(<i>kt</i>, <i>ct</i>), tyre on the road input.</p>
<ul>
<li>Inputs: <code>s_road</code> [m], <code>v_road</code> [m/s] (road motion under the tyre; <code>v_road</code>
is declared as <code>der(s_road)</code> by <code>__MountFMI(inputDerivatives(s_road = v_road))</code>; the tyre
damper uses it).</li>
<li>Outputs: <code>s_body</code>, <code>a_body</code> (ride comfort), <code>s_wheel</code>,
<code>travel</code> = <code>s_body - s_wheel</code> (suspension working space) and <code>f_tyre</code>, the
force of the tyre on the wheel (road holding).</li>
<li>Closed forms with <i>D(s) = M s^2 k(s) + (M s^2 + k(s))(m_u s^2 + kt + ct s)</i>:
<i>X/R = k(s)(kt + ct s)/D</i>, travel<i>/R = -M s^2 (kt + ct s)/D</i>,
<i>F_tyre/R = (kt + ct s)(1 - W/R)</i> (<code>python/mountfmi/vehicle/twomass.py</code>).</li>
<li>Static load (set <code>g</code> = 9.81): k(0) = K Kd / (K + Kd): the travel settles at -M g (1/K + 1/Kd); the tyre deflects by (M + m_u) g / kt.</li>
</ul>
<p>Default wheel and tyre: <i>m_u</i> = 40 kg, <i>kt</i> = 200 kN/m, <i>ct</i> = 50 N s/m, typical
passenger-car corner values of quarter-car ride studies (a body-to-wheel mass ratio of about 6 to 10
and a tyre about ten times stiffer than the suspension, as in Gillespie, <i>Fundamentals of Vehicle
Dynamics</i>, SAE 1992, ch. 5, and Wong, <i>Theory of Ground Vehicles</i>, ch. 7). With the article's
body (<i>M</i> = 250 kg, <i>K</i> = 16 kN/m) they put the body mode near 1.2 Hz and the wheel-hop mode near
sqrt((kt + K)/m_u)/(2 pi) = 11.7 Hz, the classic 1 Hz / 10 Hz separation of a passenger car.</p>
</html>"));
end TwoMassQuarterCarTypeII;
