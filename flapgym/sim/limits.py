"""The simulator's size limits (no numba import, so the CLI can check flags before loading it).

A simulation stores ``periods (n_samples - 1) + 1`` samples per row of 6-42 states and 33
outputs; these bounds keep one call's time series under about 0.5 GB and refuse a typo such
as ``periods=1000000000`` with a clear message instead of a MemoryError.
"""

#: at most this many wingbeats in one simulation (``periods``)
MAX_PERIODS = 10_000
#: at most this many samples per wingbeat (``n_samples``)
MAX_SAMPLES = 100_001
#: ``periods * n_samples`` at most this many samples per row
MAX_SAMPLE_POINTS = 2_000_000
