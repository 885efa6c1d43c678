within MountFMI.Mounts;
model ParallelMount "Conventional mount: main spring K and main damper C side by side"
  extends MountFMI.Interfaces.PartialMount;
  parameter Real K(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 16000 "Main spring stiffness";
  parameter Real C(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 1000 "Main damper coefficient";
  MountFMI.Components.Spring springK(c=K, final s_rel0=0) "Main spring K between base and body";
  MountFMI.Components.Damper damperC(d=C) "Main damper C between base and body";
equation
  assert(K > 0, "K > 0 required: the main spring stiffness must be positive");
  assert(C >= 0, "C >= 0 required: the main damper coefficient must not be negative");
  connect(flange_a, springK.flange_a);
  connect(springK.flange_b, flange_b);
  connect(flange_a, damperC.flange_a);
  connect(damperC.flange_b, flange_b);
  annotation(Documentation(info="<html>
<p>The conventional suspension (article Eq. 4): spring and damper act side by side between
base and body,</p>
<pre>    f = K (x - y) + C (x' - y'),      k(s) = K + C s.</pre>
<p>Static stiffness <i>K</i>: the mount carries a constant load with the sag <i>F/K</i>.
Quarter-car transmissibility <i>T1(s) = (C s + K) / (M s^2 + C s + K)</i>.</p>
<p>Driven by prescribed positions on both flanges the damper needs the time derivative of
those positions (the index of the model is 2); the FMU wrapper therefore declares the
velocity inputs as derivatives of the position inputs.</p>
</html>"));
end ParallelMount;
