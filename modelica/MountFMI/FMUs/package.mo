within MountFMI;
package FMUs "Causal wrappers: each class is exported as one FMU with the class name as model name"
  annotation(Documentation(info="<html>
<p>The classes of this package have only scalar <code>input</code>s, <code>output</code>s and
parameters at the top level, so that an FMU can be generated from each. Five kinds:</p>
<ul>
<li><b>Force elements</b> <code>ParallelMount</code>, <code>SeriesMount</code>,
<code>ExtendedSeriesTypeI</code>, <code>ExtendedSeriesTypeII</code>,
<code>ExtendedSeriesTypeIII</code>: inputs the motion of the base flange
(<code>s_a</code>, <code>v_a</code>) and of the body flange (<code>s_b</code>, <code>v_b</code>),
outputs the forces the mount applies to the base (<code>f_a</code>) and to the body
(<code>f_b</code>). <code>f_b = -k(s) (S_b - S_a)</code> and <code>f_a = -f_b</code>. For
co-simulation with <code>Body</code> and <code>BaseExcitation</code>.</li>
<li><b>Parts</b> <code>Body</code> (input force, outputs motion) and <code>BaseExcitation</code>
(sinusoidal road motion).</li>
<li><b>Monolithic quarter cars</b> <code>QuarterCarParallel</code>, <code>QuarterCarSeries</code>,
<code>QuarterCarTypeI</code>, <code>QuarterCarTypeII</code>, <code>QuarterCarTypeIII</code>:
inputs the road motion (<code>s_base</code>, <code>v_base</code>), outputs the body motion and
the mount force on the body.</li>
<li><b>Two-mass quarter cars</b> <code>TwoMassQuarterCarParallel</code>, <code>TwoMassQuarterCarSeries</code>,
<code>TwoMassQuarterCarTypeI</code>, <code>TwoMassQuarterCarTypeII</code>: body on the mount, wheel
(unsprung mass <code>m_u</code>) on a tyre (<code>kt</code>, <code>ct</code>), gravity <code>g</code>
(0 by default); inputs the road (<code>s_road</code>, <code>v_road</code>), outputs body motion,
wheel position, suspension travel and dynamic tyre load.</li>
<li><b>Test rigs</b> <code>RigParallel</code>, <code>RigSeries</code>: the article's impact-hammer rig
(a 285 g plate on four coil springs with a viscoelastic isolation pad beside or under them);
input the hammer force on the base, outputs base and plate motion.</li>
</ul>
<p><b>Input derivatives.</b> A parallel or type I mount between prescribed positions needs the
time derivative of those positions. Modelica cannot state that one input is the derivative of
another, so every wrapper whose inputs come in position/velocity pairs declares the pairs in
the vendor annotation <code>__MountFMI(inputDerivatives(s_a = v_a, s_b = v_b))</code>, read by
the exporter: the velocity input is used wherever the derivative of the position input is
needed. In the series and type II wrappers no derivative is needed and the velocity inputs
are not used; they are kept so that all wrappers have the same interface.</p>
<p><b>Catalogue.</b> Every wrapper declares what it is in the same vendor annotation:
<code>__MountFMI(mount=&quot;series&quot;, role=&quot;forceElement&quot;, inputDerivatives(...))</code>.
<code>mount</code> is the short name every command takes (<code>parallel</code>,
<code>series</code>, <code>typeI</code>, <code>typeII</code>, <code>typeIII</code>),
<code>role</code> one of <code>forceElement</code>, <code>quarterCar</code>,
<code>twoMassQuarterCar</code>, <code>rig</code> (one class per mount and role) or the
mount-independent <code>body</code> and <code>baseExcitation</code> (without
<code>mount</code>). The exporter checks each declaration against the role's interface and
writes the catalogue into every modelDescription and <code>fmus/manifest.json</code>, with the
exact dynamic stiffness <i>k(s)</i> of each linear force element and transmissibility
<i>T(s)</i> of each linear quarter car, derived from the equations. A class without
<code>mount</code>/<code>role</code> is exported as a plain FMU outside the catalogue.</p>
</html>"));
end FMUs;
