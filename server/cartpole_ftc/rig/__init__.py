"""The lab bench: what stands between the true plant and the controller in the loop.

    true state → sensors → controller → actuator → delay → plant        (every control period)
         └────→ track and watchdog: the run trips

Each stage is a small compiled function in a module of its own: :mod:`.track` (the rail's
ends and the pole's watchdog), :mod:`.sensors` (encoders, noise, velocity estimates),
:mod:`.actuator` (a force limit or a DC motor and its amplifier), :mod:`.delay` (whole
control periods between sampling and applying). :mod:`.schema` is the request's ``rig``,
:mod:`.loop` turns it into the arrays the compiled loop takes. With no rig every stage is
the identity, and the loop computes exactly the ideal bench's numbers.
"""
