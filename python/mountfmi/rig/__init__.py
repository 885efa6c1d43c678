"""The test rig: the article's impact-hammer test and fitting a mount to what a rig
measures -- an annex of the flow.

    hammer    the article's rig (section 4, Figures 6-8) as a virtual test through the
              rig FMUs: the pad's Prony model, the rig's closed form, H1 of several hits
              (the `rig` verb)
    measured  reading and writing a measured transmissibility (CSV, UFF 58)
    fit       fitting mount parameters to a measured transmissibility through the FMUs
              (the `fit` verb)

They use the core flow (mounts, parameters, fmu, excitation, estimate) and nothing in
the core uses them.
"""
