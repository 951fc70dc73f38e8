"""Walker defaults that the CLI reads without loading the compiled kernels (imports nothing)."""

#: relative integration tolerance of a walk (the absolute tolerance is ``RTOL · 1e-2``)
RTOL = 1e-10

#: generic start used when no limit cycle is found: post-impact walker angles of the classic
#: compass gait, rounded, ``(φ_st rad, φ̇_st rad/s, φ̇_sw rad/s)`` for L = 1 m and standard
#: gravity (the rates scale with the pendulum rate ``sqrt(g / L)``)
GENERIC_START = (0.25, -1.1, -0.4)

#: units of the walker KMCs by the letter their name starts with (M: inertia, G: gravity)
KMC_UNITS = {"M": "kg*m^2", "G": "kg*m"}
