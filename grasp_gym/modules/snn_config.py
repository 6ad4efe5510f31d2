"""SnnCfg: every setting of a SpikingNetwork in one config section, handed to the network whole.

A train config gives each spiking model a section ``snn = SnnCfg`` (or a subclass: ``class LccSnn(SnnCfg):
encoder = "lcc"``); rsl-rl passes it on as a dict, ``SpikingModel(..., snn={...})``, and ``SpikingNetwork`` reads its
settings from it with these defaults. ``--set train.actor.snn.<field>=...`` changes one of them (docs/spiking.md).
"""

from __future__ import annotations

from types import SimpleNamespace

from grasp_gym.config.fields import class_to_dict
from grasp_gym.modules.encoders import ENCODERS

READOUTS = ("mean", "last")


class SnnCfg:
    """The paper's network: one LIF layer, an N-LIF readout, T_snn = 8 steps per decision, direct input."""

    timesteps = 8  # T_snn: SNN steps per decision (membranes restart from 0 at every decision)
    lam = 0.5  # lambda: leak and input factor of the membrane update v <- v + lam (R I - v), LIF and N-LIF
    resistance = 1.0  # R of that update
    v_threshold = 1.0  # the LIF's firing threshold
    reset = "hard"  # after a spike: "hard" = v to 0, "subtract" = v - v_threshold
    readout = "mean"  # the decision from the N-LIF membrane: "mean" over the T_snn steps or the "last"
    surrogate = "atan"  # the spike's surrogate gradient in training
    surrogate_slope = 2.0  # its steepness
    encoder = "direct"  # current injection; "lcc" = the paper's latency spike code (docs/spiking.md)
    encoder_low = -1.5  # LCC's min-max bounds in normalized units; one spike in T steps = T - 1 bins between them:
    encoder_high = 1.5  # at +-3 a bin of the delta is 4-11 cm wide (docs/decisions.md); a per-input list works too
    input_gain = 2.0  # std of W_in x on unit-variance inputs at initialization: a healthy first spike rate
    compile = "auto"  # torch.compile the T_snn-step simulation: "auto" = on CUDA only


CHOICES = {"readout": READOUTS, "encoder": ENCODERS}  # the neurons check their own (reset, surrogate)


def snn_settings(snn=None) -> SimpleNamespace:
    """SnnCfg's defaults with the fields of snn (None, a dict, or a config section) over them; a name SnnCfg lacks,
    or a choice outside its set, is a ValueError naming the valid ones."""
    settings = class_to_dict(SnnCfg)
    given = {} if snn is None else dict(snn) if isinstance(snn, dict) else class_to_dict(snn)
    unknown = sorted(set(given) - set(settings))
    if unknown:
        raise ValueError(f"unknown snn setting {unknown[0]!r}; the settings are: {', '.join(settings)}")
    settings.update(given)
    for name, allowed in CHOICES.items():
        if settings[name] not in allowed:
            raise ValueError(f"Unknown {name} '{settings[name]}', expected one of {allowed}.")
    if settings["compile"] not in ("auto", True, False):
        raise ValueError(f"compile must be 'auto', True or False, got {settings['compile']!r}.")
    return SimpleNamespace(**settings)
