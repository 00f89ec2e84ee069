"""Private kernels: formulas on validated float64 arrays, no checks.

The public modules (:mod:`rotlib.so3`, :mod:`rotlib.quaternion`, ...) validate
their arguments and call these. Kernels import nothing from the public modules.
"""
