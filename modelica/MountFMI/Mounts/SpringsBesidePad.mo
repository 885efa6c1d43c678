within MountFMI.Mounts;
model SpringsBesidePad "Test-rig suspension, parallel type (article Figure 7a): coil springs K beside the viscoelastic pad"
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
  MountFMI.Components.Spring springs(c=K, final s_rel0=0) "The four coil springs as one spring K between base and plate";
  MountFMI.Mounts.PronyPad pad(k_pad=k_pad, g_inf=g_inf, g_1=g_1, tau_1=tau_1, g_2=g_2, tau_2=tau_2, g_3=g_3, tau_3=tau_3) "Isolation pad between base and plate, beside the springs";
equation
  assert(K > 0, "K > 0 required: the coil-spring stiffness must be positive");
  connect(flange_a, springs.flange_a);
  connect(springs.flange_b, flange_b);
  connect(flange_a, pad.flange_a);
  connect(pad.flange_b, flange_b);
  annotation(Documentation(info="<html>
<p>The parallel-type suspension module of the article's test (section 4, Figures 6a and 7a):
four coil springs, lumped into one spring <i>K</i>, and the Sylodamp pad
(<code>PronyPad</code>) side by side between the base and the plate,</p>
<pre>    k(s) = K + k_pad(s).</pre>
<p>With the 285 g plate and the defaults (<i>K</i> = 7000 N/m, pad storage 8000 N/m at
31.6 Hz, loss factor 0.61) the transmissibility peaks at 36.9 Hz (|T| = 3.16, above 1/sqrt(2)
of the peak from 29 to 43 Hz) and falls below 1 above 54.5 Hz; see
<code>FMUs.RigParallel</code>. The coil springs' own damping (a damping ratio well below
1 %) is neglected beside the pad's. Static stiffness <i>K + g_inf k_pad</i>.</p>
</html>"));
end SpringsBesidePad;
