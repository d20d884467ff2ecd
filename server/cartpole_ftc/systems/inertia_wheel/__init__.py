"""The inertia-wheel (reaction-wheel) pendulum: plant, normal form, request parts, presets
and closed loop, after Spong, Corke & Lozano (Automatica 37, 2001)."""
