within MountFMI.Vehicles;
model TwoMassQuarterCar "Two-mass quarter car: body M on a replaceable mount, wheel m_u on a linear tyre, road at flange_road"
  parameter Real M(unit="kg", quantity="Mass", min=0) = 250 "Sprung (body) mass";
  parameter Real m_u(unit="kg", quantity="Mass", min=0) = 40 "Unsprung (wheel) mass";
  parameter Real kt(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 200000 "Vertical tyre stiffness";
  parameter Real ct(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 50 "Vertical tyre damping";
  parameter Real g(unit="m/s2", quantity="Acceleration", min=0) = 0 "Gravitational acceleration (0: no gravity, as in the article; 9.81: the weights load mount and tyre)";
  replaceable model Mount = MountFMI.Mounts.ParallelMount constrainedby MountFMI.Interfaces.PartialMount "Mount between wheel and body";
  MountFMI.Interfaces.Flange_a flange_road "Road: the tyre contact point (drive it with a position source)";
  MountFMI.Components.Tyre tyre(kt=kt, ct=ct) "Tyre between road and wheel";
  MountFMI.Components.Mass wheel(m=m_u) "Unsprung mass (wheel, hub, brake, share of the links)";
  Mount mount "Suspension mount (flange_a wheel side, flange_b body side)";
  MountFMI.Components.Mass body(m=M) "Sprung mass (body)";
  MountFMI.Sources.Force weightBody "Weight of the body, -M g";
  MountFMI.Sources.Force weightWheel "Weight of the wheel, -m_u g";
  Real f_body(unit="N", quantity="Force") "Force the mount applies to the body (+ upwards)";
  Real f_tyre(unit="N", quantity="Force") "Force the tyre applies to the wheel (+ upwards): the dynamic tyre load, plus the static load (M + m_u) g when g > 0";
  Real travel(unit="m", quantity="Length") "Suspension travel: body position minus wheel position (= mount.s_rel)";
equation
  weightBody.f = -M*g;
  weightWheel.f = -m_u*g;
  f_body = -mount.flange_b.f;
  f_tyre = -tyre.flange_b.f;
  travel = body.s - wheel.s;
  connect(flange_road, tyre.flange_a);
  connect(tyre.flange_b, wheel.flange_a);
  connect(wheel.flange_b, mount.flange_a);
  connect(mount.flange_b, body.flange_a);
  connect(weightBody.flange, body.flange_b);
  connect(weightWheel.flange, wheel.flange_a);
  annotation(Documentation(info="<html>
<p>The quarter car with a wheel, which the article leaves out: the body (sprung mass <i>M</i>)
sits on the mount, the mount on the wheel (unsprung mass <i>m_u</i>), the wheel on the tyre
(<i>kt</i>, <i>ct</i>), the tyre on the road <i>r</i>. With body <i>x</i>, wheel <i>w</i> and the
mount's dynamic stiffness <i>k(s)</i> (the mount's force depends only on <i>x - w</i>):</p>
<pre>    M s^2 X   = -k(s) (X - W)
    m_u s^2 W =  k(s) (X - W) - (kt + ct s) (W - R).</pre>
<p>Outputs of interest: <code>travel</code> = <i>x - w</i> (suspension working space),
<code>f_tyre</code> = <i>(kt + ct s)(R - W)</i> (dynamic tyre load, road holding) and the body
acceleration (ride comfort). The closed forms are in <code>python/mountfmi/vehicle/twomass.py</code>.</p>
<p>Gravity: <code>g</code> = 0 by default (the article's convention, displacements from the
static equilibrium). With <code>g</code> = 9.81 the weights <i>-M g</i> on the body and
<i>-m_u g</i> on the wheel are applied at time 0 from the unloaded position: the travel then
settles at <i>-M g / k(0)</i> for the parallel mount (<i>k(0) = K</i>) and type II
(<i>k(0) = K Kd/(K + Kd)</i>), the tyre at <i>-(M + m_u) g / kt</i>; the series mount and type I
have no static stiffness, and their travel decreases without end at the damper's creep rate
<i>M g / C</i>.</p>
<p>Defaults (typical passenger-car corner values used in quarter-car ride studies, see the
FMU wrappers): <i>M</i> = 250 kg (the article), <i>m_u</i> = 40 kg, <i>kt</i> = 200 kN/m,
<i>ct</i> = 50 N s/m. The mount is a replaceable model class, default
<code>Mounts.ParallelMount</code>:</p>
<pre>    Vehicles.TwoMassQuarterCar car(M = 250, m_u = 40,
      redeclare model Mount = Mounts.ExtendedSeriesTypeII(K = 16000, C = 1000, Kd = 8000));</pre>
</html>"));
end TwoMassQuarterCar;
