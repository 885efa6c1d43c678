within MountFMI.Sources;
model RoadLines "25 consecutive line slots of an ISO 8608 road (the building block of FMUs.BaseRoad)"
  parameter Real k0(unit="1") = 0 "Grid index k of the line before the first slot (line k has n = k dn)";
  parameter Real k_max(unit="1") = 0 "Grid index of the road's highest line: slot j is a line if k0 + j <= k_max";
  parameter Real xs(unit="1") = 1 "State of the Park-Miller generator before the first slot";
  parameter Real dn(unit="1/m") = 0.01 "Spacing of the spatial-frequency lines [cycles/m]";
  parameter Real speed(unit="m/s", quantity="Velocity") = 20 "Vehicle speed over the road";
  parameter Real B(unit="m") = 0 "Amplitude line k = 1 would have: line k has B k^mh";
  parameter Real mh(unit="1") = -1 "Exponent of the line amplitudes, minus half the waviness";
  input Real tau(unit="s") "Time seen by the signal";
  output Real y0(unit="m") "Displacement of these lines";
  output Real y1(unit="m/s") "Its time derivative";
  output Real y2(unit="m/s2") "Its second time derivative";
protected
  constant Real pi(unit="1") = 3.14159265358979323846 "Ratio of a circle's circumference to its diameter";
  // final parameters, not constants: one value the slots share (a literal is one more
  // statement in the generated C at every use, and the C compilers take superlinear time)
  final parameter Real two_pi(unit="1") = 2*pi "2 pi";
  final parameter Real a_lcg(unit="1") = 16807 "Multiplier 7^5 of the Park-Miller generator";
  final parameter Real M_lcg(unit="1") = 2147483647 "Modulus 2^31 - 1 of the Park-Miller generator";
  final parameter Real c_phi(unit="rad") = 2*pi/2147483647 "Phase of a generator state 1, 2 pi / M";
  parameter Real k1(unit="1") = k0 + 1 "Grid index of slot 1";
  parameter Real g1(unit="1") = max(0, min(1, k_max - k1 + 1)) "1 if slot 1 is a line of the road, else 0";
  parameter Real w1(unit="rad/s") = two_pi*(k1*dn*speed*g1) "Angular frequency of slot 1";
  parameter Real A1(unit="m") = g1*B*k1^mh "Amplitude of slot 1";
  parameter Real x1(unit="1") = mod(a_lcg*xs, M_lcg) "Generator state of slot 1";
  parameter Real phi1(unit="rad") = g1*x1*c_phi "Phase of slot 1";
  parameter Real k2(unit="1") = k1 + 1 "Grid index of slot 2";
  parameter Real g2(unit="1") = max(0, min(1, k_max - k2 + 1)) "1 if slot 2 is a line of the road, else 0";
  parameter Real w2(unit="rad/s") = two_pi*(k2*dn*speed*g2) "Angular frequency of slot 2";
  parameter Real A2(unit="m") = g2*B*k2^mh "Amplitude of slot 2";
  parameter Real x2(unit="1") = mod(a_lcg*x1, M_lcg) "Generator state of slot 2";
  parameter Real phi2(unit="rad") = g2*x2*c_phi "Phase of slot 2";
  parameter Real k3(unit="1") = k2 + 1 "Grid index of slot 3";
  parameter Real g3(unit="1") = max(0, min(1, k_max - k3 + 1)) "1 if slot 3 is a line of the road, else 0";
  parameter Real w3(unit="rad/s") = two_pi*(k3*dn*speed*g3) "Angular frequency of slot 3";
  parameter Real A3(unit="m") = g3*B*k3^mh "Amplitude of slot 3";
  parameter Real x3(unit="1") = mod(a_lcg*x2, M_lcg) "Generator state of slot 3";
  parameter Real phi3(unit="rad") = g3*x3*c_phi "Phase of slot 3";
  parameter Real k4(unit="1") = k3 + 1 "Grid index of slot 4";
  parameter Real g4(unit="1") = max(0, min(1, k_max - k4 + 1)) "1 if slot 4 is a line of the road, else 0";
  parameter Real w4(unit="rad/s") = two_pi*(k4*dn*speed*g4) "Angular frequency of slot 4";
  parameter Real A4(unit="m") = g4*B*k4^mh "Amplitude of slot 4";
  parameter Real x4(unit="1") = mod(a_lcg*x3, M_lcg) "Generator state of slot 4";
  parameter Real phi4(unit="rad") = g4*x4*c_phi "Phase of slot 4";
  parameter Real k5(unit="1") = k4 + 1 "Grid index of slot 5";
  parameter Real g5(unit="1") = max(0, min(1, k_max - k5 + 1)) "1 if slot 5 is a line of the road, else 0";
  parameter Real w5(unit="rad/s") = two_pi*(k5*dn*speed*g5) "Angular frequency of slot 5";
  parameter Real A5(unit="m") = g5*B*k5^mh "Amplitude of slot 5";
  parameter Real x5(unit="1") = mod(a_lcg*x4, M_lcg) "Generator state of slot 5";
  parameter Real phi5(unit="rad") = g5*x5*c_phi "Phase of slot 5";
  parameter Real k6(unit="1") = k5 + 1 "Grid index of slot 6";
  parameter Real g6(unit="1") = max(0, min(1, k_max - k6 + 1)) "1 if slot 6 is a line of the road, else 0";
  parameter Real w6(unit="rad/s") = two_pi*(k6*dn*speed*g6) "Angular frequency of slot 6";
  parameter Real A6(unit="m") = g6*B*k6^mh "Amplitude of slot 6";
  parameter Real x6(unit="1") = mod(a_lcg*x5, M_lcg) "Generator state of slot 6";
  parameter Real phi6(unit="rad") = g6*x6*c_phi "Phase of slot 6";
  parameter Real k7(unit="1") = k6 + 1 "Grid index of slot 7";
  parameter Real g7(unit="1") = max(0, min(1, k_max - k7 + 1)) "1 if slot 7 is a line of the road, else 0";
  parameter Real w7(unit="rad/s") = two_pi*(k7*dn*speed*g7) "Angular frequency of slot 7";
  parameter Real A7(unit="m") = g7*B*k7^mh "Amplitude of slot 7";
  parameter Real x7(unit="1") = mod(a_lcg*x6, M_lcg) "Generator state of slot 7";
  parameter Real phi7(unit="rad") = g7*x7*c_phi "Phase of slot 7";
  parameter Real k8(unit="1") = k7 + 1 "Grid index of slot 8";
  parameter Real g8(unit="1") = max(0, min(1, k_max - k8 + 1)) "1 if slot 8 is a line of the road, else 0";
  parameter Real w8(unit="rad/s") = two_pi*(k8*dn*speed*g8) "Angular frequency of slot 8";
  parameter Real A8(unit="m") = g8*B*k8^mh "Amplitude of slot 8";
  parameter Real x8(unit="1") = mod(a_lcg*x7, M_lcg) "Generator state of slot 8";
  parameter Real phi8(unit="rad") = g8*x8*c_phi "Phase of slot 8";
  parameter Real k9(unit="1") = k8 + 1 "Grid index of slot 9";
  parameter Real g9(unit="1") = max(0, min(1, k_max - k9 + 1)) "1 if slot 9 is a line of the road, else 0";
  parameter Real w9(unit="rad/s") = two_pi*(k9*dn*speed*g9) "Angular frequency of slot 9";
  parameter Real A9(unit="m") = g9*B*k9^mh "Amplitude of slot 9";
  parameter Real x9(unit="1") = mod(a_lcg*x8, M_lcg) "Generator state of slot 9";
  parameter Real phi9(unit="rad") = g9*x9*c_phi "Phase of slot 9";
  parameter Real k10(unit="1") = k9 + 1 "Grid index of slot 10";
  parameter Real g10(unit="1") = max(0, min(1, k_max - k10 + 1)) "1 if slot 10 is a line of the road, else 0";
  parameter Real w10(unit="rad/s") = two_pi*(k10*dn*speed*g10) "Angular frequency of slot 10";
  parameter Real A10(unit="m") = g10*B*k10^mh "Amplitude of slot 10";
  parameter Real x10(unit="1") = mod(a_lcg*x9, M_lcg) "Generator state of slot 10";
  parameter Real phi10(unit="rad") = g10*x10*c_phi "Phase of slot 10";
  parameter Real k11(unit="1") = k10 + 1 "Grid index of slot 11";
  parameter Real g11(unit="1") = max(0, min(1, k_max - k11 + 1)) "1 if slot 11 is a line of the road, else 0";
  parameter Real w11(unit="rad/s") = two_pi*(k11*dn*speed*g11) "Angular frequency of slot 11";
  parameter Real A11(unit="m") = g11*B*k11^mh "Amplitude of slot 11";
  parameter Real x11(unit="1") = mod(a_lcg*x10, M_lcg) "Generator state of slot 11";
  parameter Real phi11(unit="rad") = g11*x11*c_phi "Phase of slot 11";
  parameter Real k12(unit="1") = k11 + 1 "Grid index of slot 12";
  parameter Real g12(unit="1") = max(0, min(1, k_max - k12 + 1)) "1 if slot 12 is a line of the road, else 0";
  parameter Real w12(unit="rad/s") = two_pi*(k12*dn*speed*g12) "Angular frequency of slot 12";
  parameter Real A12(unit="m") = g12*B*k12^mh "Amplitude of slot 12";
  parameter Real x12(unit="1") = mod(a_lcg*x11, M_lcg) "Generator state of slot 12";
  parameter Real phi12(unit="rad") = g12*x12*c_phi "Phase of slot 12";
  parameter Real k13(unit="1") = k12 + 1 "Grid index of slot 13";
  parameter Real g13(unit="1") = max(0, min(1, k_max - k13 + 1)) "1 if slot 13 is a line of the road, else 0";
  parameter Real w13(unit="rad/s") = two_pi*(k13*dn*speed*g13) "Angular frequency of slot 13";
  parameter Real A13(unit="m") = g13*B*k13^mh "Amplitude of slot 13";
  parameter Real x13(unit="1") = mod(a_lcg*x12, M_lcg) "Generator state of slot 13";
  parameter Real phi13(unit="rad") = g13*x13*c_phi "Phase of slot 13";
  parameter Real k14(unit="1") = k13 + 1 "Grid index of slot 14";
  parameter Real g14(unit="1") = max(0, min(1, k_max - k14 + 1)) "1 if slot 14 is a line of the road, else 0";
  parameter Real w14(unit="rad/s") = two_pi*(k14*dn*speed*g14) "Angular frequency of slot 14";
  parameter Real A14(unit="m") = g14*B*k14^mh "Amplitude of slot 14";
  parameter Real x14(unit="1") = mod(a_lcg*x13, M_lcg) "Generator state of slot 14";
  parameter Real phi14(unit="rad") = g14*x14*c_phi "Phase of slot 14";
  parameter Real k15(unit="1") = k14 + 1 "Grid index of slot 15";
  parameter Real g15(unit="1") = max(0, min(1, k_max - k15 + 1)) "1 if slot 15 is a line of the road, else 0";
  parameter Real w15(unit="rad/s") = two_pi*(k15*dn*speed*g15) "Angular frequency of slot 15";
  parameter Real A15(unit="m") = g15*B*k15^mh "Amplitude of slot 15";
  parameter Real x15(unit="1") = mod(a_lcg*x14, M_lcg) "Generator state of slot 15";
  parameter Real phi15(unit="rad") = g15*x15*c_phi "Phase of slot 15";
  parameter Real k16(unit="1") = k15 + 1 "Grid index of slot 16";
  parameter Real g16(unit="1") = max(0, min(1, k_max - k16 + 1)) "1 if slot 16 is a line of the road, else 0";
  parameter Real w16(unit="rad/s") = two_pi*(k16*dn*speed*g16) "Angular frequency of slot 16";
  parameter Real A16(unit="m") = g16*B*k16^mh "Amplitude of slot 16";
  parameter Real x16(unit="1") = mod(a_lcg*x15, M_lcg) "Generator state of slot 16";
  parameter Real phi16(unit="rad") = g16*x16*c_phi "Phase of slot 16";
  parameter Real k17(unit="1") = k16 + 1 "Grid index of slot 17";
  parameter Real g17(unit="1") = max(0, min(1, k_max - k17 + 1)) "1 if slot 17 is a line of the road, else 0";
  parameter Real w17(unit="rad/s") = two_pi*(k17*dn*speed*g17) "Angular frequency of slot 17";
  parameter Real A17(unit="m") = g17*B*k17^mh "Amplitude of slot 17";
  parameter Real x17(unit="1") = mod(a_lcg*x16, M_lcg) "Generator state of slot 17";
  parameter Real phi17(unit="rad") = g17*x17*c_phi "Phase of slot 17";
  parameter Real k18(unit="1") = k17 + 1 "Grid index of slot 18";
  parameter Real g18(unit="1") = max(0, min(1, k_max - k18 + 1)) "1 if slot 18 is a line of the road, else 0";
  parameter Real w18(unit="rad/s") = two_pi*(k18*dn*speed*g18) "Angular frequency of slot 18";
  parameter Real A18(unit="m") = g18*B*k18^mh "Amplitude of slot 18";
  parameter Real x18(unit="1") = mod(a_lcg*x17, M_lcg) "Generator state of slot 18";
  parameter Real phi18(unit="rad") = g18*x18*c_phi "Phase of slot 18";
  parameter Real k19(unit="1") = k18 + 1 "Grid index of slot 19";
  parameter Real g19(unit="1") = max(0, min(1, k_max - k19 + 1)) "1 if slot 19 is a line of the road, else 0";
  parameter Real w19(unit="rad/s") = two_pi*(k19*dn*speed*g19) "Angular frequency of slot 19";
  parameter Real A19(unit="m") = g19*B*k19^mh "Amplitude of slot 19";
  parameter Real x19(unit="1") = mod(a_lcg*x18, M_lcg) "Generator state of slot 19";
  parameter Real phi19(unit="rad") = g19*x19*c_phi "Phase of slot 19";
  parameter Real k20(unit="1") = k19 + 1 "Grid index of slot 20";
  parameter Real g20(unit="1") = max(0, min(1, k_max - k20 + 1)) "1 if slot 20 is a line of the road, else 0";
  parameter Real w20(unit="rad/s") = two_pi*(k20*dn*speed*g20) "Angular frequency of slot 20";
  parameter Real A20(unit="m") = g20*B*k20^mh "Amplitude of slot 20";
  parameter Real x20(unit="1") = mod(a_lcg*x19, M_lcg) "Generator state of slot 20";
  parameter Real phi20(unit="rad") = g20*x20*c_phi "Phase of slot 20";
  parameter Real k21(unit="1") = k20 + 1 "Grid index of slot 21";
  parameter Real g21(unit="1") = max(0, min(1, k_max - k21 + 1)) "1 if slot 21 is a line of the road, else 0";
  parameter Real w21(unit="rad/s") = two_pi*(k21*dn*speed*g21) "Angular frequency of slot 21";
  parameter Real A21(unit="m") = g21*B*k21^mh "Amplitude of slot 21";
  parameter Real x21(unit="1") = mod(a_lcg*x20, M_lcg) "Generator state of slot 21";
  parameter Real phi21(unit="rad") = g21*x21*c_phi "Phase of slot 21";
  parameter Real k22(unit="1") = k21 + 1 "Grid index of slot 22";
  parameter Real g22(unit="1") = max(0, min(1, k_max - k22 + 1)) "1 if slot 22 is a line of the road, else 0";
  parameter Real w22(unit="rad/s") = two_pi*(k22*dn*speed*g22) "Angular frequency of slot 22";
  parameter Real A22(unit="m") = g22*B*k22^mh "Amplitude of slot 22";
  parameter Real x22(unit="1") = mod(a_lcg*x21, M_lcg) "Generator state of slot 22";
  parameter Real phi22(unit="rad") = g22*x22*c_phi "Phase of slot 22";
  parameter Real k23(unit="1") = k22 + 1 "Grid index of slot 23";
  parameter Real g23(unit="1") = max(0, min(1, k_max - k23 + 1)) "1 if slot 23 is a line of the road, else 0";
  parameter Real w23(unit="rad/s") = two_pi*(k23*dn*speed*g23) "Angular frequency of slot 23";
  parameter Real A23(unit="m") = g23*B*k23^mh "Amplitude of slot 23";
  parameter Real x23(unit="1") = mod(a_lcg*x22, M_lcg) "Generator state of slot 23";
  parameter Real phi23(unit="rad") = g23*x23*c_phi "Phase of slot 23";
  parameter Real k24(unit="1") = k23 + 1 "Grid index of slot 24";
  parameter Real g24(unit="1") = max(0, min(1, k_max - k24 + 1)) "1 if slot 24 is a line of the road, else 0";
  parameter Real w24(unit="rad/s") = two_pi*(k24*dn*speed*g24) "Angular frequency of slot 24";
  parameter Real A24(unit="m") = g24*B*k24^mh "Amplitude of slot 24";
  parameter Real x24(unit="1") = mod(a_lcg*x23, M_lcg) "Generator state of slot 24";
  parameter Real phi24(unit="rad") = g24*x24*c_phi "Phase of slot 24";
  parameter Real k25(unit="1") = k24 + 1 "Grid index of slot 25";
  parameter Real g25(unit="1") = max(0, min(1, k_max - k25 + 1)) "1 if slot 25 is a line of the road, else 0";
  parameter Real w25(unit="rad/s") = two_pi*(k25*dn*speed*g25) "Angular frequency of slot 25";
  parameter Real A25(unit="m") = g25*B*k25^mh "Amplitude of slot 25";
  parameter Real x25(unit="1") = mod(a_lcg*x24, M_lcg) "Generator state of slot 25";
  parameter Real phi25(unit="rad") = g25*x25*c_phi "Phase of slot 25";
  Real P1(unit="m") "Displacement of slot 1";
  Real P2(unit="m") "Displacement of slot 2";
  Real P3(unit="m") "Displacement of slot 3";
  Real P4(unit="m") "Displacement of slot 4";
  Real P5(unit="m") "Displacement of slot 5";
  Real P6(unit="m") "Displacement of slot 6";
  Real P7(unit="m") "Displacement of slot 7";
  Real P8(unit="m") "Displacement of slot 8";
  Real P9(unit="m") "Displacement of slot 9";
  Real P10(unit="m") "Displacement of slot 10";
  Real P11(unit="m") "Displacement of slot 11";
  Real P12(unit="m") "Displacement of slot 12";
  Real P13(unit="m") "Displacement of slot 13";
  Real P14(unit="m") "Displacement of slot 14";
  Real P15(unit="m") "Displacement of slot 15";
  Real P16(unit="m") "Displacement of slot 16";
  Real P17(unit="m") "Displacement of slot 17";
  Real P18(unit="m") "Displacement of slot 18";
  Real P19(unit="m") "Displacement of slot 19";
  Real P20(unit="m") "Displacement of slot 20";
  Real P21(unit="m") "Displacement of slot 21";
  Real P22(unit="m") "Displacement of slot 22";
  Real P23(unit="m") "Displacement of slot 23";
  Real P24(unit="m") "Displacement of slot 24";
  Real P25(unit="m") "Displacement of slot 25";
