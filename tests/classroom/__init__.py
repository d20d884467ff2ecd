"""Tests of the classroom load: its members, its tab client and what it reads from /proc."""
