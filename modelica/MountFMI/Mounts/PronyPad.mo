within MountFMI.Mounts;
model PronyPad "Viscoelastic isolation pad: spring k_inf in parallel with three Maxwell branches (generalized Maxwell / Prony series)"
  extends MountFMI.Interfaces.PartialMount;
  parameter Real k_pad(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 8000 "Storage stiffness of the pad at the reference frequency 31.62 Hz (scales every branch)";
  parameter Real g_inf(unit="1", min=0) = 0.4117 "Long-term (static) stiffness k_inf as a fraction of k_pad";
  parameter Real g_1(unit="1", min=0) = 0.3991 "Spring of Maxwell branch 1 as a fraction of k_pad";
  parameter Real tau_1(unit="s", quantity="Time", min=0) = 0.01687 "Relaxation time d_1/c_1 of Maxwell branch 1";
  parameter Real g_2(unit="1", min=0) = 0.4846 "Spring of Maxwell branch 2 as a fraction of k_pad";
  parameter Real tau_2(unit="s", quantity="Time", min=0) = 0.003984 "Relaxation time d_2/c_2 of Maxwell branch 2";
  parameter Real g_3(unit="1", min=0) = 2.040 "Spring of Maxwell branch 3 as a fraction of k_pad";
  parameter Real tau_3(unit="s", quantity="Time", min=0) = 0.0006665 "Relaxation time d_3/c_3 of Maxwell branch 3";
  MountFMI.Components.Spring springInf(c=k_pad*g_inf, final s_rel0=0) "Long-term spring k_inf = g_inf k_pad";
  MountFMI.Components.MaxwellBranch branch1(c=k_pad*g_1, d=k_pad*g_1*tau_1) "Maxwell branch 1 (slowest)";
  MountFMI.Components.MaxwellBranch branch2(c=k_pad*g_2, d=k_pad*g_2*tau_2) "Maxwell branch 2";
  MountFMI.Components.MaxwellBranch branch3(c=k_pad*g_3, d=k_pad*g_3*tau_3) "Maxwell branch 3 (fastest)";
equation
  assert(k_pad > 0, "k_pad > 0 required: the pad's storage stiffness must be positive");
  assert(g_inf > 0, "g_inf > 0 required: the pad needs a long-term stiffness to carry a static load");
  assert(g_1 > 0, "g_1 > 0 required: the stiffness of Maxwell branch 1 must be positive (with zero the branch state is undetermined)");
  assert(g_2 > 0, "g_2 > 0 required: the stiffness of Maxwell branch 2 must be positive (with zero the branch state is undetermined)");
  assert(g_3 > 0, "g_3 > 0 required: the stiffness of Maxwell branch 3 must be positive (with zero the branch state is undetermined)");
  assert(tau_1 > 0, "tau_1 > 0 required: the relaxation time of Maxwell branch 1 must be positive");
  assert(tau_2 > 0, "tau_2 > 0 required: the relaxation time of Maxwell branch 2 must be positive");
  assert(tau_3 > 0, "tau_3 > 0 required: the relaxation time of Maxwell branch 3 must be positive");
  connect(flange_a, springInf.flange_a);
  connect(springInf.flange_b, flange_b);
  connect(flange_a, branch1.flange_a);
  connect(branch1.flange_b, flange_b);
  connect(flange_a, branch2.flange_a);
  connect(branch2.flange_b, flange_b);
  connect(flange_a, branch3.flange_a);
  connect(branch3.flange_b, flange_b);
  annotation(Documentation(info="<html>
<p>A linear viscoelastic pad (the article's Sylodamp SP10, loss factor 0.61) as a generalized
Maxwell model: the long-term spring <i>k_inf</i> beside three Maxwell branches
(<code>Components.MaxwellBranch</code>, spring <i>c_i</i> in series with damper
<i>d_i = c_i tau_i</i>), all between base (<code>flange_a</code>) and body (<code>flange_b</code>):</p>
<pre>    k(s) = k_pad [ g_inf + sum_i g_i tau_i s / (1 + tau_i s) ],     i = 1..3,
    storage k'(w) = Re k(j w),  loss k''(w) = Im k(j w),  loss factor eta = k''/k'.</pre>
<p><b>Choice of the defaults.</b> The coefficients were fitted with
<code>scipy.optimize.least_squares</code> (<code>mountfmi.rig.hammer.fit_prony</code>) to a
<b>constant loss factor eta = 0.61 over 10 to 100 Hz</b> (61 log-spaced points, residual
<i>ln(eta(f)/0.61)</i>), with the storage stiffness anchored to <i>k_pad</i> at the geometric
centre of the band, <i>f_ref = sqrt(10 x 100) = 31.62 Hz</i>, and then rounded to four digits.
The storage stiffness is deliberately <i>not</i> held constant across the band: a constant loss
factor together with a constant storage stiffness is not causal (Kramers-Kronig: a constant
phase angle delta = atan(eta) makes |k| grow like f^(2 delta / pi) = f^0.35), and the best
three-branch fit to both only reaches eta = 0.54 to 0.77. With the storage free:</p>
<ul>
<li>loss factor 0.6086 to 0.6108 over 10 to 100 Hz (within 0.3 % of 0.61);</li>
<li>storage stiffness 0.655 <i>k_pad</i> at 10 Hz, <i>k_pad</i> at 31.62 Hz, 1.53 <i>k_pad</i> at 100 Hz;</li>
<li>static stiffness <i>k(0) = g_inf k_pad</i> = 0.41 <i>k_pad</i>; outside the band the loss
factor falls (0.15 at 1 Hz, 0.28 at 500 Hz), as for a real elastomer.</li>
</ul>
<p>The relaxation frequencies <i>1/(2 pi tau_i)</i> are 9.4, 40 and 239 Hz. The branch
elongations are the pad's three states; no derivative of the flange positions is needed.
<i>k_pad</i> alone scales the pad (the loss factor does not depend on it); change
<code>g_*</code> and <code>tau_*</code> to model another material.</p>
</html>"));
end PronyPad;
