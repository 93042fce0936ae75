"""athome's benchmark harness: ``make bench`` (``python -m benchmarks``).

Every figure is reported against a baseline measured in the same run, since
the machines are shared and noisy. The last line printed is one JSON object.
"""
