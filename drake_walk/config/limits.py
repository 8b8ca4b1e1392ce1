"""Bounds on counts a user gives, checked before anything is allocated (no imports:
the command line checks them while it parses its arguments)."""

# The most steps (or listed footsteps) a walk may have: a 1000-step walk is some 17
# simulated minutes.
MAX_STEPS = 1000
