"""The compiled integrator behind :mod:`seatmoo.simulation` (private).

``driver`` runs a batch of designs on one record (groups of four lanes, joblib
fan-out); ``integrator`` is the four-lane integrator of the rigid mass and of the
child's body mode; ``lanes`` evaluates the force laws and stages lane-wise,
``streams`` accumulates the weighted objectives, ``interpolant`` gives the base record
between samples and the step plan, ``stiffness`` bounds the eigenvalues for the substep
count and ``exp`` is the four-lane exponential.
"""

#: Processor time [s] numba takes to compile each entry of the integrator on its first use,
#: for the one-time message of :func:`seatmoo._jitcache.compile_notice`. Measured with a
#: fresh NUMBA_CACHE_DIR on one core of an x86-64 machine (process time of the first
#: ``simulate`` of one design): 48 s for the simulator, 59 s more for the extra
#: objectives, 28-50 s for the controlled-damper simulator of each controller kind (the
#: simulator is compiled for each kind it meets: 47-50 s the skyhook's, groundhook's and
#: hybrid's, 38 s SH-ADD's, 36 s the MR damper's, 28 s the orifice valve's; 54 s when one
#: integrator held every law, 72 s
#: before the MR damper's Bouc-Wen variable was taken in closed form); the body-mode entry
#: is taken as the extra objectives', not measured.
COMPILE_SECONDS = {
    "simulator": 50.0,
    "simulator's extra objectives": 60.0,
    "simulator with the child's body": 60.0,
    "controlled-damper simulator": 45.0,
}
