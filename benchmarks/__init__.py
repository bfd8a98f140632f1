"""The benchmarks: each writes its numbers as JSON (benchmarks._report) and is run from the
repository root as ``python -m benchmarks.<name>`` (``--help`` for its options)."""
