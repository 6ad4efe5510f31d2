"""StepGraph: one env step as a replayable chain of torch CUDA graphs and the simulation's warp graphs.

Torch and warp share one stream (WarpSim sets it), so the torch kernels between two warp graph launches can be
captured as torch CUDA graphs; the warp graphs themselves are not nested into them (a graph launch inside a stream
capture is not portable), the chain keeps them as separate launches instead. While recording, WarpSim hands its
graph launches to record_warp() rather than launching them: nothing runs during the recording pass, so the state
is untouched until the first replay.
"""

from __future__ import annotations

from collections.abc import Callable

import torch


class StepGraph:
    """Record once with ``graph.record(sim, step_fn)``, then ``graph.replay()`` once per step."""

    def __init__(self) -> None:
        self._launches: list[Callable[[], None]] = []
        self._torch_graphs: list[torch.cuda.CUDAGraph] = []  # kept alive: they own the static tensors
        self._pool = torch.cuda.graph_pool_handle()  # one pool: the segments replay in capture order
        self._current: torch.cuda.CUDAGraph | None = None

    # ---- recording -------------------------------------------------------------------------------------------
    def _begin_torch(self) -> None:
        self._current = torch.cuda.CUDAGraph()
        self._current.capture_begin(pool=self._pool)

    def _end_torch(self) -> None:
        graph, self._current = self._current, None
        graph.capture_end()
        self._torch_graphs.append(graph)
        self._launches.append(graph.replay)

    def record_warp(self, launch: Callable[[], None]) -> None:
        """Close the torch segment, append the warp graph launch, open the next torch segment."""
        self._end_torch()
        self._launches.append(launch)
        self._begin_torch()

    def record(self, sim, step_fn: Callable[[], None]) -> None:
        """Capture step_fn (torch ops on the current stream + sim graph launches) into this chain."""
        if self._launches:
            raise RuntimeError("StepGraph.record: this graph already holds a recording")
        torch.cuda.synchronize()
        sim.recorder = self
        try:
            self._begin_torch()
            step_fn()
            self._end_torch()
        except BaseException:
            if self._current is not None:  # close the broken capture so the stream is usable again
                try:
                    self._current.capture_end()
                except Exception:  # noqa: BLE001 - the capture is already invalid; we only need it closed
                    pass
                self._current = None
            self._launches.clear()
            self._torch_graphs.clear()
            raise
        finally:
            sim.recorder = None
        torch.cuda.synchronize()

    # ---- replay ----------------------------------------------------------------------------------------------
    @property
    def num_launches(self) -> int:
        """Host launches per replay (torch segments + warp graphs)."""
        return len(self._launches)

    def replay(self) -> None:
        """Run the recorded step: a handful of graph launches, no Python per kernel."""
        for launch in self._launches:
            launch()
