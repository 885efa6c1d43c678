within MountFMI.FMUs;
model BaseTable "Base motion played from a table (time, displacement) in resources/table.csv, a natural cubic spline: no inputs, motion out"
  extends MountFMI.Sources.PartialBaseMotion;
  input Real table_s(unit="m") "Spline of the table at tau (filled by the FMU's runtime, not an input of the FMU)";
  input Real table_v(unit="m/s") "Its first derivative at tau (filled by the runtime)";
  input Real table_a(unit="m/s2") "Its second derivative at tau (filled by the runtime)";
equation
  g0 = table_s;
  g1 = table_v;
  g2 = table_a;
  annotation(__MountFMI(role="baseExcitation", signal="table",
      table(file="table.csv", default="modelica://MountFMI/Resources/Data/BaseTable.csv",
            argument=tau, value=table_s, first=table_v, second=table_a)),
    experiment(StartTime=0, StopTime=4, Tolerance=1e-8, Interval=0.001),
    Documentation(info="<html>
<p>A measured road or shaker displacement record as a base-motion source: the FMU reads
<code>resources/table.csv</code> when it is instantiated (rows <code>time, displacement</code>
in s and m, comma, semicolon or tab separated, one optional header line, <code>#</code>
comments, strictly increasing times, at least 4 rows, finite numbers with <code>.</code> as
decimal point) and interpolates it by the natural cubic spline through the rows
(<code>g'' = 0</code> at the first and last time). Outside the table's time range
<code>g</code> continues along the spline's end tangents (<code>g'' = 0</code> there too),
so <code>g</code> is C<sup>2</sup> everywhere and <code>v</code>, <code>a</code> are the
exact derivatives of <code>s</code>; use <code>t_off</code>/<code>fade_out</code> (or
<code>period</code>) of <code>MountFMI.Sources.PartialBaseMotion</code> to bring the base
back to rest or repeat the record. The shipped table is a made-up 4 s road record (a
bump, a pothole and some texture, <code>modelica://MountFMI/Resources/Data/BaseTable.csv</code>):
replace the file in the FMU's <code>resources/</code> folder by your own record.</p>
<p>The three inputs <code>table_s</code>, <code>table_v</code>, <code>table_a</code> are
what the annotation <code>__MountFMI(table(...))</code> names: the MountFMI exporter does not
expose them; its runtime evaluates the spline (binary search over the rows) at
<code>tau</code> before every evaluation of the equations and gives
<code>g'''</code> for the output derivatives. In another Modelica tool they are plain
inputs to connect to a <code>CombiTimeTable</code> with the same data.
The harness's twin is <code>mountfmi.excitation.Table</code>.</p>
</html>"));
end BaseTable;
