within MountFMI.Sources;
function parkMillerStates "States x_1..x_n of the Park-Miller minimal standard generator after x_0"
  input Real x0(unit="1") "State x_0, an integer 1..M - 1";
  input Integer n(min=1) "Number of states";
  output Real x[n](each unit="1") "x[i] = mod(16807 x[i - 1], M), x[0] = x0";
protected
  constant Real M(unit="1") = 2147483647 "Modulus 2^31 - 1";
algorithm
  x[1] := mod(16807*x0, M);
  for i in 2:n loop
    x[i] := mod(16807*x[i - 1], M);
  end for;
  annotation(Documentation(info="<html>
<p>Every product <code>16807 x</code> is an integer below 2^48, and <code>mod(a, M) =
a - floor(a/M) M</code> is exact in IEEE double for those: the same states, bit for bit, on every
platform and in the harness (<code>mountfmi.excitation.park_miller_states</code>).</p>
</html>"));
end parkMillerStates;
