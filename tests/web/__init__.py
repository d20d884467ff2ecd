"""Tests of the browser experience: its pure helpers and the page in a real browser."""
