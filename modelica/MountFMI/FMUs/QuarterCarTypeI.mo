within MountFMI.FMUs;
model QuarterCarTypeI "Quarter car with the extended series mount type I: road motion in, body motion out"
  parameter Real M(unit="kg", quantity="Mass", min=0) = 250 "Sprung (body) mass";
  parameter Real K(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 16000 "Main spring stiffness";
  parameter Real C(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 1000 "Main damper coefficient";
  parameter Real Cd(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 1000 "Sub-mount damper coefficient, parallel to the main spring";
  input Real s_base(unit="m", quantity="Length") "Road (base) position";
  input Real v_base(unit="m/s", quantity="Velocity") "Road (base) velocity, der(s_base)";
  output Real s_body(unit="m", quantity="Length") "Body position";
  output Real v_body(unit="m/s", quantity="Velocity") "Body velocity";
  output Real a_body(unit="m/s2", quantity="Acceleration") "Body acceleration";
  output Real f_mount(unit="N", quantity="Force") "Force the mount applies to the body (+ upwards)";
  MountFMI.Vehicles.QuarterCar car(M=M, redeclare model Mount = MountFMI.Mounts.ExtendedSeriesTypeI(K=K, C=C, Cd=Cd)) "Quarter car with the ExtendedSeriesTypeI mount";
  MountFMI.Sources.Position road "Moves the base of the mount to s_base";
equation
  road.s_ref = s_base;
  connect(road.flange, car.flange_base);
  s_body = car.body.s;
  v_body = car.body.v;
  a_body = car.body.a;
  f_mount = car.f_body;
  annotation(__MountFMI(mount="typeI", role="quarterCar", inputDerivatives(s_base = v_base)),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>The article's quarter car with the mount <code>Mounts.ExtendedSeriesTypeI</code> in one FMU: the body
(mass <i>M</i>) on the mount, the base of the mount driven by the road input.</p>
<ul>
<li>Inputs: <code>s_base</code> [m], <code>v_base</code> [m/s] (road motion; <code>v_base</code> is
declared as <code>der(s_base)</code> by <code>__MountFMI(inputDerivatives(s_base = v_base))</code>).</li>
<li>Outputs: <code>s_body</code>, <code>v_body</code>, <code>a_body</code> (body motion) and
<code>f_mount</code>, the force the mount applies to the body, <code>M a_body = f_mount</code>.</li>
<li>Transmissibility <i>S_body / S_base = C s (Cd s + K) / (((Cd + C) s + K)(M s^2 + Cd s + K) - (Cd s + K)^2)</i>.</li>
</ul>
<p>Three independent states (body position and velocity, node position); the four der() of the flat model include one redundant one, removed by index reduction.</p>
</html>"));
end QuarterCarTypeI;
