within MountFMI.Mounts;
model ExtendedSeriesTypeII "Extended series mount, type II: body - spring K - node - (damper C parallel spring Kd) - base"
  extends MountFMI.Interfaces.PartialMount;
  parameter Real K(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 16000 "Main spring stiffness";
  parameter Real C(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 1000 "Main damper coefficient";
  parameter Real Kd(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 8000 "Sub-mount spring stiffness, parallel to the main damper";
  Real s_node(unit="m", quantity="Length") "Position of the internal massless node, xd";
  MountFMI.Components.Spring springK(c=K, final s_rel0=0) "Main spring K between node and body";
  MountFMI.Components.Damper damperC(d=C) "Main damper C between base and node";
  MountFMI.Components.Spring springKd(c=Kd, final s_rel0=0) "Sub-mount spring Kd between base and node, parallel to C";
equation
  assert(K > 0, "K > 0 required: the main spring stiffness must be positive");
  assert(C > 0, "C > 0 required: the main damper coefficient must be positive (with C = 0 the node has no dynamics)");
  assert(Kd >= 0, "Kd >= 0 required: the sub-mount spring stiffness must not be negative");
  s_node = springK.flange_a.s;
  connect(flange_b, springK.flange_b);
  connect(springK.flange_a, damperC.flange_b);
  connect(springK.flange_a, springKd.flange_b);
  connect(damperC.flange_a, flange_a);
  connect(springKd.flange_a, flange_a);
  annotation(Documentation(info="<html>
<p>Extended series mount of type II (article Eq. 11 to 13): the main spring <i>K</i> is in series
with the main damper <i>C</i>, which has the spring <i>Kd</i> beside it:</p>
<pre>    f = K (x - xd) = C (xd' - y') + Kd (xd - y),
    k(s) = K (Kd + C s) / (K + Kd + C s).</pre>
<p>The article prints the right side of Eq. 12 as (Cd s + Kd) y; Eq. 13 and the discussion of
its figure 5 fit <i>C y' + Kd y</i>, which is what this model does.</p>
<p>Static stiffness <i>K Kd / (K + Kd)</i>: the only series type that carries the body's weight,
with the sag <i>F (1/K + 1/Kd)</i>. With <i>Kd = 0</i> it is the series mount. A low
<i>Kd</i> gives a secondary resonance (near 0.3 Hz at Kd = 1600 N/m with the article's body).
Only positions are needed to drive it.</p>
</html>"));
end ExtendedSeriesTypeII;
