"""Studies of the vehicle beyond the article's quarter-car body: an annex of the flow.

    twomass   the two-mass quarter car (unsprung wheel and tyre under the mount): closed
              forms of body acceleration, suspension travel and dynamic tyre load
    comfort   ride comfort on an ISO 8608 road: ISO 2631 weighting, RMS through the
              closed forms and through a co-simulation of the two-mass FMUs
    static    static deflection and sag of each mount under the body's weight
    design    the `design` verb: type II against the parallel mount, a grid over the
              catalogue's parameters judged by comfort, travel and tyre load

They use the core flow (mounts, parameters, closedform, cosim, experiment, sweep,
report) and nothing in the core uses them; each is imported on its own, so that the
`design` verb loads only what it needs.
"""
