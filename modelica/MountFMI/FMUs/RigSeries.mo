within MountFMI.FMUs;
model RigSeries "Impact-hammer rig, series module (coil springs standing on the Sylodamp pad): hammer force in, base and plate motion out"
  parameter Real M(unit="kg", quantity="Mass", min=0) = 0.285 "Mass of the plate";
  parameter Real K(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 7000 "Total stiffness of the four coil springs";
  parameter Real k_pad(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 8000 "Storage stiffness of the pad at 31.62 Hz";
  parameter Real g_inf(unit="1", min=0) = 0.4117 "Pad: long-term stiffness as a fraction of k_pad";
  parameter Real g_1(unit="1", min=0) = 0.3991 "Pad: spring of Maxwell branch 1 as a fraction of k_pad";
  parameter Real tau_1(unit="s", quantity="Time", min=0) = 0.01687 "Pad: relaxation time of Maxwell branch 1";
  parameter Real g_2(unit="1", min=0) = 0.4846 "Pad: spring of Maxwell branch 2 as a fraction of k_pad";
  parameter Real tau_2(unit="s", quantity="Time", min=0) = 0.003984 "Pad: relaxation time of Maxwell branch 2";
  parameter Real g_3(unit="1", min=0) = 2.040 "Pad: spring of Maxwell branch 3 as a fraction of k_pad";
  parameter Real tau_3(unit="s", quantity="Time", min=0) = 0.0006665 "Pad: relaxation time of Maxwell branch 3";
  parameter Real m_base(unit="kg", quantity="Mass", min=0) = 2.0 "Mass of the base";
  parameter Real k_support(unit="N/m", quantity="TranslationalSpringConstant", min=0) = 1300 "Stiffness of the soft support of the base";
  parameter Real d_support(unit="N.s/m", quantity="TranslationalDampingConstant", min=0) = 30 "Damping of the soft support of the base";
  input Real f_hammer(unit="N", quantity="Force") "Hammer force on the centre of the base (+ upwards)";
  output Real s_base(unit="m", quantity="Length") "Position of the base";
  output Real v_base(unit="m/s", quantity="Velocity") "Velocity of the base";
  output Real a_base(unit="m/s2", quantity="Acceleration") "Acceleration of the base (the reference accelerometer)";
  output Real s_plate(unit="m", quantity="Length") "Position of the plate";
  output Real v_plate(unit="m/s", quantity="Velocity") "Velocity of the plate";
  output Real a_plate(unit="m/s2", quantity="Acceleration") "Acceleration of the plate centre (the response accelerometer)";
  MountFMI.Vehicles.ImpactRig rig(M=M, m_base=m_base, k_support=k_support, d_support=d_support, redeclare model Suspension = MountFMI.Mounts.SpringsOnPad(K=K, k_pad=k_pad, g_inf=g_inf, g_1=g_1, tau_1=tau_1, g_2=g_2, tau_2=tau_2, g_3=g_3, tau_3=tau_3)) "The rig with the series suspension module";
  MountFMI.Sources.Force hammer "Applies the hammer force to the base";
equation
  hammer.f = f_hammer;
  connect(hammer.flange, rig.flange_base);
  s_base = rig.base.s;
  v_base = rig.base.v;
  a_base = rig.base.a;
  s_plate = rig.plate.s;
  v_plate = rig.plate.v;
  a_plate = rig.plate.a;
  annotation(__MountFMI(mount="series", role="rig"),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>The article's impact-hammer test (section 4) with the series suspension module
(Figure 7b, <code>Mounts.SpringsOnPad</code>) in one FMU, for the virtual test of
<code>python -m mountfmi rig</code> (<code>mountfmi.rig.hammer</code>).</p>
<ul>
<li>Input: <code>f_hammer</code> [N], the hammer force on the base. It has no declared
derivative; a master that passes <code>fmi2SetRealInputDerivatives</code> for it gets the
force interpolated inside a step (the rig driver passes orders 1 to 3).</li>
<li>Outputs: position, velocity and acceleration of the base and of the plate. The
accelerations depend directly on the input (direct feedthrough).</li>
<li>Transmissibility <i>A_plate / A_base = k(s) / (M s^2 + k(s))</i> with the module's
dynamic stiffness <i>k(s) = K k_pad(s) / (K + k_pad(s))</i> and the
Prony pad <i>k_pad(s) = k_pad [g_inf + sum_i g_i tau_i s / (1 + tau_i s)]</i>
(<code>Mounts.PronyPad</code>: loss factor 0.609 to 0.611 over 10 to 100 Hz).</li>
<li>Defaults: plate 0.285 kg, coil springs 7000 N/m, pad 8000 N/m at 31.62 Hz, base 2 kg on a
1300 N/m, 30 N s/m support. Transmissibility peak 18.1 Hz (|T| = 3.9): the pad stiffness acting as the type II sub-mount spring; 0.045 at 100 Hz.</li>
</ul>
<p>States: base and plate positions and velocities, the three branch elongations of the pad.</p>
</html>"));
end RigSeries;
