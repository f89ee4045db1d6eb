"""What machine a benchmark ran on: recorded in every benchmarks/results/*.json
(the same probe the experiments record, from myoctl.results)."""
from myoctl.results import cpu_model, machine  # noqa: F401
