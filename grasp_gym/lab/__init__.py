"""Lab tools: benchmarks, energy measurement, experiment runs and reports, run logs (the core never imports these)."""
