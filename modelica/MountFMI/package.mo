package MountFMI "Suspension mounts (parallel, series, extended series) and causal wrappers for FMU export"
  annotation(version="1.0.0", versionDate="2026-12-25", Documentation(info="<html>
<p><b>MountFMI</b> models the four suspension mounts of the article
<i>Evaluation of a Series-Type Mount Structure for Electric Vehicle Suspension System</i>
(Machines 2025, 13(10), 903) and a fifth topology that shows how the library is extended.
It is a self-contained library in the style of <code>Modelica.Mechanics.Translational</code>:
it needs no Modelica Standard Library, and its connectors are structurally identical to the
MSL translational flanges, so its mounts connect to MSL components.</p>
<p>Structure:</p>
<ul>
<li><code>Interfaces</code>: flanges and partial models (<code>PartialMount</code>: the massless two-port every mount extends).</li>
<li><code>Components</code>: mass, spring, damper, spring-damper, fixed point (MSL parameter names <code>m</code>, <code>c</code>, <code>d</code>).</li>
<li><code>Mounts</code>: <code>ParallelMount</code>, <code>SeriesMount</code>, <code>ExtendedSeriesTypeI</code>, <code>ExtendedSeriesTypeII</code>, <code>ExtendedSeriesTypeIII</code>, built from <code>Components</code> by <code>connect</code>.</li>
<li><code>Sources</code>: prescribed position, prescribed force, sinusoidal base motion.</li>
<li><code>Vehicles</code>: the article's quarter car with a replaceable mount.</li>
<li><code>FMUs</code>: causal wrappers with inputs and outputs; each class is exported as one FMU of the same name.</li>
<li><code>Examples</code>: simulation experiments.</li>
</ul>
<p>Conventions used throughout:</p>
<ul>
<li>Vertical motion only, positive upwards, no gravity (as in the article) unless an example adds it.</li>
<li>A mount's <code>flange_a</code> is the <b>base</b> side (road, chassis; displacement <i>y</i>),
<code>flange_b</code> the <b>body</b> side (sprung mass; displacement <i>x</i>); the relative displacement is
<code>s_rel = flange_b.s - flange_a.s</code> = <i>z = x - y</i>.</li>
<li>The flow variable <code>f</code> of a flange is the cut force directed <i>into</i> the flange (as in the MSL).
The force a mount <i>applies</i> to the body is therefore <code>-mount.flange_b.f</code> and to the base
<code>-mount.flange_a.f</code>. The mount force <code>f = flange_b.f</code> is positive in tension.</li>
<li>In the Laplace domain each mount is a dynamic stiffness <i>k(s)</i>: the force on the body is
<i>-k(s) Z(s)</i>, on the base <i>+k(s) Z(s)</i>, and the quarter-car transmissibility is
<i>T(s) = k(s) / (M s^2 + k(s))</i>.</li>
<li>Static stiffness <i>k(0)</i>: <i>K</i> for the parallel mount, <b>zero</b> for the series mount and
type I (a spring in series with a damper creeps under a constant load), <i>K Kd / (K + Kd)</i> for
types II and III.</li>
</ul>
<p>Only the subset of Modelica that the project's exporter (pymoca 0.12 front end) translates
is used: scalar <code>Real</code> variables, parameters, <code>extends</code> with modifiers,
<code>connect</code> with <code>flow</code>, <code>der()</code>, <code>time</code>, <code>sin</code>/<code>cos</code>,
<code>assert</code> on parameters, replaceable model classes, one-dimensional arrays of a
constant size (<code>each</code> and array bindings, <code>for</code> equations, constant
subscripts, <code>sum(e for k in 1:n)</code>: the line parameters <code>f</code>, <code>A</code>,
<code>phi</code> of the multisine and random sources; FMI 3 arrays, FMI 2 scalars
<code>f[1]</code> ...). No matrices, functions, events or user-defined types (pymoca drops the description strings of variables declared with a
user-defined type, so units are given as attributes of <code>Real</code>).</p>
</html>"));
end MountFMI;
