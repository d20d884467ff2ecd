"""Helpers that the tests and the benchmarks share: what both measure is measured by one
piece of code. Neither a test nor a benchmark: nothing here asserts or prints."""
