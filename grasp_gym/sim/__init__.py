"""MuJoCo Warp wrapper: model loading, batched data, zero-copy torch views, captured physics, resets."""

from grasp_gym.sim.warp_sim import ContactCapacityError, WarpSim, load_mj_model, set_warp_verbose

__all__ = ["ContactCapacityError", "WarpSim", "load_mj_model", "set_warp_verbose"]
