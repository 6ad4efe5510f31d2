"""Neural modules: LIF / N-LIF neurons, spike encoders, the spiking rsl-rl model and activity probes."""
