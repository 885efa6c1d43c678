within MountFMI.Mounts;
model ExtendedSeriesTypeI "Extended series mount, type I: body - (spring K parallel damper Cd) - node - damper C - base"
  extends MountFMI.Interfaces.PartialMount;
  parameter Real K(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 16000 "Main spring stiffness";
  parameter Real C(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 1000 "Main damper coefficient";
  parameter Real Cd(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 1000 "Sub-mount damper coefficient, parallel to the main spring";
  Real s_node(unit="m", quantity="Length") "Position of the internal massless node, xd";
  MountFMI.Components.Spring springK(c=K, final s_rel0=0) "Main spring K between node and body";
  MountFMI.Components.Damper damperCd(d=Cd) "Sub-mount damper Cd between node and body, parallel to K";
  MountFMI.Components.Damper damperC(d=C) "Main damper C between base and node";
equation
  assert(K > 0, "K > 0 required: the main spring stiffness must be positive");
  assert(C > 0, "C > 0 required: the main damper coefficient must be positive (with C = 0 the node is undetermined)");
  assert(Cd >= 0, "Cd >= 0 required: the sub-mount damper coefficient must not be negative");
  s_node = springK.flange_a.s;
  connect(flange_b, springK.flange_b);
  connect(flange_b, damperCd.flange_b);
  connect(springK.flange_a, damperCd.flange_a);
  connect(springK.flange_a, damperC.flange_b);
  connect(damperC.flange_a, flange_a);
  annotation(Documentation(info="<html>
<p>Extended series mount of type I (article Eq. 8 to 10): the main spring <i>K</i> has the
damper <i>Cd</i> beside it; that pair is in series with the main damper <i>C</i>:</p>
<pre>    f = K (x - xd) + Cd (x' - xd') = C (xd' - y'),
    k(s) = (K + Cd s) C s / (K + (Cd + C) s).</pre>
<p>Static stiffness <b>zero</b> (like the series mount). With <i>Cd = 0</i> it is the series mount.
Between two prescribed positions the two dampers share one state and need the derivative of
the prescribed distance, so the FMU wrapper declares the velocity inputs as derivatives of the
position inputs. In the quarter car, too, the
road velocity enters (the <i>C y'</i> of Eq. 9).</p>
</html>"));
end ExtendedSeriesTypeI;
