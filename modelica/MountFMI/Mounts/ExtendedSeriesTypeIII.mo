within MountFMI.Mounts;
model ExtendedSeriesTypeIII "Extended series mount, type III (new topology): body - (K parallel Cd) - node - (C parallel Kd) - base"
  extends MountFMI.Interfaces.PartialMount;
  parameter Real K(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 16000 "Main spring stiffness";
  parameter Real C(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 1000 "Main damper coefficient";
  parameter Real Cd(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 1000 "Sub-mount damper coefficient, parallel to the main spring";
  parameter Real Kd(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 8000 "Sub-mount spring stiffness, parallel to the main damper";
  Real s_node(unit="m", quantity="Length") "Position of the internal massless node, xd";
  MountFMI.Components.Spring springK(c=K, final s_rel0=0) "Main spring K between node and body";
  MountFMI.Components.Damper damperCd(d=Cd) "Sub-mount damper Cd between node and body, parallel to K";
  MountFMI.Components.Damper damperC(d=C) "Main damper C between base and node";
  MountFMI.Components.Spring springKd(c=Kd, final s_rel0=0) "Sub-mount spring Kd between base and node, parallel to C";
equation
  assert(K > 0, "K > 0 required: the main spring stiffness must be positive");
  assert(C > 0, "C > 0 required: the main damper coefficient must be positive");
  assert(Cd >= 0, "Cd >= 0 required: the sub-mount damper coefficient must not be negative");
  assert(Kd >= 0, "Kd >= 0 required: the sub-mount spring stiffness must not be negative");
  s_node = springK.flange_a.s;
  connect(flange_b, springK.flange_b);
  connect(flange_b, damperCd.flange_b);
  connect(springK.flange_a, damperCd.flange_a);
  connect(springK.flange_a, damperC.flange_b);
  connect(springK.flange_a, springKd.flange_b);
  connect(damperC.flange_a, flange_a);
  connect(springKd.flange_a, flange_a);
  annotation(Documentation(info="<html>
<p>A topology that is not in the article, combining both sub-mount elements: two
Kelvin-Voigt elements in series, the upper one <i>K</i> parallel <i>Cd</i>, the lower one
<i>C</i> parallel <i>Kd</i>:</p>
<pre>    f = K (x - xd) + Cd (x' - xd') = C (xd' - y') + Kd (xd - y),
    k(s) = (K + Cd s)(Kd + C s) / (K + Kd + (Cd + C) s).</pre>
<p>Static stiffness <i>K Kd / (K + Kd)</i>. <i>Cd = 0</i> gives type II, <i>Kd = 0</i> type I, both zero
the series mount.</p>
<p>It is the example of extending the library: a new mount is one class that extends
<code>Interfaces.PartialMount</code> and connects <code>Components</code> between
<code>flange_a</code> (base) and <code>flange_b</code> (body); an FMU of it is one more wrapper
in <code>FMUs</code> (<code>FMUs.ExtendedSeriesTypeIII</code>, <code>FMUs.QuarterCarTypeIII</code>).</p>
</html>"));
end ExtendedSeriesTypeIII;
