"""The columns that every system's trajectory shares after its time and its four states.

The normal form's z1…z4, the input u (N or N·m), the adaptive gain Ĝ and u's envelope over
each output period (u_min, u_max): the same recursion and adaptive law write them, at the
same places in every system's samples, where the analyses read them by index.
"""

from __future__ import annotations

LAW_COLUMNS = ("z1", "z2", "z3", "z4", "u", "g_hat", "u_min", "u_max")
