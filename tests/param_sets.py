"""Hand-built parameter sets shared by the test modules (SI units, the paper's symbols).

Values only; each test module builds its own parameter objects from them.
"""

from __future__ import annotations

# A constructed set (3 significant digits) that is unstable in a window, stable again
# above it and unstable again higher up: about (85.87, 102.91) and (153.20, 300) m/s.
WINDOW_SET: dict[str, float] = {
    "m_f": 6240.0,
    "m_r": 975.0,
    "I_f": 1460.0,
    "I_r": 1220.0,
    "k_x": 142000.0,
    "k_y": 647000.0,
    "c_x": 2570.0,
    "c_y": 9580.0,
    "k_s": 559000.0,
    "c_s": 38800.0,
    "K_b": 192000.0,
    "s": 0.387,
    "s_a": 1.46,
    "l": 1.41,
    "r0": 0.523,
    "delta0": 0.072,
    "Q": 106000.0,
    "mu_x": 54.9,
    "mu_y": 158.0,
}

# WINDOW_SET with k_s, r0 and m_f moved towards the point where the window closes: the
# window is about (94.271, 94.556) m/s, 0.3 % of its speed wide, and lies between two
# points (94 and 95 m/s) of a 300-point reference grid up to 300 m/s.
NARROW_SET: dict[str, float] = {**WINDOW_SET, "k_s": 419000.0, "r0": 0.533, "m_f": 6044.0}
