within MountFMI.FMUs;
model BaseRandom "Random-phase line-spectrum base motion (band-limited random, ISO 8608 road), up to 128 lines given as parameters: no inputs, motion out"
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
  parameter Real f33(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 33";
  parameter Real A33(unit="m", quantity="Length") = 0 "Displacement amplitude of line 33 (0: unused)";
  parameter Real phi33(unit="rad", quantity="Angle") = 0 "Phase of line 33 (cosine convention)";
  parameter Real f34(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 34";
  parameter Real A34(unit="m", quantity="Length") = 0 "Displacement amplitude of line 34 (0: unused)";
  parameter Real phi34(unit="rad", quantity="Angle") = 0 "Phase of line 34 (cosine convention)";
  parameter Real f35(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 35";
  parameter Real A35(unit="m", quantity="Length") = 0 "Displacement amplitude of line 35 (0: unused)";
  parameter Real phi35(unit="rad", quantity="Angle") = 0 "Phase of line 35 (cosine convention)";
  parameter Real f36(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 36";
  parameter Real A36(unit="m", quantity="Length") = 0 "Displacement amplitude of line 36 (0: unused)";
  parameter Real phi36(unit="rad", quantity="Angle") = 0 "Phase of line 36 (cosine convention)";
  parameter Real f37(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 37";
  parameter Real A37(unit="m", quantity="Length") = 0 "Displacement amplitude of line 37 (0: unused)";
  parameter Real phi37(unit="rad", quantity="Angle") = 0 "Phase of line 37 (cosine convention)";
  parameter Real f38(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 38";
  parameter Real A38(unit="m", quantity="Length") = 0 "Displacement amplitude of line 38 (0: unused)";
  parameter Real phi38(unit="rad", quantity="Angle") = 0 "Phase of line 38 (cosine convention)";
  parameter Real f39(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 39";
  parameter Real A39(unit="m", quantity="Length") = 0 "Displacement amplitude of line 39 (0: unused)";
  parameter Real phi39(unit="rad", quantity="Angle") = 0 "Phase of line 39 (cosine convention)";
  parameter Real f40(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 40";
  parameter Real A40(unit="m", quantity="Length") = 0 "Displacement amplitude of line 40 (0: unused)";
  parameter Real phi40(unit="rad", quantity="Angle") = 0 "Phase of line 40 (cosine convention)";
  parameter Real f41(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 41";
  parameter Real A41(unit="m", quantity="Length") = 0 "Displacement amplitude of line 41 (0: unused)";
  parameter Real phi41(unit="rad", quantity="Angle") = 0 "Phase of line 41 (cosine convention)";
  parameter Real f42(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 42";
  parameter Real A42(unit="m", quantity="Length") = 0 "Displacement amplitude of line 42 (0: unused)";
  parameter Real phi42(unit="rad", quantity="Angle") = 0 "Phase of line 42 (cosine convention)";
  parameter Real f43(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 43";
  parameter Real A43(unit="m", quantity="Length") = 0 "Displacement amplitude of line 43 (0: unused)";
  parameter Real phi43(unit="rad", quantity="Angle") = 0 "Phase of line 43 (cosine convention)";
  parameter Real f44(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 44";
  parameter Real A44(unit="m", quantity="Length") = 0 "Displacement amplitude of line 44 (0: unused)";
  parameter Real phi44(unit="rad", quantity="Angle") = 0 "Phase of line 44 (cosine convention)";
  parameter Real f45(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 45";
  parameter Real A45(unit="m", quantity="Length") = 0 "Displacement amplitude of line 45 (0: unused)";
  parameter Real phi45(unit="rad", quantity="Angle") = 0 "Phase of line 45 (cosine convention)";
  parameter Real f46(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 46";
  parameter Real A46(unit="m", quantity="Length") = 0 "Displacement amplitude of line 46 (0: unused)";
  parameter Real phi46(unit="rad", quantity="Angle") = 0 "Phase of line 46 (cosine convention)";
  parameter Real f47(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 47";
  parameter Real A47(unit="m", quantity="Length") = 0 "Displacement amplitude of line 47 (0: unused)";
  parameter Real phi47(unit="rad", quantity="Angle") = 0 "Phase of line 47 (cosine convention)";
  parameter Real f48(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 48";
  parameter Real A48(unit="m", quantity="Length") = 0 "Displacement amplitude of line 48 (0: unused)";
  parameter Real phi48(unit="rad", quantity="Angle") = 0 "Phase of line 48 (cosine convention)";
  parameter Real f49(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 49";
  parameter Real A49(unit="m", quantity="Length") = 0 "Displacement amplitude of line 49 (0: unused)";
  parameter Real phi49(unit="rad", quantity="Angle") = 0 "Phase of line 49 (cosine convention)";
  parameter Real f50(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 50";
  parameter Real A50(unit="m", quantity="Length") = 0 "Displacement amplitude of line 50 (0: unused)";
  parameter Real phi50(unit="rad", quantity="Angle") = 0 "Phase of line 50 (cosine convention)";
  parameter Real f51(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 51";
  parameter Real A51(unit="m", quantity="Length") = 0 "Displacement amplitude of line 51 (0: unused)";
  parameter Real phi51(unit="rad", quantity="Angle") = 0 "Phase of line 51 (cosine convention)";
  parameter Real f52(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 52";
  parameter Real A52(unit="m", quantity="Length") = 0 "Displacement amplitude of line 52 (0: unused)";
  parameter Real phi52(unit="rad", quantity="Angle") = 0 "Phase of line 52 (cosine convention)";
  parameter Real f53(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 53";
  parameter Real A53(unit="m", quantity="Length") = 0 "Displacement amplitude of line 53 (0: unused)";
  parameter Real phi53(unit="rad", quantity="Angle") = 0 "Phase of line 53 (cosine convention)";
  parameter Real f54(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 54";
  parameter Real A54(unit="m", quantity="Length") = 0 "Displacement amplitude of line 54 (0: unused)";
  parameter Real phi54(unit="rad", quantity="Angle") = 0 "Phase of line 54 (cosine convention)";
  parameter Real f55(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 55";
  parameter Real A55(unit="m", quantity="Length") = 0 "Displacement amplitude of line 55 (0: unused)";
  parameter Real phi55(unit="rad", quantity="Angle") = 0 "Phase of line 55 (cosine convention)";
  parameter Real f56(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 56";
  parameter Real A56(unit="m", quantity="Length") = 0 "Displacement amplitude of line 56 (0: unused)";
  parameter Real phi56(unit="rad", quantity="Angle") = 0 "Phase of line 56 (cosine convention)";
  parameter Real f57(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 57";
  parameter Real A57(unit="m", quantity="Length") = 0 "Displacement amplitude of line 57 (0: unused)";
  parameter Real phi57(unit="rad", quantity="Angle") = 0 "Phase of line 57 (cosine convention)";
  parameter Real f58(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 58";
  parameter Real A58(unit="m", quantity="Length") = 0 "Displacement amplitude of line 58 (0: unused)";
  parameter Real phi58(unit="rad", quantity="Angle") = 0 "Phase of line 58 (cosine convention)";
  parameter Real f59(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 59";
  parameter Real A59(unit="m", quantity="Length") = 0 "Displacement amplitude of line 59 (0: unused)";
  parameter Real phi59(unit="rad", quantity="Angle") = 0 "Phase of line 59 (cosine convention)";
  parameter Real f60(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 60";
  parameter Real A60(unit="m", quantity="Length") = 0 "Displacement amplitude of line 60 (0: unused)";
  parameter Real phi60(unit="rad", quantity="Angle") = 0 "Phase of line 60 (cosine convention)";
  parameter Real f61(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 61";
  parameter Real A61(unit="m", quantity="Length") = 0 "Displacement amplitude of line 61 (0: unused)";
  parameter Real phi61(unit="rad", quantity="Angle") = 0 "Phase of line 61 (cosine convention)";
  parameter Real f62(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 62";
  parameter Real A62(unit="m", quantity="Length") = 0 "Displacement amplitude of line 62 (0: unused)";
  parameter Real phi62(unit="rad", quantity="Angle") = 0 "Phase of line 62 (cosine convention)";
  parameter Real f63(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 63";
  parameter Real A63(unit="m", quantity="Length") = 0 "Displacement amplitude of line 63 (0: unused)";
  parameter Real phi63(unit="rad", quantity="Angle") = 0 "Phase of line 63 (cosine convention)";
  parameter Real f64(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 64";
  parameter Real A64(unit="m", quantity="Length") = 0 "Displacement amplitude of line 64 (0: unused)";
  parameter Real phi64(unit="rad", quantity="Angle") = 0 "Phase of line 64 (cosine convention)";
  parameter Real f65(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 65";
  parameter Real A65(unit="m", quantity="Length") = 0 "Displacement amplitude of line 65 (0: unused)";
  parameter Real phi65(unit="rad", quantity="Angle") = 0 "Phase of line 65 (cosine convention)";
  parameter Real f66(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 66";
  parameter Real A66(unit="m", quantity="Length") = 0 "Displacement amplitude of line 66 (0: unused)";
  parameter Real phi66(unit="rad", quantity="Angle") = 0 "Phase of line 66 (cosine convention)";
  parameter Real f67(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 67";
  parameter Real A67(unit="m", quantity="Length") = 0 "Displacement amplitude of line 67 (0: unused)";
  parameter Real phi67(unit="rad", quantity="Angle") = 0 "Phase of line 67 (cosine convention)";
  parameter Real f68(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 68";
  parameter Real A68(unit="m", quantity="Length") = 0 "Displacement amplitude of line 68 (0: unused)";
  parameter Real phi68(unit="rad", quantity="Angle") = 0 "Phase of line 68 (cosine convention)";
  parameter Real f69(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 69";
  parameter Real A69(unit="m", quantity="Length") = 0 "Displacement amplitude of line 69 (0: unused)";
  parameter Real phi69(unit="rad", quantity="Angle") = 0 "Phase of line 69 (cosine convention)";
  parameter Real f70(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 70";
  parameter Real A70(unit="m", quantity="Length") = 0 "Displacement amplitude of line 70 (0: unused)";
  parameter Real phi70(unit="rad", quantity="Angle") = 0 "Phase of line 70 (cosine convention)";
  parameter Real f71(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 71";
  parameter Real A71(unit="m", quantity="Length") = 0 "Displacement amplitude of line 71 (0: unused)";
  parameter Real phi71(unit="rad", quantity="Angle") = 0 "Phase of line 71 (cosine convention)";
  parameter Real f72(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 72";
  parameter Real A72(unit="m", quantity="Length") = 0 "Displacement amplitude of line 72 (0: unused)";
  parameter Real phi72(unit="rad", quantity="Angle") = 0 "Phase of line 72 (cosine convention)";
  parameter Real f73(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 73";
  parameter Real A73(unit="m", quantity="Length") = 0 "Displacement amplitude of line 73 (0: unused)";
  parameter Real phi73(unit="rad", quantity="Angle") = 0 "Phase of line 73 (cosine convention)";
  parameter Real f74(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 74";
  parameter Real A74(unit="m", quantity="Length") = 0 "Displacement amplitude of line 74 (0: unused)";
  parameter Real phi74(unit="rad", quantity="Angle") = 0 "Phase of line 74 (cosine convention)";
  parameter Real f75(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 75";
  parameter Real A75(unit="m", quantity="Length") = 0 "Displacement amplitude of line 75 (0: unused)";
  parameter Real phi75(unit="rad", quantity="Angle") = 0 "Phase of line 75 (cosine convention)";
  parameter Real f76(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 76";
  parameter Real A76(unit="m", quantity="Length") = 0 "Displacement amplitude of line 76 (0: unused)";
  parameter Real phi76(unit="rad", quantity="Angle") = 0 "Phase of line 76 (cosine convention)";
  parameter Real f77(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 77";
  parameter Real A77(unit="m", quantity="Length") = 0 "Displacement amplitude of line 77 (0: unused)";
  parameter Real phi77(unit="rad", quantity="Angle") = 0 "Phase of line 77 (cosine convention)";
  parameter Real f78(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 78";
  parameter Real A78(unit="m", quantity="Length") = 0 "Displacement amplitude of line 78 (0: unused)";
  parameter Real phi78(unit="rad", quantity="Angle") = 0 "Phase of line 78 (cosine convention)";
  parameter Real f79(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 79";
  parameter Real A79(unit="m", quantity="Length") = 0 "Displacement amplitude of line 79 (0: unused)";
  parameter Real phi79(unit="rad", quantity="Angle") = 0 "Phase of line 79 (cosine convention)";
  parameter Real f80(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 80";
  parameter Real A80(unit="m", quantity="Length") = 0 "Displacement amplitude of line 80 (0: unused)";
  parameter Real phi80(unit="rad", quantity="Angle") = 0 "Phase of line 80 (cosine convention)";
  parameter Real f81(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 81";
  parameter Real A81(unit="m", quantity="Length") = 0 "Displacement amplitude of line 81 (0: unused)";
  parameter Real phi81(unit="rad", quantity="Angle") = 0 "Phase of line 81 (cosine convention)";
  parameter Real f82(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 82";
  parameter Real A82(unit="m", quantity="Length") = 0 "Displacement amplitude of line 82 (0: unused)";
  parameter Real phi82(unit="rad", quantity="Angle") = 0 "Phase of line 82 (cosine convention)";
  parameter Real f83(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 83";
  parameter Real A83(unit="m", quantity="Length") = 0 "Displacement amplitude of line 83 (0: unused)";
  parameter Real phi83(unit="rad", quantity="Angle") = 0 "Phase of line 83 (cosine convention)";
  parameter Real f84(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 84";
  parameter Real A84(unit="m", quantity="Length") = 0 "Displacement amplitude of line 84 (0: unused)";
  parameter Real phi84(unit="rad", quantity="Angle") = 0 "Phase of line 84 (cosine convention)";
  parameter Real f85(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 85";
  parameter Real A85(unit="m", quantity="Length") = 0 "Displacement amplitude of line 85 (0: unused)";
  parameter Real phi85(unit="rad", quantity="Angle") = 0 "Phase of line 85 (cosine convention)";
  parameter Real f86(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 86";
  parameter Real A86(unit="m", quantity="Length") = 0 "Displacement amplitude of line 86 (0: unused)";
  parameter Real phi86(unit="rad", quantity="Angle") = 0 "Phase of line 86 (cosine convention)";
  parameter Real f87(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 87";
  parameter Real A87(unit="m", quantity="Length") = 0 "Displacement amplitude of line 87 (0: unused)";
  parameter Real phi87(unit="rad", quantity="Angle") = 0 "Phase of line 87 (cosine convention)";
  parameter Real f88(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 88";
  parameter Real A88(unit="m", quantity="Length") = 0 "Displacement amplitude of line 88 (0: unused)";
  parameter Real phi88(unit="rad", quantity="Angle") = 0 "Phase of line 88 (cosine convention)";
  parameter Real f89(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 89";
  parameter Real A89(unit="m", quantity="Length") = 0 "Displacement amplitude of line 89 (0: unused)";
  parameter Real phi89(unit="rad", quantity="Angle") = 0 "Phase of line 89 (cosine convention)";
  parameter Real f90(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 90";
  parameter Real A90(unit="m", quantity="Length") = 0 "Displacement amplitude of line 90 (0: unused)";
  parameter Real phi90(unit="rad", quantity="Angle") = 0 "Phase of line 90 (cosine convention)";
  parameter Real f91(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 91";
  parameter Real A91(unit="m", quantity="Length") = 0 "Displacement amplitude of line 91 (0: unused)";
  parameter Real phi91(unit="rad", quantity="Angle") = 0 "Phase of line 91 (cosine convention)";
  parameter Real f92(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 92";
  parameter Real A92(unit="m", quantity="Length") = 0 "Displacement amplitude of line 92 (0: unused)";
  parameter Real phi92(unit="rad", quantity="Angle") = 0 "Phase of line 92 (cosine convention)";
  parameter Real f93(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 93";
  parameter Real A93(unit="m", quantity="Length") = 0 "Displacement amplitude of line 93 (0: unused)";
  parameter Real phi93(unit="rad", quantity="Angle") = 0 "Phase of line 93 (cosine convention)";
  parameter Real f94(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 94";
  parameter Real A94(unit="m", quantity="Length") = 0 "Displacement amplitude of line 94 (0: unused)";
  parameter Real phi94(unit="rad", quantity="Angle") = 0 "Phase of line 94 (cosine convention)";
  parameter Real f95(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 95";
  parameter Real A95(unit="m", quantity="Length") = 0 "Displacement amplitude of line 95 (0: unused)";
  parameter Real phi95(unit="rad", quantity="Angle") = 0 "Phase of line 95 (cosine convention)";
  parameter Real f96(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 96";
  parameter Real A96(unit="m", quantity="Length") = 0 "Displacement amplitude of line 96 (0: unused)";
  parameter Real phi96(unit="rad", quantity="Angle") = 0 "Phase of line 96 (cosine convention)";
  parameter Real f97(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 97";
  parameter Real A97(unit="m", quantity="Length") = 0 "Displacement amplitude of line 97 (0: unused)";
  parameter Real phi97(unit="rad", quantity="Angle") = 0 "Phase of line 97 (cosine convention)";
  parameter Real f98(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 98";
  parameter Real A98(unit="m", quantity="Length") = 0 "Displacement amplitude of line 98 (0: unused)";
  parameter Real phi98(unit="rad", quantity="Angle") = 0 "Phase of line 98 (cosine convention)";
  parameter Real f99(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 99";
  parameter Real A99(unit="m", quantity="Length") = 0 "Displacement amplitude of line 99 (0: unused)";
  parameter Real phi99(unit="rad", quantity="Angle") = 0 "Phase of line 99 (cosine convention)";
  parameter Real f100(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 100";
  parameter Real A100(unit="m", quantity="Length") = 0 "Displacement amplitude of line 100 (0: unused)";
  parameter Real phi100(unit="rad", quantity="Angle") = 0 "Phase of line 100 (cosine convention)";
  parameter Real f101(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 101";
  parameter Real A101(unit="m", quantity="Length") = 0 "Displacement amplitude of line 101 (0: unused)";
  parameter Real phi101(unit="rad", quantity="Angle") = 0 "Phase of line 101 (cosine convention)";
  parameter Real f102(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 102";
  parameter Real A102(unit="m", quantity="Length") = 0 "Displacement amplitude of line 102 (0: unused)";
  parameter Real phi102(unit="rad", quantity="Angle") = 0 "Phase of line 102 (cosine convention)";
  parameter Real f103(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 103";
  parameter Real A103(unit="m", quantity="Length") = 0 "Displacement amplitude of line 103 (0: unused)";
  parameter Real phi103(unit="rad", quantity="Angle") = 0 "Phase of line 103 (cosine convention)";
  parameter Real f104(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 104";
  parameter Real A104(unit="m", quantity="Length") = 0 "Displacement amplitude of line 104 (0: unused)";
  parameter Real phi104(unit="rad", quantity="Angle") = 0 "Phase of line 104 (cosine convention)";
  parameter Real f105(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 105";
  parameter Real A105(unit="m", quantity="Length") = 0 "Displacement amplitude of line 105 (0: unused)";
  parameter Real phi105(unit="rad", quantity="Angle") = 0 "Phase of line 105 (cosine convention)";
  parameter Real f106(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 106";
  parameter Real A106(unit="m", quantity="Length") = 0 "Displacement amplitude of line 106 (0: unused)";
  parameter Real phi106(unit="rad", quantity="Angle") = 0 "Phase of line 106 (cosine convention)";
  parameter Real f107(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 107";
  parameter Real A107(unit="m", quantity="Length") = 0 "Displacement amplitude of line 107 (0: unused)";
  parameter Real phi107(unit="rad", quantity="Angle") = 0 "Phase of line 107 (cosine convention)";
  parameter Real f108(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 108";
  parameter Real A108(unit="m", quantity="Length") = 0 "Displacement amplitude of line 108 (0: unused)";
  parameter Real phi108(unit="rad", quantity="Angle") = 0 "Phase of line 108 (cosine convention)";
  parameter Real f109(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 109";
  parameter Real A109(unit="m", quantity="Length") = 0 "Displacement amplitude of line 109 (0: unused)";
  parameter Real phi109(unit="rad", quantity="Angle") = 0 "Phase of line 109 (cosine convention)";
  parameter Real f110(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 110";
  parameter Real A110(unit="m", quantity="Length") = 0 "Displacement amplitude of line 110 (0: unused)";
  parameter Real phi110(unit="rad", quantity="Angle") = 0 "Phase of line 110 (cosine convention)";
  parameter Real f111(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 111";
  parameter Real A111(unit="m", quantity="Length") = 0 "Displacement amplitude of line 111 (0: unused)";
  parameter Real phi111(unit="rad", quantity="Angle") = 0 "Phase of line 111 (cosine convention)";
  parameter Real f112(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 112";
  parameter Real A112(unit="m", quantity="Length") = 0 "Displacement amplitude of line 112 (0: unused)";
  parameter Real phi112(unit="rad", quantity="Angle") = 0 "Phase of line 112 (cosine convention)";
  parameter Real f113(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 113";
  parameter Real A113(unit="m", quantity="Length") = 0 "Displacement amplitude of line 113 (0: unused)";
  parameter Real phi113(unit="rad", quantity="Angle") = 0 "Phase of line 113 (cosine convention)";
  parameter Real f114(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 114";
  parameter Real A114(unit="m", quantity="Length") = 0 "Displacement amplitude of line 114 (0: unused)";
  parameter Real phi114(unit="rad", quantity="Angle") = 0 "Phase of line 114 (cosine convention)";
  parameter Real f115(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 115";
  parameter Real A115(unit="m", quantity="Length") = 0 "Displacement amplitude of line 115 (0: unused)";
  parameter Real phi115(unit="rad", quantity="Angle") = 0 "Phase of line 115 (cosine convention)";
  parameter Real f116(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 116";
  parameter Real A116(unit="m", quantity="Length") = 0 "Displacement amplitude of line 116 (0: unused)";
  parameter Real phi116(unit="rad", quantity="Angle") = 0 "Phase of line 116 (cosine convention)";
  parameter Real f117(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 117";
  parameter Real A117(unit="m", quantity="Length") = 0 "Displacement amplitude of line 117 (0: unused)";
  parameter Real phi117(unit="rad", quantity="Angle") = 0 "Phase of line 117 (cosine convention)";
  parameter Real f118(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 118";
  parameter Real A118(unit="m", quantity="Length") = 0 "Displacement amplitude of line 118 (0: unused)";
  parameter Real phi118(unit="rad", quantity="Angle") = 0 "Phase of line 118 (cosine convention)";
  parameter Real f119(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 119";
  parameter Real A119(unit="m", quantity="Length") = 0 "Displacement amplitude of line 119 (0: unused)";
  parameter Real phi119(unit="rad", quantity="Angle") = 0 "Phase of line 119 (cosine convention)";
  parameter Real f120(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 120";
  parameter Real A120(unit="m", quantity="Length") = 0 "Displacement amplitude of line 120 (0: unused)";
  parameter Real phi120(unit="rad", quantity="Angle") = 0 "Phase of line 120 (cosine convention)";
  parameter Real f121(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 121";
  parameter Real A121(unit="m", quantity="Length") = 0 "Displacement amplitude of line 121 (0: unused)";
  parameter Real phi121(unit="rad", quantity="Angle") = 0 "Phase of line 121 (cosine convention)";
  parameter Real f122(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 122";
  parameter Real A122(unit="m", quantity="Length") = 0 "Displacement amplitude of line 122 (0: unused)";
  parameter Real phi122(unit="rad", quantity="Angle") = 0 "Phase of line 122 (cosine convention)";
  parameter Real f123(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 123";
  parameter Real A123(unit="m", quantity="Length") = 0 "Displacement amplitude of line 123 (0: unused)";
  parameter Real phi123(unit="rad", quantity="Angle") = 0 "Phase of line 123 (cosine convention)";
  parameter Real f124(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 124";
  parameter Real A124(unit="m", quantity="Length") = 0 "Displacement amplitude of line 124 (0: unused)";
  parameter Real phi124(unit="rad", quantity="Angle") = 0 "Phase of line 124 (cosine convention)";
  parameter Real f125(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 125";
  parameter Real A125(unit="m", quantity="Length") = 0 "Displacement amplitude of line 125 (0: unused)";
  parameter Real phi125(unit="rad", quantity="Angle") = 0 "Phase of line 125 (cosine convention)";
  parameter Real f126(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 126";
  parameter Real A126(unit="m", quantity="Length") = 0 "Displacement amplitude of line 126 (0: unused)";
  parameter Real phi126(unit="rad", quantity="Angle") = 0 "Phase of line 126 (cosine convention)";
  parameter Real f127(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 127";
  parameter Real A127(unit="m", quantity="Length") = 0 "Displacement amplitude of line 127 (0: unused)";
  parameter Real phi127(unit="rad", quantity="Angle") = 0 "Phase of line 127 (cosine convention)";
  parameter Real f128(unit="Hz", quantity="Frequency", min=0) = 0 "Frequency of line 128";
  parameter Real A128(unit="m", quantity="Length") = 0 "Displacement amplitude of line 128 (0: unused)";
  parameter Real phi128(unit="rad", quantity="Angle") = 0 "Phase of line 128 (cosine convention)";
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
  Real th33(unit="rad") "Phase angle of line 33";
  Real c33(unit="1") "cos(th33)";
  Real th34(unit="rad") "Phase angle of line 34";
  Real c34(unit="1") "cos(th34)";
  Real th35(unit="rad") "Phase angle of line 35";
  Real c35(unit="1") "cos(th35)";
  Real th36(unit="rad") "Phase angle of line 36";
  Real c36(unit="1") "cos(th36)";
  Real th37(unit="rad") "Phase angle of line 37";
  Real c37(unit="1") "cos(th37)";
  Real th38(unit="rad") "Phase angle of line 38";
  Real c38(unit="1") "cos(th38)";
  Real th39(unit="rad") "Phase angle of line 39";
  Real c39(unit="1") "cos(th39)";
  Real th40(unit="rad") "Phase angle of line 40";
  Real c40(unit="1") "cos(th40)";
  Real th41(unit="rad") "Phase angle of line 41";
  Real c41(unit="1") "cos(th41)";
  Real th42(unit="rad") "Phase angle of line 42";
  Real c42(unit="1") "cos(th42)";
  Real th43(unit="rad") "Phase angle of line 43";
  Real c43(unit="1") "cos(th43)";
  Real th44(unit="rad") "Phase angle of line 44";
  Real c44(unit="1") "cos(th44)";
  Real th45(unit="rad") "Phase angle of line 45";
  Real c45(unit="1") "cos(th45)";
  Real th46(unit="rad") "Phase angle of line 46";
  Real c46(unit="1") "cos(th46)";
  Real th47(unit="rad") "Phase angle of line 47";
  Real c47(unit="1") "cos(th47)";
  Real th48(unit="rad") "Phase angle of line 48";
  Real c48(unit="1") "cos(th48)";
  Real th49(unit="rad") "Phase angle of line 49";
  Real c49(unit="1") "cos(th49)";
  Real th50(unit="rad") "Phase angle of line 50";
  Real c50(unit="1") "cos(th50)";
  Real th51(unit="rad") "Phase angle of line 51";
  Real c51(unit="1") "cos(th51)";
  Real th52(unit="rad") "Phase angle of line 52";
  Real c52(unit="1") "cos(th52)";
  Real th53(unit="rad") "Phase angle of line 53";
  Real c53(unit="1") "cos(th53)";
  Real th54(unit="rad") "Phase angle of line 54";
  Real c54(unit="1") "cos(th54)";
  Real th55(unit="rad") "Phase angle of line 55";
  Real c55(unit="1") "cos(th55)";
  Real th56(unit="rad") "Phase angle of line 56";
  Real c56(unit="1") "cos(th56)";
  Real th57(unit="rad") "Phase angle of line 57";
  Real c57(unit="1") "cos(th57)";
  Real th58(unit="rad") "Phase angle of line 58";
  Real c58(unit="1") "cos(th58)";
  Real th59(unit="rad") "Phase angle of line 59";
  Real c59(unit="1") "cos(th59)";
  Real th60(unit="rad") "Phase angle of line 60";
  Real c60(unit="1") "cos(th60)";
  Real th61(unit="rad") "Phase angle of line 61";
  Real c61(unit="1") "cos(th61)";
  Real th62(unit="rad") "Phase angle of line 62";
  Real c62(unit="1") "cos(th62)";
  Real th63(unit="rad") "Phase angle of line 63";
  Real c63(unit="1") "cos(th63)";
  Real th64(unit="rad") "Phase angle of line 64";
  Real c64(unit="1") "cos(th64)";
  Real th65(unit="rad") "Phase angle of line 65";
  Real c65(unit="1") "cos(th65)";
  Real th66(unit="rad") "Phase angle of line 66";
  Real c66(unit="1") "cos(th66)";
  Real th67(unit="rad") "Phase angle of line 67";
  Real c67(unit="1") "cos(th67)";
  Real th68(unit="rad") "Phase angle of line 68";
  Real c68(unit="1") "cos(th68)";
  Real th69(unit="rad") "Phase angle of line 69";
  Real c69(unit="1") "cos(th69)";
  Real th70(unit="rad") "Phase angle of line 70";
  Real c70(unit="1") "cos(th70)";
  Real th71(unit="rad") "Phase angle of line 71";
  Real c71(unit="1") "cos(th71)";
  Real th72(unit="rad") "Phase angle of line 72";
  Real c72(unit="1") "cos(th72)";
  Real th73(unit="rad") "Phase angle of line 73";
  Real c73(unit="1") "cos(th73)";
  Real th74(unit="rad") "Phase angle of line 74";
  Real c74(unit="1") "cos(th74)";
  Real th75(unit="rad") "Phase angle of line 75";
  Real c75(unit="1") "cos(th75)";
  Real th76(unit="rad") "Phase angle of line 76";
  Real c76(unit="1") "cos(th76)";
  Real th77(unit="rad") "Phase angle of line 77";
  Real c77(unit="1") "cos(th77)";
  Real th78(unit="rad") "Phase angle of line 78";
  Real c78(unit="1") "cos(th78)";
  Real th79(unit="rad") "Phase angle of line 79";
  Real c79(unit="1") "cos(th79)";
  Real th80(unit="rad") "Phase angle of line 80";
  Real c80(unit="1") "cos(th80)";
  Real th81(unit="rad") "Phase angle of line 81";
  Real c81(unit="1") "cos(th81)";
  Real th82(unit="rad") "Phase angle of line 82";
  Real c82(unit="1") "cos(th82)";
  Real th83(unit="rad") "Phase angle of line 83";
  Real c83(unit="1") "cos(th83)";
  Real th84(unit="rad") "Phase angle of line 84";
  Real c84(unit="1") "cos(th84)";
  Real th85(unit="rad") "Phase angle of line 85";
  Real c85(unit="1") "cos(th85)";
  Real th86(unit="rad") "Phase angle of line 86";
  Real c86(unit="1") "cos(th86)";
  Real th87(unit="rad") "Phase angle of line 87";
  Real c87(unit="1") "cos(th87)";
  Real th88(unit="rad") "Phase angle of line 88";
  Real c88(unit="1") "cos(th88)";
  Real th89(unit="rad") "Phase angle of line 89";
  Real c89(unit="1") "cos(th89)";
  Real th90(unit="rad") "Phase angle of line 90";
  Real c90(unit="1") "cos(th90)";
  Real th91(unit="rad") "Phase angle of line 91";
  Real c91(unit="1") "cos(th91)";
  Real th92(unit="rad") "Phase angle of line 92";
  Real c92(unit="1") "cos(th92)";
  Real th93(unit="rad") "Phase angle of line 93";
  Real c93(unit="1") "cos(th93)";
  Real th94(unit="rad") "Phase angle of line 94";
  Real c94(unit="1") "cos(th94)";
  Real th95(unit="rad") "Phase angle of line 95";
  Real c95(unit="1") "cos(th95)";
  Real th96(unit="rad") "Phase angle of line 96";
  Real c96(unit="1") "cos(th96)";
  Real th97(unit="rad") "Phase angle of line 97";
  Real c97(unit="1") "cos(th97)";
  Real th98(unit="rad") "Phase angle of line 98";
  Real c98(unit="1") "cos(th98)";
  Real th99(unit="rad") "Phase angle of line 99";
  Real c99(unit="1") "cos(th99)";
  Real th100(unit="rad") "Phase angle of line 100";
  Real c100(unit="1") "cos(th100)";
  Real th101(unit="rad") "Phase angle of line 101";
  Real c101(unit="1") "cos(th101)";
  Real th102(unit="rad") "Phase angle of line 102";
  Real c102(unit="1") "cos(th102)";
  Real th103(unit="rad") "Phase angle of line 103";
  Real c103(unit="1") "cos(th103)";
  Real th104(unit="rad") "Phase angle of line 104";
  Real c104(unit="1") "cos(th104)";
  Real th105(unit="rad") "Phase angle of line 105";
  Real c105(unit="1") "cos(th105)";
  Real th106(unit="rad") "Phase angle of line 106";
  Real c106(unit="1") "cos(th106)";
  Real th107(unit="rad") "Phase angle of line 107";
  Real c107(unit="1") "cos(th107)";
  Real th108(unit="rad") "Phase angle of line 108";
  Real c108(unit="1") "cos(th108)";
  Real th109(unit="rad") "Phase angle of line 109";
  Real c109(unit="1") "cos(th109)";
  Real th110(unit="rad") "Phase angle of line 110";
  Real c110(unit="1") "cos(th110)";
  Real th111(unit="rad") "Phase angle of line 111";
  Real c111(unit="1") "cos(th111)";
  Real th112(unit="rad") "Phase angle of line 112";
  Real c112(unit="1") "cos(th112)";
  Real th113(unit="rad") "Phase angle of line 113";
  Real c113(unit="1") "cos(th113)";
  Real th114(unit="rad") "Phase angle of line 114";
  Real c114(unit="1") "cos(th114)";
  Real th115(unit="rad") "Phase angle of line 115";
  Real c115(unit="1") "cos(th115)";
  Real th116(unit="rad") "Phase angle of line 116";
  Real c116(unit="1") "cos(th116)";
  Real th117(unit="rad") "Phase angle of line 117";
  Real c117(unit="1") "cos(th117)";
  Real th118(unit="rad") "Phase angle of line 118";
  Real c118(unit="1") "cos(th118)";
  Real th119(unit="rad") "Phase angle of line 119";
  Real c119(unit="1") "cos(th119)";
  Real th120(unit="rad") "Phase angle of line 120";
  Real c120(unit="1") "cos(th120)";
  Real th121(unit="rad") "Phase angle of line 121";
  Real c121(unit="1") "cos(th121)";
  Real th122(unit="rad") "Phase angle of line 122";
  Real c122(unit="1") "cos(th122)";
  Real th123(unit="rad") "Phase angle of line 123";
  Real c123(unit="1") "cos(th123)";
  Real th124(unit="rad") "Phase angle of line 124";
  Real c124(unit="1") "cos(th124)";
  Real th125(unit="rad") "Phase angle of line 125";
  Real c125(unit="1") "cos(th125)";
  Real th126(unit="rad") "Phase angle of line 126";
  Real c126(unit="1") "cos(th126)";
  Real th127(unit="rad") "Phase angle of line 127";
  Real c127(unit="1") "cos(th127)";
  Real th128(unit="rad") "Phase angle of line 128";
  Real c128(unit="1") "cos(th128)";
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
  Real sn33(unit="1") "sin(th33)";
  Real sn34(unit="1") "sin(th34)";
  Real sn35(unit="1") "sin(th35)";
  Real sn36(unit="1") "sin(th36)";
  Real sn37(unit="1") "sin(th37)";
  Real sn38(unit="1") "sin(th38)";
  Real sn39(unit="1") "sin(th39)";
  Real sn40(unit="1") "sin(th40)";
  Real sn41(unit="1") "sin(th41)";
  Real sn42(unit="1") "sin(th42)";
  Real sn43(unit="1") "sin(th43)";
  Real sn44(unit="1") "sin(th44)";
  Real sn45(unit="1") "sin(th45)";
  Real sn46(unit="1") "sin(th46)";
  Real sn47(unit="1") "sin(th47)";
  Real sn48(unit="1") "sin(th48)";
  Real sn49(unit="1") "sin(th49)";
  Real sn50(unit="1") "sin(th50)";
  Real sn51(unit="1") "sin(th51)";
  Real sn52(unit="1") "sin(th52)";
  Real sn53(unit="1") "sin(th53)";
  Real sn54(unit="1") "sin(th54)";
  Real sn55(unit="1") "sin(th55)";
  Real sn56(unit="1") "sin(th56)";
  Real sn57(unit="1") "sin(th57)";
  Real sn58(unit="1") "sin(th58)";
  Real sn59(unit="1") "sin(th59)";
  Real sn60(unit="1") "sin(th60)";
  Real sn61(unit="1") "sin(th61)";
  Real sn62(unit="1") "sin(th62)";
  Real sn63(unit="1") "sin(th63)";
  Real sn64(unit="1") "sin(th64)";
  Real sn65(unit="1") "sin(th65)";
  Real sn66(unit="1") "sin(th66)";
  Real sn67(unit="1") "sin(th67)";
  Real sn68(unit="1") "sin(th68)";
  Real sn69(unit="1") "sin(th69)";
  Real sn70(unit="1") "sin(th70)";
  Real sn71(unit="1") "sin(th71)";
  Real sn72(unit="1") "sin(th72)";
  Real sn73(unit="1") "sin(th73)";
  Real sn74(unit="1") "sin(th74)";
  Real sn75(unit="1") "sin(th75)";
  Real sn76(unit="1") "sin(th76)";
  Real sn77(unit="1") "sin(th77)";
  Real sn78(unit="1") "sin(th78)";
  Real sn79(unit="1") "sin(th79)";
  Real sn80(unit="1") "sin(th80)";
  Real sn81(unit="1") "sin(th81)";
  Real sn82(unit="1") "sin(th82)";
  Real sn83(unit="1") "sin(th83)";
  Real sn84(unit="1") "sin(th84)";
  Real sn85(unit="1") "sin(th85)";
  Real sn86(unit="1") "sin(th86)";
  Real sn87(unit="1") "sin(th87)";
  Real sn88(unit="1") "sin(th88)";
  Real sn89(unit="1") "sin(th89)";
  Real sn90(unit="1") "sin(th90)";
  Real sn91(unit="1") "sin(th91)";
  Real sn92(unit="1") "sin(th92)";
  Real sn93(unit="1") "sin(th93)";
  Real sn94(unit="1") "sin(th94)";
  Real sn95(unit="1") "sin(th95)";
  Real sn96(unit="1") "sin(th96)";
  Real sn97(unit="1") "sin(th97)";
  Real sn98(unit="1") "sin(th98)";
  Real sn99(unit="1") "sin(th99)";
  Real sn100(unit="1") "sin(th100)";
  Real sn101(unit="1") "sin(th101)";
  Real sn102(unit="1") "sin(th102)";
  Real sn103(unit="1") "sin(th103)";
  Real sn104(unit="1") "sin(th104)";
  Real sn105(unit="1") "sin(th105)";
  Real sn106(unit="1") "sin(th106)";
  Real sn107(unit="1") "sin(th107)";
  Real sn108(unit="1") "sin(th108)";
  Real sn109(unit="1") "sin(th109)";
  Real sn110(unit="1") "sin(th110)";
  Real sn111(unit="1") "sin(th111)";
  Real sn112(unit="1") "sin(th112)";
  Real sn113(unit="1") "sin(th113)";
  Real sn114(unit="1") "sin(th114)";
  Real sn115(unit="1") "sin(th115)";
  Real sn116(unit="1") "sin(th116)";
  Real sn117(unit="1") "sin(th117)";
  Real sn118(unit="1") "sin(th118)";
  Real sn119(unit="1") "sin(th119)";
  Real sn120(unit="1") "sin(th120)";
  Real sn121(unit="1") "sin(th121)";
  Real sn122(unit="1") "sin(th122)";
  Real sn123(unit="1") "sin(th123)";
  Real sn124(unit="1") "sin(th124)";
  Real sn125(unit="1") "sin(th125)";
  Real sn126(unit="1") "sin(th126)";
  Real sn127(unit="1") "sin(th127)";
  Real sn128(unit="1") "sin(th128)";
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
  th33 = 2*pi*f33*tau + phi33;
  c33 = cos(th33);
  sn33 = sin(th33);
  th34 = 2*pi*f34*tau + phi34;
  c34 = cos(th34);
  sn34 = sin(th34);
  th35 = 2*pi*f35*tau + phi35;
  c35 = cos(th35);
  sn35 = sin(th35);
  th36 = 2*pi*f36*tau + phi36;
  c36 = cos(th36);
  sn36 = sin(th36);
  th37 = 2*pi*f37*tau + phi37;
  c37 = cos(th37);
  sn37 = sin(th37);
  th38 = 2*pi*f38*tau + phi38;
  c38 = cos(th38);
  sn38 = sin(th38);
  th39 = 2*pi*f39*tau + phi39;
  c39 = cos(th39);
  sn39 = sin(th39);
  th40 = 2*pi*f40*tau + phi40;
  c40 = cos(th40);
  sn40 = sin(th40);
  th41 = 2*pi*f41*tau + phi41;
  c41 = cos(th41);
  sn41 = sin(th41);
  th42 = 2*pi*f42*tau + phi42;
  c42 = cos(th42);
  sn42 = sin(th42);
  th43 = 2*pi*f43*tau + phi43;
  c43 = cos(th43);
  sn43 = sin(th43);
  th44 = 2*pi*f44*tau + phi44;
  c44 = cos(th44);
  sn44 = sin(th44);
  th45 = 2*pi*f45*tau + phi45;
  c45 = cos(th45);
  sn45 = sin(th45);
  th46 = 2*pi*f46*tau + phi46;
  c46 = cos(th46);
  sn46 = sin(th46);
  th47 = 2*pi*f47*tau + phi47;
  c47 = cos(th47);
  sn47 = sin(th47);
  th48 = 2*pi*f48*tau + phi48;
  c48 = cos(th48);
  sn48 = sin(th48);
  th49 = 2*pi*f49*tau + phi49;
  c49 = cos(th49);
  sn49 = sin(th49);
  th50 = 2*pi*f50*tau + phi50;
  c50 = cos(th50);
  sn50 = sin(th50);
  th51 = 2*pi*f51*tau + phi51;
  c51 = cos(th51);
  sn51 = sin(th51);
  th52 = 2*pi*f52*tau + phi52;
  c52 = cos(th52);
  sn52 = sin(th52);
  th53 = 2*pi*f53*tau + phi53;
  c53 = cos(th53);
  sn53 = sin(th53);
  th54 = 2*pi*f54*tau + phi54;
  c54 = cos(th54);
  sn54 = sin(th54);
  th55 = 2*pi*f55*tau + phi55;
  c55 = cos(th55);
  sn55 = sin(th55);
  th56 = 2*pi*f56*tau + phi56;
  c56 = cos(th56);
  sn56 = sin(th56);
  th57 = 2*pi*f57*tau + phi57;
  c57 = cos(th57);
  sn57 = sin(th57);
  th58 = 2*pi*f58*tau + phi58;
  c58 = cos(th58);
  sn58 = sin(th58);
  th59 = 2*pi*f59*tau + phi59;
  c59 = cos(th59);
  sn59 = sin(th59);
  th60 = 2*pi*f60*tau + phi60;
  c60 = cos(th60);
  sn60 = sin(th60);
  th61 = 2*pi*f61*tau + phi61;
  c61 = cos(th61);
  sn61 = sin(th61);
  th62 = 2*pi*f62*tau + phi62;
  c62 = cos(th62);
  sn62 = sin(th62);
  th63 = 2*pi*f63*tau + phi63;
  c63 = cos(th63);
  sn63 = sin(th63);
  th64 = 2*pi*f64*tau + phi64;
  c64 = cos(th64);
  sn64 = sin(th64);
  th65 = 2*pi*f65*tau + phi65;
  c65 = cos(th65);
  sn65 = sin(th65);
  th66 = 2*pi*f66*tau + phi66;
  c66 = cos(th66);
  sn66 = sin(th66);
  th67 = 2*pi*f67*tau + phi67;
  c67 = cos(th67);
  sn67 = sin(th67);
  th68 = 2*pi*f68*tau + phi68;
  c68 = cos(th68);
  sn68 = sin(th68);
  th69 = 2*pi*f69*tau + phi69;
  c69 = cos(th69);
  sn69 = sin(th69);
  th70 = 2*pi*f70*tau + phi70;
  c70 = cos(th70);
  sn70 = sin(th70);
  th71 = 2*pi*f71*tau + phi71;
  c71 = cos(th71);
  sn71 = sin(th71);
  th72 = 2*pi*f72*tau + phi72;
  c72 = cos(th72);
  sn72 = sin(th72);
  th73 = 2*pi*f73*tau + phi73;
  c73 = cos(th73);
  sn73 = sin(th73);
  th74 = 2*pi*f74*tau + phi74;
  c74 = cos(th74);
  sn74 = sin(th74);
  th75 = 2*pi*f75*tau + phi75;
  c75 = cos(th75);
  sn75 = sin(th75);
  th76 = 2*pi*f76*tau + phi76;
  c76 = cos(th76);
  sn76 = sin(th76);
  th77 = 2*pi*f77*tau + phi77;
  c77 = cos(th77);
  sn77 = sin(th77);
  th78 = 2*pi*f78*tau + phi78;
  c78 = cos(th78);
  sn78 = sin(th78);
  th79 = 2*pi*f79*tau + phi79;
  c79 = cos(th79);
  sn79 = sin(th79);
  th80 = 2*pi*f80*tau + phi80;
  c80 = cos(th80);
  sn80 = sin(th80);
  th81 = 2*pi*f81*tau + phi81;
  c81 = cos(th81);
  sn81 = sin(th81);
  th82 = 2*pi*f82*tau + phi82;
  c82 = cos(th82);
  sn82 = sin(th82);
  th83 = 2*pi*f83*tau + phi83;
  c83 = cos(th83);
  sn83 = sin(th83);
  th84 = 2*pi*f84*tau + phi84;
  c84 = cos(th84);
  sn84 = sin(th84);
  th85 = 2*pi*f85*tau + phi85;
  c85 = cos(th85);
  sn85 = sin(th85);
  th86 = 2*pi*f86*tau + phi86;
  c86 = cos(th86);
  sn86 = sin(th86);
  th87 = 2*pi*f87*tau + phi87;
  c87 = cos(th87);
  sn87 = sin(th87);
  th88 = 2*pi*f88*tau + phi88;
  c88 = cos(th88);
  sn88 = sin(th88);
  th89 = 2*pi*f89*tau + phi89;
  c89 = cos(th89);
  sn89 = sin(th89);
  th90 = 2*pi*f90*tau + phi90;
  c90 = cos(th90);
  sn90 = sin(th90);
  th91 = 2*pi*f91*tau + phi91;
  c91 = cos(th91);
  sn91 = sin(th91);
  th92 = 2*pi*f92*tau + phi92;
  c92 = cos(th92);
  sn92 = sin(th92);
  th93 = 2*pi*f93*tau + phi93;
  c93 = cos(th93);
  sn93 = sin(th93);
  th94 = 2*pi*f94*tau + phi94;
  c94 = cos(th94);
  sn94 = sin(th94);
  th95 = 2*pi*f95*tau + phi95;
  c95 = cos(th95);
  sn95 = sin(th95);
  th96 = 2*pi*f96*tau + phi96;
  c96 = cos(th96);
  sn96 = sin(th96);
  th97 = 2*pi*f97*tau + phi97;
  c97 = cos(th97);
  sn97 = sin(th97);
  th98 = 2*pi*f98*tau + phi98;
  c98 = cos(th98);
  sn98 = sin(th98);
  th99 = 2*pi*f99*tau + phi99;
  c99 = cos(th99);
  sn99 = sin(th99);
  th100 = 2*pi*f100*tau + phi100;
  c100 = cos(th100);
  sn100 = sin(th100);
  th101 = 2*pi*f101*tau + phi101;
  c101 = cos(th101);
  sn101 = sin(th101);
  th102 = 2*pi*f102*tau + phi102;
  c102 = cos(th102);
  sn102 = sin(th102);
  th103 = 2*pi*f103*tau + phi103;
  c103 = cos(th103);
  sn103 = sin(th103);
  th104 = 2*pi*f104*tau + phi104;
  c104 = cos(th104);
  sn104 = sin(th104);
  th105 = 2*pi*f105*tau + phi105;
  c105 = cos(th105);
  sn105 = sin(th105);
  th106 = 2*pi*f106*tau + phi106;
  c106 = cos(th106);
  sn106 = sin(th106);
  th107 = 2*pi*f107*tau + phi107;
  c107 = cos(th107);
  sn107 = sin(th107);
  th108 = 2*pi*f108*tau + phi108;
  c108 = cos(th108);
  sn108 = sin(th108);
  th109 = 2*pi*f109*tau + phi109;
  c109 = cos(th109);
  sn109 = sin(th109);
  th110 = 2*pi*f110*tau + phi110;
  c110 = cos(th110);
  sn110 = sin(th110);
  th111 = 2*pi*f111*tau + phi111;
  c111 = cos(th111);
  sn111 = sin(th111);
  th112 = 2*pi*f112*tau + phi112;
  c112 = cos(th112);
  sn112 = sin(th112);
  th113 = 2*pi*f113*tau + phi113;
  c113 = cos(th113);
  sn113 = sin(th113);
  th114 = 2*pi*f114*tau + phi114;
  c114 = cos(th114);
  sn114 = sin(th114);
  th115 = 2*pi*f115*tau + phi115;
  c115 = cos(th115);
  sn115 = sin(th115);
  th116 = 2*pi*f116*tau + phi116;
  c116 = cos(th116);
  sn116 = sin(th116);
  th117 = 2*pi*f117*tau + phi117;
  c117 = cos(th117);
  sn117 = sin(th117);
  th118 = 2*pi*f118*tau + phi118;
  c118 = cos(th118);
  sn118 = sin(th118);
  th119 = 2*pi*f119*tau + phi119;
  c119 = cos(th119);
  sn119 = sin(th119);
  th120 = 2*pi*f120*tau + phi120;
  c120 = cos(th120);
  sn120 = sin(th120);
  th121 = 2*pi*f121*tau + phi121;
  c121 = cos(th121);
  sn121 = sin(th121);
  th122 = 2*pi*f122*tau + phi122;
  c122 = cos(th122);
  sn122 = sin(th122);
  th123 = 2*pi*f123*tau + phi123;
  c123 = cos(th123);
  sn123 = sin(th123);
  th124 = 2*pi*f124*tau + phi124;
  c124 = cos(th124);
  sn124 = sin(th124);
  th125 = 2*pi*f125*tau + phi125;
  c125 = cos(th125);
  sn125 = sin(th125);
  th126 = 2*pi*f126*tau + phi126;
  c126 = cos(th126);
  sn126 = sin(th126);
  th127 = 2*pi*f127*tau + phi127;
  c127 = cos(th127);
  sn127 = sin(th127);
  th128 = 2*pi*f128*tau + phi128;
  c128 = cos(th128);
  sn128 = sin(th128);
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
    + A32*c32
    + A33*c33
    + A34*c34
    + A35*c35
    + A36*c36
    + A37*c37
    + A38*c38
    + A39*c39
    + A40*c40
    + A41*c41
    + A42*c42
    + A43*c43
    + A44*c44
    + A45*c45
    + A46*c46
    + A47*c47
    + A48*c48
    + A49*c49
    + A50*c50
    + A51*c51
    + A52*c52
    + A53*c53
    + A54*c54
    + A55*c55
    + A56*c56
    + A57*c57
    + A58*c58
    + A59*c59
    + A60*c60
    + A61*c61
    + A62*c62
    + A63*c63
    + A64*c64
    + A65*c65
    + A66*c66
    + A67*c67
    + A68*c68
    + A69*c69
    + A70*c70
    + A71*c71
    + A72*c72
    + A73*c73
    + A74*c74
    + A75*c75
    + A76*c76
    + A77*c77
    + A78*c78
    + A79*c79
    + A80*c80
    + A81*c81
    + A82*c82
    + A83*c83
    + A84*c84
    + A85*c85
    + A86*c86
    + A87*c87
    + A88*c88
    + A89*c89
    + A90*c90
    + A91*c91
    + A92*c92
    + A93*c93
    + A94*c94
    + A95*c95
    + A96*c96
    + A97*c97
    + A98*c98
    + A99*c99
    + A100*c100
    + A101*c101
    + A102*c102
    + A103*c103
    + A104*c104
    + A105*c105
    + A106*c106
    + A107*c107
    + A108*c108
    + A109*c109
    + A110*c110
    + A111*c111
    + A112*c112
    + A113*c113
    + A114*c114
    + A115*c115
    + A116*c116
    + A117*c117
    + A118*c118
    + A119*c119
    + A120*c120
    + A121*c121
    + A122*c122
    + A123*c123
    + A124*c124
    + A125*c125
    + A126*c126
    + A127*c127
    + A128*c128;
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
    + A32*(2*pi*f32)*sn32
    + A33*(2*pi*f33)*sn33
    + A34*(2*pi*f34)*sn34
    + A35*(2*pi*f35)*sn35
    + A36*(2*pi*f36)*sn36
    + A37*(2*pi*f37)*sn37
    + A38*(2*pi*f38)*sn38
    + A39*(2*pi*f39)*sn39
    + A40*(2*pi*f40)*sn40
    + A41*(2*pi*f41)*sn41
    + A42*(2*pi*f42)*sn42
    + A43*(2*pi*f43)*sn43
    + A44*(2*pi*f44)*sn44
    + A45*(2*pi*f45)*sn45
    + A46*(2*pi*f46)*sn46
    + A47*(2*pi*f47)*sn47
    + A48*(2*pi*f48)*sn48
    + A49*(2*pi*f49)*sn49
    + A50*(2*pi*f50)*sn50
    + A51*(2*pi*f51)*sn51
    + A52*(2*pi*f52)*sn52
    + A53*(2*pi*f53)*sn53
    + A54*(2*pi*f54)*sn54
    + A55*(2*pi*f55)*sn55
    + A56*(2*pi*f56)*sn56
    + A57*(2*pi*f57)*sn57
    + A58*(2*pi*f58)*sn58
    + A59*(2*pi*f59)*sn59
    + A60*(2*pi*f60)*sn60
    + A61*(2*pi*f61)*sn61
    + A62*(2*pi*f62)*sn62
    + A63*(2*pi*f63)*sn63
    + A64*(2*pi*f64)*sn64
    + A65*(2*pi*f65)*sn65
    + A66*(2*pi*f66)*sn66
    + A67*(2*pi*f67)*sn67
    + A68*(2*pi*f68)*sn68
    + A69*(2*pi*f69)*sn69
    + A70*(2*pi*f70)*sn70
    + A71*(2*pi*f71)*sn71
    + A72*(2*pi*f72)*sn72
    + A73*(2*pi*f73)*sn73
    + A74*(2*pi*f74)*sn74
    + A75*(2*pi*f75)*sn75
    + A76*(2*pi*f76)*sn76
    + A77*(2*pi*f77)*sn77
    + A78*(2*pi*f78)*sn78
    + A79*(2*pi*f79)*sn79
    + A80*(2*pi*f80)*sn80
    + A81*(2*pi*f81)*sn81
    + A82*(2*pi*f82)*sn82
    + A83*(2*pi*f83)*sn83
    + A84*(2*pi*f84)*sn84
    + A85*(2*pi*f85)*sn85
    + A86*(2*pi*f86)*sn86
    + A87*(2*pi*f87)*sn87
    + A88*(2*pi*f88)*sn88
    + A89*(2*pi*f89)*sn89
    + A90*(2*pi*f90)*sn90
    + A91*(2*pi*f91)*sn91
    + A92*(2*pi*f92)*sn92
    + A93*(2*pi*f93)*sn93
    + A94*(2*pi*f94)*sn94
    + A95*(2*pi*f95)*sn95
    + A96*(2*pi*f96)*sn96
    + A97*(2*pi*f97)*sn97
    + A98*(2*pi*f98)*sn98
    + A99*(2*pi*f99)*sn99
    + A100*(2*pi*f100)*sn100
    + A101*(2*pi*f101)*sn101
    + A102*(2*pi*f102)*sn102
    + A103*(2*pi*f103)*sn103
    + A104*(2*pi*f104)*sn104
    + A105*(2*pi*f105)*sn105
    + A106*(2*pi*f106)*sn106
    + A107*(2*pi*f107)*sn107
    + A108*(2*pi*f108)*sn108
    + A109*(2*pi*f109)*sn109
    + A110*(2*pi*f110)*sn110
    + A111*(2*pi*f111)*sn111
    + A112*(2*pi*f112)*sn112
    + A113*(2*pi*f113)*sn113
    + A114*(2*pi*f114)*sn114
    + A115*(2*pi*f115)*sn115
    + A116*(2*pi*f116)*sn116
    + A117*(2*pi*f117)*sn117
    + A118*(2*pi*f118)*sn118
    + A119*(2*pi*f119)*sn119
    + A120*(2*pi*f120)*sn120
    + A121*(2*pi*f121)*sn121
    + A122*(2*pi*f122)*sn122
    + A123*(2*pi*f123)*sn123
    + A124*(2*pi*f124)*sn124
    + A125*(2*pi*f125)*sn125
    + A126*(2*pi*f126)*sn126
    + A127*(2*pi*f127)*sn127
    + A128*(2*pi*f128)*sn128);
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
    + A32*(2*pi*f32)^2*c32
    + A33*(2*pi*f33)^2*c33
    + A34*(2*pi*f34)^2*c34
    + A35*(2*pi*f35)^2*c35
    + A36*(2*pi*f36)^2*c36
    + A37*(2*pi*f37)^2*c37
    + A38*(2*pi*f38)^2*c38
    + A39*(2*pi*f39)^2*c39
    + A40*(2*pi*f40)^2*c40
    + A41*(2*pi*f41)^2*c41
    + A42*(2*pi*f42)^2*c42
    + A43*(2*pi*f43)^2*c43
    + A44*(2*pi*f44)^2*c44
    + A45*(2*pi*f45)^2*c45
    + A46*(2*pi*f46)^2*c46
    + A47*(2*pi*f47)^2*c47
    + A48*(2*pi*f48)^2*c48
    + A49*(2*pi*f49)^2*c49
    + A50*(2*pi*f50)^2*c50
    + A51*(2*pi*f51)^2*c51
    + A52*(2*pi*f52)^2*c52
    + A53*(2*pi*f53)^2*c53
    + A54*(2*pi*f54)^2*c54
    + A55*(2*pi*f55)^2*c55
    + A56*(2*pi*f56)^2*c56
    + A57*(2*pi*f57)^2*c57
    + A58*(2*pi*f58)^2*c58
    + A59*(2*pi*f59)^2*c59
    + A60*(2*pi*f60)^2*c60
    + A61*(2*pi*f61)^2*c61
    + A62*(2*pi*f62)^2*c62
    + A63*(2*pi*f63)^2*c63
    + A64*(2*pi*f64)^2*c64
    + A65*(2*pi*f65)^2*c65
    + A66*(2*pi*f66)^2*c66
    + A67*(2*pi*f67)^2*c67
    + A68*(2*pi*f68)^2*c68
    + A69*(2*pi*f69)^2*c69
    + A70*(2*pi*f70)^2*c70
    + A71*(2*pi*f71)^2*c71
    + A72*(2*pi*f72)^2*c72
    + A73*(2*pi*f73)^2*c73
    + A74*(2*pi*f74)^2*c74
    + A75*(2*pi*f75)^2*c75
    + A76*(2*pi*f76)^2*c76
    + A77*(2*pi*f77)^2*c77
    + A78*(2*pi*f78)^2*c78
    + A79*(2*pi*f79)^2*c79
    + A80*(2*pi*f80)^2*c80
    + A81*(2*pi*f81)^2*c81
    + A82*(2*pi*f82)^2*c82
    + A83*(2*pi*f83)^2*c83
    + A84*(2*pi*f84)^2*c84
    + A85*(2*pi*f85)^2*c85
    + A86*(2*pi*f86)^2*c86
    + A87*(2*pi*f87)^2*c87
    + A88*(2*pi*f88)^2*c88
    + A89*(2*pi*f89)^2*c89
    + A90*(2*pi*f90)^2*c90
    + A91*(2*pi*f91)^2*c91
    + A92*(2*pi*f92)^2*c92
    + A93*(2*pi*f93)^2*c93
    + A94*(2*pi*f94)^2*c94
    + A95*(2*pi*f95)^2*c95
    + A96*(2*pi*f96)^2*c96
    + A97*(2*pi*f97)^2*c97
    + A98*(2*pi*f98)^2*c98
    + A99*(2*pi*f99)^2*c99
    + A100*(2*pi*f100)^2*c100
    + A101*(2*pi*f101)^2*c101
    + A102*(2*pi*f102)^2*c102
    + A103*(2*pi*f103)^2*c103
    + A104*(2*pi*f104)^2*c104
    + A105*(2*pi*f105)^2*c105
    + A106*(2*pi*f106)^2*c106
    + A107*(2*pi*f107)^2*c107
    + A108*(2*pi*f108)^2*c108
    + A109*(2*pi*f109)^2*c109
    + A110*(2*pi*f110)^2*c110
    + A111*(2*pi*f111)^2*c111
    + A112*(2*pi*f112)^2*c112
    + A113*(2*pi*f113)^2*c113
    + A114*(2*pi*f114)^2*c114
    + A115*(2*pi*f115)^2*c115
    + A116*(2*pi*f116)^2*c116
    + A117*(2*pi*f117)^2*c117
    + A118*(2*pi*f118)^2*c118
    + A119*(2*pi*f119)^2*c119
    + A120*(2*pi*f120)^2*c120
    + A121*(2*pi*f121)^2*c121
    + A122*(2*pi*f122)^2*c122
    + A123*(2*pi*f123)^2*c123
    + A124*(2*pi*f124)^2*c124
    + A125*(2*pi*f125)^2*c125
    + A126*(2*pi*f126)^2*c126
    + A127*(2*pi*f127)^2*c127
    + A128*(2*pi*f128)^2*c128);
  annotation(__MountFMI(role="baseExcitation", signal="random"),
    experiment(StartTime=0, StopTime=10, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>The same sum of cosines as <code>BaseMultisine</code>,
<code>g = sum_k A_k cos(2 pi f_k tau + phi_k)</code>, with up to 128 lines (parameters
<code>f1..f128</code>, <code>A1..A128</code>, <code>phi1..phi128</code>; <code>A_k = 0</code>: unused):
the band-limited random signal and the ISO 8608 road of the harness
(<code>mountfmi.excitation.BandLimitedRandom</code>, <code>ISO8608Road</code>: equal or
<code>sqrt(2 G_d(n_k) dn)</code> amplitudes on a uniform grid, random phases from a seed) are
such sums, and the harness passes their lines as these parameters, so the FMU reproduces
them exactly whatever the seed. 128 lines is a fixed maximum (one FMU has a fixed set of
scalar variables). <code>v</code>, <code>a</code> are the exact derivatives of <code>s</code>.</p>
</html>"));
end BaseRandom;
