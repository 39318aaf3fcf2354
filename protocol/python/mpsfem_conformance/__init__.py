"""The conformance suite: plays the coupler to one candidate participant and checks it against protocol/SPEC.md
(`./mpsfem conformance structure|fluid [options] -- CMD ...`)."""

from .suite import DEFAULT_CASES, Outcome, Suite

__all__ = ["DEFAULT_CASES", "Outcome", "Suite"]