equation
  P1 = A1*cos(w1*tau + phi1);
  P2 = A2*cos(w2*tau + phi2);
  P3 = A3*cos(w3*tau + phi3);
  P4 = A4*cos(w4*tau + phi4);
  P5 = A5*cos(w5*tau + phi5);
  P6 = A6*cos(w6*tau + phi6);
  P7 = A7*cos(w7*tau + phi7);
  P8 = A8*cos(w8*tau + phi8);
  P9 = A9*cos(w9*tau + phi9);
  P10 = A10*cos(w10*tau + phi10);
  P11 = A11*cos(w11*tau + phi11);
  P12 = A12*cos(w12*tau + phi12);
  P13 = A13*cos(w13*tau + phi13);
  P14 = A14*cos(w14*tau + phi14);
  P15 = A15*cos(w15*tau + phi15);
  P16 = A16*cos(w16*tau + phi16);
  P17 = A17*cos(w17*tau + phi17);
  P18 = A18*cos(w18*tau + phi18);
  P19 = A19*cos(w19*tau + phi19);
  P20 = A20*cos(w20*tau + phi20);
  P21 = A21*cos(w21*tau + phi21);
  P22 = A22*cos(w22*tau + phi22);
  P23 = A23*cos(w23*tau + phi23);
  P24 = A24*cos(w24*tau + phi24);
  P25 = A25*cos(w25*tau + phi25);
  y0 = P1
    + P2
    + P3
    + P4
    + P5
    + P6
    + P7
    + P8
    + P9
    + P10
    + P11
    + P12
    + P13
    + P14
    + P15
    + P16
    + P17
    + P18
    + P19
    + P20
    + P21
    + P22
    + P23
    + P24
    + P25;
  y1 = -(A1*w1*sin(w1*tau + phi1)
    + A2*w2*sin(w2*tau + phi2)
    + A3*w3*sin(w3*tau + phi3)
    + A4*w4*sin(w4*tau + phi4)
    + A5*w5*sin(w5*tau + phi5)
    + A6*w6*sin(w6*tau + phi6)
    + A7*w7*sin(w7*tau + phi7)
    + A8*w8*sin(w8*tau + phi8)
    + A9*w9*sin(w9*tau + phi9)
    + A10*w10*sin(w10*tau + phi10)
    + A11*w11*sin(w11*tau + phi11)
    + A12*w12*sin(w12*tau + phi12)
    + A13*w13*sin(w13*tau + phi13)
    + A14*w14*sin(w14*tau + phi14)
    + A15*w15*sin(w15*tau + phi15)
    + A16*w16*sin(w16*tau + phi16)
    + A17*w17*sin(w17*tau + phi17)
    + A18*w18*sin(w18*tau + phi18)
    + A19*w19*sin(w19*tau + phi19)
    + A20*w20*sin(w20*tau + phi20)
    + A21*w21*sin(w21*tau + phi21)
    + A22*w22*sin(w22*tau + phi22)
    + A23*w23*sin(w23*tau + phi23)
    + A24*w24*sin(w24*tau + phi24)
    + A25*w25*sin(w25*tau + phi25));
  y2 = -(w1^2*P1
    + w2^2*P2
    + w3^2*P3
    + w4^2*P4
    + w5^2*P5
    + w6^2*P6
    + w7^2*P7
    + w8^2*P8
    + w9^2*P9
    + w10^2*P10
    + w11^2*P11
    + w12^2*P12
    + w13^2*P13
    + w14^2*P14
    + w15^2*P15
    + w16^2*P16
    + w17^2*P17
    + w18^2*P18
    + w19^2*P19
    + w20^2*P20
    + w21^2*P21
    + w22^2*P22
    + w23^2*P23
    + w24^2*P24
    + w25^2*P25);
  annotation(Documentation(info="<html>
<p>25 line slots j = 1..25 of the ISO 8608 road of <code>MountFMI.FMUs.BaseRoad</code>:
<code>y0 = sum_j A_j cos(w_j tau + phi_j)</code> and its exact time derivatives
<code>y1</code>, <code>y2</code>, where slot j is the line of grid index <code>k = k0 + j</code>:</p>
<pre>    k = k0 + j,   w_j = 2 pi ((k dn) speed),   A_j = B k^mh,   phi_j = x_j (2 pi / M)
    x_j = mod(16807 x_(j-1), M),   x_0 = xs,   M = 2^31 - 1</pre>
<p>A slot past the road's last line (<code>k &gt; k_max</code>) has frequency, amplitude and phase
0, so its cos and sin take the fast path of the runtime's deterministic trigonometry.
<code>x_j</code> is the Park-Miller minimal standard generator: integers below 2^46, so
<code>mod</code> (<code>a - floor(a/M) M</code>) is exact in IEEE double on every platform.
Written by <code>modelica/generate_base_road.py</code>.</p>
</html>"));
end RoadLines;
