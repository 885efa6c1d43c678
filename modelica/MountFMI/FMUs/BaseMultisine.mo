within MountFMI.FMUs;
model BaseMultisine "Multisine base motion, up to 32 lines given as parameters: no inputs, motion out"
  extends MountFMI.Sources.PartialBaseMotion;
  parameter Real f1(unit="Hz", quantity="Frequency", min=0) = 1 "Frequency of line 1";
  parameter Real A1(unit="m", quantity="Length") = 0.001 "Displacement amplitude of line 1 (0: unused)";
  parameter Real phi1(unit="rad", quantity="Angle") = 0 "Phase of line 1 (cosine convention)";
  parameter Real f2(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 2";
  parameter Real A2(unit="m", quantity="Length") = 0 "Displacement amplitude of line 2 (0: unused)";
  parameter Real phi2(unit="rad", quantity="Angle") = 0 "Phase of line 2 (cosine convention)";
  parameter Real f3(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 3";
  parameter Real A3(unit="m", quantity="Length") = 0 "Displacement amplitude of line 3 (0: unused)";
  parameter Real phi3(unit="rad", quantity="Angle") = 0 "Phase of line 3 (cosine convention)";
  parameter Real f4(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 4";
  parameter Real A4(unit="m", quantity="Length") = 0 "Displacement amplitude of line 4 (0: unused)";
  parameter Real phi4(unit="rad", quantity="Angle") = 0 "Phase of line 4 (cosine convention)";
  parameter Real f5(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 5";
  parameter Real A5(unit="m", quantity="Length") = 0 "Displacement amplitude of line 5 (0: unused)";
  parameter Real phi5(unit="rad", quantity="Angle") = 0 "Phase of line 5 (cosine convention)";
  parameter Real f6(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 6";
  parameter Real A6(unit="m", quantity="Length") = 0 "Displacement amplitude of line 6 (0: unused)";
  parameter Real phi6(unit="rad", quantity="Angle") = 0 "Phase of line 6 (cosine convention)";
  parameter Real f7(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 7";
  parameter Real A7(unit="m", quantity="Length") = 0 "Displacement amplitude of line 7 (0: unused)";
  parameter Real phi7(unit="rad", quantity="Angle") = 0 "Phase of line 7 (cosine convention)";
  parameter Real f8(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 8";
  parameter Real A8(unit="m", quantity="Length") = 0 "Displacement amplitude of line 8 (0: unused)";
  parameter Real phi8(unit="rad", quantity="Angle") = 0 "Phase of line 8 (cosine convention)";
  parameter Real f9(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 9";
  parameter Real A9(unit="m", quantity="Length") = 0 "Displacement amplitude of line 9 (0: unused)";
  parameter Real phi9(unit="rad", quantity="Angle") = 0 "Phase of line 9 (cosine convention)";
  parameter Real f10(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 10";
  parameter Real A10(unit="m", quantity="Length") = 0 "Displacement amplitude of line 10 (0: unused)";
  parameter Real phi10(unit="rad", quantity="Angle") = 0 "Phase of line 10 (cosine convention)";
  parameter Real f11(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 11";
  parameter Real A11(unit="m", quantity="Length") = 0 "Displacement amplitude of line 11 (0: unused)";
  parameter Real phi11(unit="rad", quantity="Angle") = 0 "Phase of line 11 (cosine convention)";
  parameter Real f12(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 12";
  parameter Real A12(unit="m", quantity="Length") = 0 "Displacement amplitude of line 12 (0: unused)";
  parameter Real phi12(unit="rad", quantity="Angle") = 0 "Phase of line 12 (cosine convention)";
  parameter Real f13(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 13";
  parameter Real A13(unit="m", quantity="Length") = 0 "Displacement amplitude of line 13 (0: unused)";
  parameter Real phi13(unit="rad", quantity="Angle") = 0 "Phase of line 13 (cosine convention)";
  parameter Real f14(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 14";
  parameter Real A14(unit="m", quantity="Length") = 0 "Displacement amplitude of line 14 (0: unused)";
  parameter Real phi14(unit="rad", quantity="Angle") = 0 "Phase of line 14 (cosine convention)";
  parameter Real f15(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 15";
  parameter Real A15(unit="m", quantity="Length") = 0 "Displacement amplitude of line 15 (0: unused)";
  parameter Real phi15(unit="rad", quantity="Angle") = 0 "Phase of line 15 (cosine convention)";
  parameter Real f16(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 16";
  parameter Real A16(unit="m", quantity="Length") = 0 "Displacement amplitude of line 16 (0: unused)";
  parameter Real phi16(unit="rad", quantity="Angle") = 0 "Phase of line 16 (cosine convention)";
  parameter Real f17(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 17";
  parameter Real A17(unit="m", quantity="Length") = 0 "Displacement amplitude of line 17 (0: unused)";
  parameter Real phi17(unit="rad", quantity="Angle") = 0 "Phase of line 17 (cosine convention)";
  parameter Real f18(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 18";
  parameter Real A18(unit="m", quantity="Length") = 0 "Displacement amplitude of line 18 (0: unused)";
  parameter Real phi18(unit="rad", quantity="Angle") = 0 "Phase of line 18 (cosine convention)";
  parameter Real f19(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 19";
  parameter Real A19(unit="m", quantity="Length") = 0 "Displacement amplitude of line 19 (0: unused)";
  parameter Real phi19(unit="rad", quantity="Angle") = 0 "Phase of line 19 (cosine convention)";
  parameter Real f20(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 20";
  parameter Real A20(unit="m", quantity="Length") = 0 "Displacement amplitude of line 20 (0: unused)";
  parameter Real phi20(unit="rad", quantity="Angle") = 0 "Phase of line 20 (cosine convention)";
  parameter Real f21(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 21";
  parameter Real A21(unit="m", quantity="Length") = 0 "Displacement amplitude of line 21 (0: unused)";
  parameter Real phi21(unit="rad", quantity="Angle") = 0 "Phase of line 21 (cosine convention)";
  parameter Real f22(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 22";
  parameter Real A22(unit="m", quantity="Length") = 0 "Displacement amplitude of line 22 (0: unused)";
  parameter Real phi22(unit="rad", quantity="Angle") = 0 "Phase of line 22 (cosine convention)";
  parameter Real f23(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 23";
  parameter Real A23(unit="m", quantity="Length") = 0 "Displacement amplitude of line 23 (0: unused)";
  parameter Real phi23(unit="rad", quantity="Angle") = 0 "Phase of line 23 (cosine convention)";
  parameter Real f24(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 24";
  parameter Real A24(unit="m", quantity="Length") = 0 "Displacement amplitude of line 24 (0: unused)";
  parameter Real phi24(unit="rad", quantity="Angle") = 0 "Phase of line 24 (cosine convention)";
  parameter Real f25(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 25";
  parameter Real A25(unit="m", quantity="Length") = 0 "Displacement amplitude of line 25 (0: unused)";
  parameter Real phi25(unit="rad", quantity="Angle") = 0 "Phase of line 25 (cosine convention)";
  parameter Real f26(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 26";
  parameter Real A26(unit="m", quantity="Length") = 0 "Displacement amplitude of line 26 (0: unused)";
  parameter Real phi26(unit="rad", quantity="Angle") = 0 "Phase of line 26 (cosine convention)";
  parameter Real f27(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 27";
  parameter Real A27(unit="m", quantity="Length") = 0 "Displacement amplitude of line 27 (0: unused)";
  parameter Real phi27(unit="rad", quantity="Angle") = 0 "Phase of line 27 (cosine convention)";
  parameter Real f28(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 28";
  parameter Real A28(unit="m", quantity="Length") = 0 "Displacement amplitude of line 28 (0: unused)";
  parameter Real phi28(unit="rad", quantity="Angle") = 0 "Phase of line 28 (cosine convention)";
  parameter Real f29(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 29";
  parameter Real A29(unit="m", quantity="Length") = 0 "Displacement amplitude of line 29 (0: unused)";
  parameter Real phi29(unit="rad", quantity="Angle") = 0 "Phase of line 29 (cosine convention)";
  parameter Real f30(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 30";
  parameter Real A30(unit="m", quantity="Length") = 0 "Displacement amplitude of line 30 (0: unused)";
  parameter Real phi30(unit="rad", quantity="Angle") = 0 "Phase of line 30 (cosine convention)";
  parameter Real f31(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 31";
  parameter Real A31(unit="m", quantity="Length") = 0 "Displacement amplitude of line 31 (0: unused)";
  parameter Real phi31(unit="rad", quantity="Angle") = 0 "Phase of line 31 (cosine convention)";
  parameter Real f32(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 32";
  parameter Real A32(unit="m", quantity="Length") = 0 "Displacement amplitude of line 32 (0: unused)";
  parameter Real phi32(unit="rad", quantity="Angle") = 0 "Phase of line 32 (cosine convention)";
protected
  Real th1(unit="rad") "Phase angle of line 1";
  Real c1(unit="1") "cos(th1)";
  Real th2(unit="rad") "Phase angle of line 2";
  Real c2(unit="1") "cos(th2)";
  Real th3(unit="rad") "Phase angle of line 3";
  Real c3(unit="1") "cos(th3)";
  Real th4(unit="rad") "Phase angle of line 4";
  Real c4(unit="1") "cos(th4)";
  Real th5(unit="rad") "Phase angle of line 5";
  Real c5(unit="1") "cos(th5)";
  Real th6(unit="rad") "Phase angle of line 6";
  Real c6(unit="1") "cos(th6)";
  Real th7(unit="rad") "Phase angle of line 7";
  Real c7(unit="1") "cos(th7)";
  Real th8(unit="rad") "Phase angle of line 8";
  Real c8(unit="1") "cos(th8)";
  Real th9(unit="rad") "Phase angle of line 9";
  Real c9(unit="1") "cos(th9)";
  Real th10(unit="rad") "Phase angle of line 10";
  Real c10(unit="1") "cos(th10)";
  Real th11(unit="rad") "Phase angle of line 11";
  Real c11(unit="1") "cos(th11)";
  Real th12(unit="rad") "Phase angle of line 12";
  Real c12(unit="1") "cos(th12)";
  Real th13(unit="rad") "Phase angle of line 13";
  Real c13(unit="1") "cos(th13)";
  Real th14(unit="rad") "Phase angle of line 14";
  Real c14(unit="1") "cos(th14)";
  Real th15(unit="rad") "Phase angle of line 15";
  Real c15(unit="1") "cos(th15)";
  Real th16(unit="rad") "Phase angle of line 16";
  Real c16(unit="1") "cos(th16)";
  Real th17(unit="rad") "Phase angle of line 17";
  Real c17(unit="1") "cos(th17)";
  Real th18(unit="rad") "Phase angle of line 18";
  Real c18(unit="1") "cos(th18)";
  Real th19(unit="rad") "Phase angle of line 19";
  Real c19(unit="1") "cos(th19)";
  Real th20(unit="rad") "Phase angle of line 20";
  Real c20(unit="1") "cos(th20)";
  Real th21(unit="rad") "Phase angle of line 21";
  Real c21(unit="1") "cos(th21)";
  Real th22(unit="rad") "Phase angle of line 22";
  Real c22(unit="1") "cos(th22)";
  Real th23(unit="rad") "Phase angle of line 23";
  Real c23(unit="1") "cos(th23)";
  Real th24(unit="rad") "Phase angle of line 24";
  Real c24(unit="1") "cos(th24)";
  Real th25(unit="rad") "Phase angle of line 25";
  Real c25(unit="1") "cos(th25)";
  Real th26(unit="rad") "Phase angle of line 26";
  Real c26(unit="1") "cos(th26)";
  Real th27(unit="rad") "Phase angle of line 27";
  Real c27(unit="1") "cos(th27)";
  Real th28(unit="rad") "Phase angle of line 28";
  Real c28(unit="1") "cos(th28)";
  Real th29(unit="rad") "Phase angle of line 29";
  Real c29(unit="1") "cos(th29)";
  Real th30(unit="rad") "Phase angle of line 30";
  Real c30(unit="1") "cos(th30)";
  Real th31(unit="rad") "Phase angle of line 31";
  Real c31(unit="1") "cos(th31)";
  Real th32(unit="rad") "Phase angle of line 32";
  Real c32(unit="1") "cos(th32)";
  Real sn1(unit="1") "sin(th1)";
  Real sn2(unit="1") "sin(th2)";
  Real sn3(unit="1") "sin(th3)";
  Real sn4(unit="1") "sin(th4)";
  Real sn5(unit="1") "sin(th5)";
  Real sn6(unit="1") "sin(th6)";
  Real sn7(unit="1") "sin(th7)";
  Real sn8(unit="1") "sin(th8)";
  Real sn9(unit="1") "sin(th9)";
  Real sn10(unit="1") "sin(th10)";
  Real sn11(unit="1") "sin(th11)";
  Real sn12(unit="1") "sin(th12)";
  Real sn13(unit="1") "sin(th13)";
  Real sn14(unit="1") "sin(th14)";
  Real sn15(unit="1") "sin(th15)";
  Real sn16(unit="1") "sin(th16)";
  Real sn17(unit="1") "sin(th17)";
  Real sn18(unit="1") "sin(th18)";
  Real sn19(unit="1") "sin(th19)";
  Real sn20(unit="1") "sin(th20)";
  Real sn21(unit="1") "sin(th21)";
  Real sn22(unit="1") "sin(th22)";
  Real sn23(unit="1") "sin(th23)";
  Real sn24(unit="1") "sin(th24)";
  Real sn25(unit="1") "sin(th25)";
  Real sn26(unit="1") "sin(th26)";
  Real sn27(unit="1") "sin(th27)";
  Real sn28(unit="1") "sin(th28)";
  Real sn29(unit="1") "sin(th29)";
  Real sn30(unit="1") "sin(th30)";
  Real sn31(unit="1") "sin(th31)";
  Real sn32(unit="1") "sin(th32)";
equation
  th1 = 2*pi*f1*tau + phi1;
  c1 = cos(th1);
  sn1 = sin(th1);
  th2 = 2*pi*f2*tau + phi2;
  c2 = cos(th2);
  sn2 = sin(th2);
  th3 = 2*pi*f3*tau + phi3;
  c3 = cos(th3);
  sn3 = sin(th3);
  th4 = 2*pi*f4*tau + phi4;
  c4 = cos(th4);
  sn4 = sin(th4);
  th5 = 2*pi*f5*tau + phi5;
  c5 = cos(th5);
  sn5 = sin(th5);
  th6 = 2*pi*f6*tau + phi6;
  c6 = cos(th6);
  sn6 = sin(th6);
  th7 = 2*pi*f7*tau + phi7;
  c7 = cos(th7);
  sn7 = sin(th7);
  th8 = 2*pi*f8*tau + phi8;
  c8 = cos(th8);
  sn8 = sin(th8);
  th9 = 2*pi*f9*tau + phi9;
  c9 = cos(th9);
  sn9 = sin(th9);
  th10 = 2*pi*f10*tau + phi10;
  c10 = cos(th10);
  sn10 = sin(th10);
  th11 = 2*pi*f11*tau + phi11;
  c11 = cos(th11);
  sn11 = sin(th11);
  th12 = 2*pi*f12*tau + phi12;
  c12 = cos(th12);
  sn12 = sin(th12);
  th13 = 2*pi*f13*tau + phi13;
  c13 = cos(th13);
  sn13 = sin(th13);
  th14 = 2*pi*f14*tau + phi14;
  c14 = cos(th14);
  sn14 = sin(th14);
  th15 = 2*pi*f15*tau + phi15;
  c15 = cos(th15);
  sn15 = sin(th15);
  th16 = 2*pi*f16*tau + phi16;
  c16 = cos(th16);
  sn16 = sin(th16);
  th17 = 2*pi*f17*tau + phi17;
  c17 = cos(th17);
  sn17 = sin(th17);
  th18 = 2*pi*f18*tau + phi18;
  c18 = cos(th18);
  sn18 = sin(th18);
  th19 = 2*pi*f19*tau + phi19;
  c19 = cos(th19);
  sn19 = sin(th19);
  th20 = 2*pi*f20*tau + phi20;
  c20 = cos(th20);
  sn20 = sin(th20);
  th21 = 2*pi*f21*tau + phi21;
  c21 = cos(th21);
  sn21 = sin(th21);
  th22 = 2*pi*f22*tau + phi22;
  c22 = cos(th22);
  sn22 = sin(th22);
  th23 = 2*pi*f23*tau + phi23;
  c23 = cos(th23);
  sn23 = sin(th23);
  th24 = 2*pi*f24*tau + phi24;
  c24 = cos(th24);
  sn24 = sin(th24);
  th25 = 2*pi*f25*tau + phi25;
  c25 = cos(th25);
  sn25 = sin(th25);
  th26 = 2*pi*f26*tau + phi26;
  c26 = cos(th26);
  sn26 = sin(th26);
  th27 = 2*pi*f27*tau + phi27;
  c27 = cos(th27);
  sn27 = sin(th27);
  th28 = 2*pi*f28*tau + phi28;
  c28 = cos(th28);
  sn28 = sin(th28);
  th29 = 2*pi*f29*tau + phi29;
  c29 = cos(th29);
  sn29 = sin(th29);
  th30 = 2*pi*f30*tau + phi30;
  c30 = cos(th30);
  sn30 = sin(th30);
  th31 = 2*pi*f31*tau + phi31;
  c31 = cos(th31);
  sn31 = sin(th31);
  th32 = 2*pi*f32*tau + phi32;
  c32 = cos(th32);
  sn32 = sin(th32);
  g0 = A1*c1
    + A2*c2
    + A3*c3
    + A4*c4
    + A5*c5
    + A6*c6
    + A7*c7
    + A8*c8
    + A9*c9
    + A10*c10
    + A11*c11
    + A12*c12
    + A13*c13
    + A14*c14
    + A15*c15
    + A16*c16
    + A17*c17
    + A18*c18
    + A19*c19
    + A20*c20
    + A21*c21
    + A22*c22
    + A23*c23
    + A24*c24
    + A25*c25
    + A26*c26
    + A27*c27
    + A28*c28
    + A29*c29
    + A30*c30
    + A31*c31
    + A32*c32;
  g1 = -(A1*(2*pi*f1)*sn1
    + A2*(2*pi*f2)*sn2
    + A3*(2*pi*f3)*sn3
    + A4*(2*pi*f4)*sn4
    + A5*(2*pi*f5)*sn5
    + A6*(2*pi*f6)*sn6
    + A7*(2*pi*f7)*sn7
    + A8*(2*pi*f8)*sn8
    + A9*(2*pi*f9)*sn9
    + A10*(2*pi*f10)*sn10
    + A11*(2*pi*f11)*sn11
    + A12*(2*pi*f12)*sn12
    + A13*(2*pi*f13)*sn13
    + A14*(2*pi*f14)*sn14
    + A15*(2*pi*f15)*sn15
    + A16*(2*pi*f16)*sn16
    + A17*(2*pi*f17)*sn17
    + A18*(2*pi*f18)*sn18
    + A19*(2*pi*f19)*sn19
    + A20*(2*pi*f20)*sn20
    + A21*(2*pi*f21)*sn21
    + A22*(2*pi*f22)*sn22
    + A23*(2*pi*f23)*sn23
    + A24*(2*pi*f24)*sn24
    + A25*(2*pi*f25)*sn25
    + A26*(2*pi*f26)*sn26
    + A27*(2*pi*f27)*sn27
    + A28*(2*pi*f28)*sn28
    + A29*(2*pi*f29)*sn29
    + A30*(2*pi*f30)*sn30
    + A31*(2*pi*f31)*sn31
    + A32*(2*pi*f32)*sn32);
  g2 = -(A1*(2*pi*f1)^2*c1
    + A2*(2*pi*f2)^2*c2
    + A3*(2*pi*f3)^2*c3
    + A4*(2*pi*f4)^2*c4
    + A5*(2*pi*f5)^2*c5
    + A6*(2*pi*f6)^2*c6
    + A7*(2*pi*f7)^2*c7
    + A8*(2*pi*f8)^2*c8
    + A9*(2*pi*f9)^2*c9
    + A10*(2*pi*f10)^2*c10
    + A11*(2*pi*f11)^2*c11
    + A12*(2*pi*f12)^2*c12
    + A13*(2*pi*f13)^2*c13
    + A14*(2*pi*f14)^2*c14
    + A15*(2*pi*f15)^2*c15
    + A16*(2*pi*f16)^2*c16
    + A17*(2*pi*f17)^2*c17
    + A18*(2*pi*f18)^2*c18
    + A19*(2*pi*f19)^2*c19
    + A20*(2*pi*f20)^2*c20
    + A21*(2*pi*f21)^2*c21
    + A22*(2*pi*f22)^2*c22
    + A23*(2*pi*f23)^2*c23
    + A24*(2*pi*f24)^2*c24
    + A25*(2*pi*f25)^2*c25
    + A26*(2*pi*f26)^2*c26
    + A27*(2*pi*f27)^2*c27
    + A28*(2*pi*f28)^2*c28
    + A29*(2*pi*f29)^2*c29
    + A30*(2*pi*f30)^2*c30
    + A31*(2*pi*f31)^2*c31
    + A32*(2*pi*f32)^2*c32);
  annotation(__MountFMI(role="baseExcitation", signal="multisine"),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>A sum of cosines <code>g = sum_k A_k cos(2 pi f_k tau + phi_k)</code>, k = 1..32 (the FMI 2
scalar parameters <code>f1..f32</code>, <code>A1..A32</code>, <code>phi1..phi32</code>; a line with
<code>A_k = 0</code> is unused), the formula of <code>mountfmi.excitation.Multisine</code> (and of
every line-spectrum signal of the harness), with the envelope, delay and repetition of
<code>MountFMI.Sources.PartialBaseMotion</code>. 32 lines is a fixed maximum (one FMU has a fixed
set of scalar variables); <code>BaseRandom</code> takes up to 128. <code>v</code>, <code>a</code>
are the exact derivatives of <code>s</code>.</p>
</html>"));
end BaseMultisine;
