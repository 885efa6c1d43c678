within MountFMI.FMUs;
model QuarterCarSLS "Quarter car with the standard linear solid mount: road motion in, body motion out"
  parameter Real M(unit="kg", min=0) = 250 "Sprung (body) mass";
  parameter Real K(unit="N/m", min=0) = 12000 "Spring beside the Maxwell branch";
  parameter Real Kd(unit="N/m", min=0) = 9000 "Spring of the Maxwell branch";
  parameter Real C(unit="N.s/m", min=0) = 1200 "Damper of the Maxwell branch";
  input Real s_base(unit="m") "Road (base) position";
  input Real v_base(unit="m/s") "Road (base) velocity, der(s_base)";
  output Real s_body(unit="m") "Body position";
  output Real v_body(unit="m/s") "Body velocity";
  output Real a_body(unit="m/s2") "Body acceleration";
  output Real f_mount(unit="N") "Force the mount applies to the body";
  MountFMI.Vehicles.QuarterCar car(M=M, redeclare model Mount = MountFMI.Mounts.StandardLinearSolid(K=K, Kd=Kd, C=C)) "Quarter car";
  MountFMI.Sources.Position road "Moves the base of the mount to s_base";
equation
  road.s_ref = s_base;
  connect(road.flange, car.flange_base);
  s_body = car.body.s;
  v_body = car.body.v;
  a_body = car.body.a;
  f_mount = car.f_body;
  annotation(__MountFMI(mount="sls", role="quarterCar", inputDerivatives(s_base = v_base)),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>The quarter car with the standard linear solid mount.</p>
</html>"));
end QuarterCarSLS;
