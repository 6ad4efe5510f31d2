"""warp's start-up without the line its native library writes on every machine that has no NVIDIA driver.

wp.init() prints "Warp CUDA warning: Could not find or load the NVIDIA CUDA driver. GPU execution will not be
available." straight to the process's stderr (fd 2, from C: no Python setting reaches it), which a CPU user reads as
a failure. The scripts say once that they run on the CPU instead; this drops that one line while warp starts and
passes on anything else it writes.
"""

from __future__ import annotations

import os
import sys
import tempfile

import warp as wp

NO_DRIVER_LINE = "Warp CUDA warning: Could not find or load the NVIDIA CUDA driver"
_started = False


def start_warp() -> None:
    """wp.init() once per process, its no-driver line dropped from stderr (every other line kept)."""
    global _started
    if _started:
        return
    sys.stderr.flush()
    with tempfile.TemporaryFile() as caught:
        saved = os.dup(2)
        os.dup2(caught.fileno(), 2)
        try:
            wp.init()
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
        caught.seek(0)
        lines = caught.read().decode(errors="replace").splitlines(keepends=True)
    _started = True
    kept = "".join(line for line in lines if not line.startswith(NO_DRIVER_LINE))
    if kept:
        sys.stderr.write(kept)
        sys.stderr.flush()
