within MountFMI.Mounts;
model SeriesMount "Series mount (proposed): body - spring K - massless node - damper C - base"
  extends MountFMI.Interfaces.PartialMount;
  parameter Real K(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 16000 "Main spring stiffness";
  parameter Real C(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 1000 "Main damper coefficient";
  Real s_node(unit="m", quantity="Length") "Position of the internal massless node between spring and damper, xd";
  MountFMI.Components.Spring springK(c=K, final s_rel0=0) "Main spring K between node and body";
  MountFMI.Components.Damper damperC(d=C) "Main damper C between base and node";
equation
  assert(K > 0, "K > 0 required: the main spring stiffness must be positive");
  assert(C > 0, "C > 0 required: the main damper coefficient must be positive (with C = 0 the node of a series mount is undetermined)");
  s_node = springK.flange_a.s;
  connect(flange_b, springK.flange_b);
  connect(springK.flange_a, damperC.flange_b);
  connect(damperC.flange_a, flange_a);
  annotation(Documentation(info="<html>
<p>The article's proposed mount (Eq. 5): spring <i>K</i> and damper <i>C</i> in series, joined
at a massless node (the separator) at <code>s_node</code> = <i>xd</i>:</p>
<pre>    f = K (x - xd) = C (xd' - y'),      k(s) = K C s / (K + C s).</pre>
<p>This is a Maxwell element. Its static stiffness is <b>zero</b>: under a constant load
the damper creeps without end, so a real installation needs a parallel path for the weight
(see <code>ExtendedSeriesTypeII</code>). Swapping the order of spring and damper gives the
same <i>k(s)</i>. Quarter-car transmissibility
<i>T2(s) = C K / (M C s^2 + M K s + C K)</i>, below 1 at all frequencies exactly when
<i>C &lt;= sqrt(M K / 2)</i>.</p>
<p>Only positions are needed to drive it: the node state is the damper's relative position,
and no derivative of a prescribed position enters the equations.</p>
</html>"));
end SeriesMount;
