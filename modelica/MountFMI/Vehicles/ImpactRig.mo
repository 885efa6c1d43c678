within MountFMI.Vehicles;
model ImpactRig "Impact-hammer test rig of the article (section 4): base on a soft support, 285 g plate on a replaceable suspension module"
  parameter Real M(unit="kg", quantity="Mass", min=0) = 0.285 "Mass of the steel plate (80 x 150 x 3 mm)";
  parameter Real m_base(unit="kg", quantity="Mass", min=0) = 2.0 "Mass of the base (basement structure) that is hammered";
  parameter Real k_support(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 1300 "Stiffness of the soft support of the base (rubber feet)";
  parameter Real d_support(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 30 "Damping of the soft support of the base";
  replaceable model Suspension = MountFMI.Mounts.SpringsBesidePad constrainedby MountFMI.Interfaces.PartialMount "Suspension module between base and plate";
  MountFMI.Interfaces.Flange_a flange_base "Centre of the base, where the hammer strikes (connect a force source)";
  MountFMI.Components.Fixed ground(final s0=0) "Laboratory floor";
  MountFMI.Components.SpringDamper support(c=k_support, d=d_support, final s_rel0=0) "Soft support of the base on the floor";
  MountFMI.Components.Mass base(m=m_base) "The base (basement structure), rigid";
  Suspension suspension "Suspension module (flange_a on the base, flange_b under the plate)";
  MountFMI.Components.Mass plate(m=M) "The plate, rigid below its first bending mode at 647 Hz";
  Real f_plate(unit="N", quantity="Force") "Force the suspension applies to the plate (+ upwards)";
equation
  assert(M > 0, "M > 0 required: the plate mass must be positive");
  assert(m_base > 0, "m_base > 0 required: the base mass must be positive");
  f_plate = -suspension.flange_b.f;
  connect(ground.flange, support.flange_a);
  connect(support.flange_b, base.flange_a);
  connect(flange_base, base.flange_a);
  connect(base.flange_b, suspension.flange_a);
  connect(suspension.flange_b, plate.flange_a);
  annotation(Documentation(info="<html>
<p>The simple structure of the article's experimental validation (section 4, Figures 6 and 7):
a stainless-steel plate of 285 g, rigid below 100 Hz (first bending mode 647 Hz), on a
suspension module standing on a base. The impact hammer strikes the centre of the base; the
accelerometers sit at the centres of the base and of the plate, and the transmissibility is
<i>T = A_plate / A_base</i>. Vertical motion only (the symmetric layout of the four coil
springs and the central pad suppresses rocking), no gravity.</p>
<ul>
<li><code>flange_base</code>: the hammer's point of impact on the base (mass <i>m_base</i>),
which rests on the floor on a soft support <i>k_support</i>, <i>d_support</i> (about 4 Hz,
damping ratio 0.3: it keeps the base from drifting after a hit and sits below the
10 to 100 Hz band of the test).</li>
<li><code>suspension</code>: a replaceable model class, default
<code>Mounts.SpringsBesidePad</code> (parallel module, Figure 7a); the series module is
<code>Mounts.SpringsOnPad</code> (Figure 7b). Any <code>Interfaces.PartialMount</code> fits:</li>
</ul>
<pre>    Vehicles.ImpactRig rig(M = 0.285,
      redeclare model Suspension = Mounts.SpringsOnPad(K = 7000, k_pad = 8000));</pre>
<p>Because the plate is connected to nothing but the suspension, <i>A_plate / A_base =
k(s) / (M s^2 + k(s))</i> whatever the base mass, its support and the hammer: the rig
measures the quarter-car transmissibility of the module with the plate as the body.</p>
</html>"));
end ImpactRig;
