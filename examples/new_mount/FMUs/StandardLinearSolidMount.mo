within MountFMI.FMUs;
model StandardLinearSolidMount "Standard linear solid mount as a force element: flange motion in, forces out"
  parameter Real K(unit="N/m", min=0) = 12000 "Spring beside the Maxwell branch";
  parameter Real Kd(unit="N/m", min=0) = 9000 "Spring of the Maxwell branch";
  parameter Real C(unit="N.s/m", min=0) = 1200 "Damper of the Maxwell branch";
  input Real s_a(unit="m") "Position of the base flange";
  input Real v_a(unit="m/s") "Velocity of the base flange, der(s_a)";
  input Real s_b(unit="m") "Position of the body flange";
  input Real v_b(unit="m/s") "Velocity of the body flange, der(s_b)";
  output Real f_a(unit="N") "Force the mount applies to the base";
  output Real f_b(unit="N") "Force the mount applies to the body";
  MountFMI.Mounts.StandardLinearSolid mount(K=K, Kd=Kd, C=C) "The mount";
  MountFMI.Sources.Position base "Moves the base flange to s_a";
  MountFMI.Sources.Position body "Moves the body flange to s_b";
equation
  base.s_ref = s_a;
  body.s_ref = s_b;
  connect(base.flange, mount.flange_a);
  connect(mount.flange_b, body.flange);
  f_a = -mount.flange_a.f;
  f_b = -mount.flange_b.f;
  annotation(__MountFMI(mount="sls", role="forceElement", inputDerivatives(s_a = v_a, s_b = v_b)),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>Standard linear solid mount as a force element for co-simulation.</p>
</html>"));
end StandardLinearSolidMount;
