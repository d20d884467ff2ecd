"""A candidate controller of a search scored on every case: how it ranks, how it fails in words.

A candidate is *feasible* when every case is (see :mod:`~cartpole_ftc.analysis.robust`); it is
then worth its worst case. Candidates rank, best first,

1. feasible ones by their worst case (s, m·s² or N²·s, smaller first);
2. then infeasible ones by how close they came: the fraction of cases that held, more first;
   among equal fractions, how long the failing cases held before they diverged or broke a
   limit, longer first; then how far past a limit they went — both in the fraction of each
   failing case's violation in [1, 2) (:mod:`~cartpole_ftc.analysis.robust`), averaged.

:attr:`Candidate.fitness` encodes that order in one number for CMA-ES (which only compares
fitnesses): the worst case for a feasible candidate; ``INFEASIBLE`` + the number of failing
cases + their mean fraction (in [0, 1)) for an infeasible one, so each failing case costs
more than any degree of failing, and every feasible candidate comes first.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from cartpole_ftc.analysis.robust import CaseResult

INFEASIBLE = 1e9  # above any feasible worst case (settling ≤ 600 s, ∫u² ≤ 300²·600 N²s)
CLOSER = 1e-3  # of a violation's fraction: a smaller step toward feasibility is no progress
VERBS = {  # what the gains do on a failing case, by its failure, in the order words give them
    "diverged": "diverge",
    "tripped": "trip",
    "never_caught": "are never given the pole",  # by the swing: no catch gains change that
    "lost": "lose the pole",
    "unsettled": "never settle",
    "force_limit": "exceed the force limit",
    "excursion_limit": "exceed the excursion limit",
    "saturation": "saturate",  # followed by how often (see verb)
}


@dataclass
class Candidate:
    """One controller (its point in the search space and its fields) scored on every case."""

    point: tuple[float, ...]
    controller: dict[str, Any]
    cases: list[CaseResult]

    @property
    def feasible(self) -> bool:
        return self.held == len(self.cases)

    @property
    def held(self) -> int:
        """How many cases are feasible."""
        return sum(case.violation == 0 for case in self.cases)

    @property
    def objective(self) -> float | None:
        """The worst case's value, or None when infeasible."""
        return max(c.value for c in self.cases) if self.feasible else None

    @property
    def shortfall(self) -> float:
        """The failing cases' mean violation fraction, in [0, 1); 0 when feasible."""
        fractions = [case.violation - 1.0 for case in self.cases if case.violation > 0]
        return sum(fractions) / len(fractions) if fractions else 0.0

    @property
    def fitness(self) -> float:
        """What CMA-ES minimises; see the module docstring."""
        if self.feasible:
            return float(self.objective)
        return INFEASIBLE + (len(self.cases) - self.held) + self.shortfall

    def closer_than(self, other: Candidate) -> bool:
        """True if this infeasible candidate is closer to feasible than ``other`` by a real
        step: a case more held, or a mean violation fraction smaller by ``CLOSER``."""
        if self.held != other.held:
            return self.held > other.held
        return self.shortfall <= other.shortfall - CLOSER


def failing(cases: Sequence[CaseResult]) -> str:
    """What gains do on the cases that fail, e.g. "diverge on 8 of 8 cases", "saturate 34 % of
    the time on 3 of 8 cases" or "fail on 3 of 8 cases (trip on 2, never settle on 1)"."""
    failed = [case for case in cases if case.violation > 0]
    kinds = Counter(case.failure for case in failed)
    count = f"{len(failed)} of {len(cases)} cases"
    if len(kinds) == 1:
        return f"{verb(next(iter(kinds)), failed)} on {count}"
    each = ", ".join(f"{verb(kind, failed)} on {kinds[kind]}" for kind in VERBS if kinds[kind])
    return f"fail on {count} ({each})"


def verb(failure: str, failed: Sequence[CaseResult]) -> str:
    """What the gains do on the cases failing by ``failure``; for saturation, how often at
    most: "saturate 34 % of the time", or "up to 34 %" over several cases (the share of
    control periods at the actuator's limit)."""
    if failure != "saturation":
        return VERBS[failure]
    shares = [case.metrics.saturation for case in failed if case.failure == failure]
    most = "up to " if len(shares) > 1 else ""
    return f"saturate {most}{max(shares) * 100:.0f} % of the time"
