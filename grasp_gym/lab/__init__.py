"""Lab tools: benchmarks, energy measurement, experiment runs and pages, seed sweeps, run logs (never in the core)."""
