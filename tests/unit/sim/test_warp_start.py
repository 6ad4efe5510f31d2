"""warp starts without its "Could not find or load the NVIDIA CUDA driver" line on a machine without the driver."""

import subprocess
import sys

from grasp_gym.sim.warp_start import NO_DRIVER_LINE


def _stderr_of(code):
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, check=True)
    return done.stderr


def test_start_warp_drops_the_no_driver_line_that_wp_init_writes():
    plain = _stderr_of("import warp as wp; wp.config.log_level = wp.LOG_WARNING; wp.init()")
    quiet = _stderr_of("from grasp_gym.sim.warp_start import start_warp; start_warp(); start_warp()")
    driver_here = NO_DRIVER_LINE not in plain  # a machine with the driver: neither writes it
    assert NO_DRIVER_LINE not in quiet
    assert quiet.strip() == "" or driver_here, quiet  # and nothing else was written on a CPU machine
