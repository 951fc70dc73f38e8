"""Chain facts that the CLI reads without loading NumPy or the kernels (imports nothing)."""

#: units of the KMCs by the letter their name starts with (M: inertia, G: gravity)
KMC_UNITS = {"M": "kg*m^2", "G": "kg*m"}
