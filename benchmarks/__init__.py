"""Speed and convergence benchmarks (``python -m benchmarks``: the build, one solve, the
study and the search)."""
