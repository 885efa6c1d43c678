within MountFMI.Mounts;
model SpringsOnPad "Test-rig suspension, series type (article Figure 7b): coil springs K standing on the viscoelastic pad"
  extends MountFMI.Interfaces.PartialMount;
  parameter Real K(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 7000 "Total stiffness of the four coil springs (4 x 1750 N/m)";
  parameter Real k_pad(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 8000 "Storage stiffness of the pad at 31.62 Hz";
  parameter Real g_inf(unit="1", min=0) = 0.4117 "Pad: long-term stiffness as a fraction of k_pad";
  parameter Real g_1(unit="1", min=0) = 0.3991 "Pad: spring of Maxwell branch 1 as a fraction of k_pad";
  parameter Real tau_1(unit="s", quantity="Time", min=0) = 0.01687 "Pad: relaxation time of Maxwell branch 1";
  parameter Real g_2(unit="1", min=0) = 0.4846 "Pad: spring of Maxwell branch 2 as a fraction of k_pad";
  parameter Real tau_2(unit="s", quantity="Time", min=0) = 0.003984 "Pad: relaxation time of Maxwell branch 2";
  parameter Real g_3(unit="1", min=0) = 2.040 "Pad: spring of Maxwell branch 3 as a fraction of k_pad";
  parameter Real tau_3(unit="s", quantity="Time", min=0) = 0.0006665 "Pad: relaxation time of Maxwell branch 3";
  Real s_node(unit="m", quantity="Length") "Position of the massless node between the pad and the springs";
  MountFMI.Components.Spring springs(c=K, final s_rel0=0) "The four coil springs as one spring K between the node and the plate";
  MountFMI.Mounts.PronyPad pad(k_pad=k_pad, g_inf=g_inf, g_1=g_1, tau_1=tau_1, g_2=g_2, tau_2=tau_2, g_3=g_3, tau_3=tau_3) "Isolation pad between base and node, under the springs";
equation
  assert(K > 0, "K > 0 required: the coil-spring stiffness must be positive");
  s_node = springs.flange_a.s;
  connect(flange_b, springs.flange_b);
  connect(springs.flange_a, pad.flange_b);
  connect(pad.flange_a, flange_a);
  annotation(Documentation(info="<html>
<p>The series-type suspension module of the article's test (section 4, Figures 6b and 7b):
the coil springs (one spring <i>K</i>) stand on the Sylodamp pad (<code>PronyPad</code>),
joined at a massless node <code>s_node</code>:</p>
<pre>    k(s) = K k_pad(s) / (K + k_pad(s)).</pre>
<p>This is the article's extended series mount of <b>type II</b> with the pad in the place of
<i>C</i> parallel <i>Kd</i>: a Kelvin-Voigt pad <i>k_pad(s) = Kd + C s</i> gives exactly
<code>ExtendedSeriesTypeII</code>. The pad's own stiffness is what produces the resonance the
article measured near 20 Hz; with the 285 g plate and the defaults (<i>K</i> = 7000 N/m, pad
storage 8000 N/m at 31.6 Hz, loss factor 0.61) it is at 18.1 Hz (|T| = 3.9), and the
transmissibility is 0.045 at 100 Hz against 0.22 for the parallel module; see
<code>FMUs.RigSeries</code>.</p>
<p>The node carries no mass (the spring seat on the pad is light against the plate), so its
position follows algebraically from the pad's branch states; the model has the pad's three
states only. Static stiffness <i>K g_inf k_pad / (K + g_inf k_pad)</i>.</p>
</html>"));
end SpringsOnPad;
