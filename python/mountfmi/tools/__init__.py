"""The maintainers' and CI's tools: they stand beside the flow, not in it.

    build       the `build` verb: Modelica library -> FMUs (FMI 2 and 3) and catalogue,
                through mountfmi.export (or OpenModelica)
    regression  the stored reference curves and the `references` verb that writes them
    regress     the `regress` verb: FMUs (imported or rebuilt) against the references,
                with a JUnit report for any CI
    crosscheck  the `export-crosscheck` verb: the FMUs in the FMI cross-check layout
    bench       the `bench` verb: every performance figure, two ways in one run
    release     the `release` verb: wheel, sdist, FMU zip, Modelica zip, SHA256SUMS

Tools may import anything in the package; nothing outside tools imports them.
"""
