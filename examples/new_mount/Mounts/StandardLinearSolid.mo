within MountFMI.Mounts;
model StandardLinearSolid "Standard linear solid: spring K beside a Maxwell branch (spring Kd in series with damper C)"
  extends MountFMI.Interfaces.PartialMount;
  parameter Real K(unit="N/m", min=0) = 12000 "Spring beside the Maxwell branch";
  parameter Real Kd(unit="N/m", min=0) = 9000 "Spring of the Maxwell branch";
  parameter Real C(unit="N.s/m", min=0) = 1200 "Damper of the Maxwell branch";
  MountFMI.Components.Spring springK(c=K) "Spring K between base and body";
  MountFMI.Components.MaxwellBranch branch(c=Kd, d=C) "Maxwell branch between base and body";
equation
  connect(flange_a, springK.flange_a);
  connect(springK.flange_b, flange_b);
  connect(flange_a, branch.flange_a);
  connect(branch.flange_b, flange_b);
  annotation(Documentation(info="<html>
<p>A Zener element: k(s) = K + Kd C s / (Kd + C s).</p>
</html>"));
end StandardLinearSolid;
