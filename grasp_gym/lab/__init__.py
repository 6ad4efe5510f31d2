"""Lab tools: benchmarks, energy measurement, experiment reports and run logs (the core never imports these)."""
