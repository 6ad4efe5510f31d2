"""ObservationBuilder: named observation terms -> scaled, noisy, min-max-normalized, clipped groups."""

from __future__ import annotations

import torch
from tensordict import TensorDict

from grasp_gym.config.base_config import public_fields


class ObservationBuilder:
    """Concatenates config-listed terms into the "policy" and "critic" groups, in the listed order."""

    def __init__(self, cfg, device: torch.device) -> None:
        self.device = device
        self.policy_terms = list(cfg.observations.policy)
        self.critic_terms = list(cfg.observations.critic) or self.policy_terms
        self.scales = public_fields(cfg.normalization.obs_scales)
        self.clip = cfg.normalization.clip_observations
        self.minmax = cfg.normalization.minmax
        self.bounds = dict(cfg.normalization.minmax_bounds)
        # (terms, noisy) -> per-entry device vectors, made once: whole-group ops instead of a few per term, and no
        # per-step host-to-device copy of the bounds
        self._vectors = {}
        self.add_noise = cfg.noise.add_noise
        self.noise_level = cfg.noise.noise_level
        self.noise_scales = public_fields(cfg.noise.noise_scales)
        self.noise_gain = None  # a 0-d device tensor multiplying the noise (domain_rand's ramp), or None
        if self.minmax:
            missing = [t for t in self.policy_terms + self.critic_terms if t not in self.bounds]
            if missing:
                raise ValueError(f"normalization.minmax needs normalization.minmax_bounds for {sorted(set(missing))}")

    def _entry_vectors(self, names: list, terms: dict, noisy: bool) -> dict:
        """Per-entry scale / min-max / noise vectors of one group, built once (the term widths fix them)."""
        key = (tuple(names), noisy)
        if key not in self._vectors:
            widths = [terms[t].shape[-1] for t in names]

            def per_entry(value_of) -> torch.Tensor:
                return torch.cat(
                    [
                        torch.as_tensor(value_of(t), dtype=torch.float32, device=self.device).expand(w)
                        for t, w in zip(names, widths)
                    ]
                )

            amplitude = {
                t: self.noise_scales.get(t, 0.0) * self.noise_level if noisy and self.add_noise else 0.0 for t in names
            }
            vec = {"noise": per_entry(amplitude.get), "any_noise": any(a != 0.0 for a in amplitude.values())}
            if self.minmax:
                vec["low"] = per_entry(lambda t: self.bounds[t][0])
                vec["span"] = per_entry(lambda t: self.bounds[t][1]) - vec["low"]
            else:
                vec["scale"] = per_entry(lambda t: self.scales.get(t, 1.0))
            self._vectors[key] = vec
        return self._vectors[key]

    def _group(self, names: list, terms: dict, noisy: bool) -> torch.Tensor:
        """Concatenated terms -> noise (raw units) -> min-max to [0, 1] or scale -> clip, as a few whole-group ops."""
        vec = self._entry_vectors(names, terms, noisy)
        x = torch.cat([terms[t] if terms[t].is_floating_point() else terms[t].float() for t in names], dim=-1)
        if vec["any_noise"]:
            noise = (2.0 * torch.rand_like(x) - 1.0) * vec["noise"]
            x = x + (noise if self.noise_gain is None else noise * self.noise_gain)
        if self.minmax:
            x = ((x - vec["low"]) / vec["span"]).clamp(0.0, 1.0)
        else:
            x = x * vec["scale"]
        return x.clamp(-self.clip, self.clip)

    def build(self, terms: dict, num_envs: int) -> TensorDict:
        """TensorDict with "policy" (noisy) and "critic" (noise-free) groups from raw term tensors."""
        unknown = [t for t in self.policy_terms + self.critic_terms if t not in terms]
        if unknown:
            raise KeyError(f"observation terms {unknown} are not provided; available: {sorted(terms)}")
        policy = self._group(self.policy_terms, terms, True)
        critic = self._group(self.critic_terms, terms, False)
        return TensorDict({"policy": policy, "critic": critic}, batch_size=[num_envs], device=self.device)

    def layout(self, terms: dict, group: str = "policy") -> list:
        """[(term, start, stop)] index ranges of each term in a group, in order."""
        names = self.policy_terms if group == "policy" else self.critic_terms
        out, start = [], 0
        for name in names:
            width = terms[name].shape[-1]
            out.append((name, start, start + width))
            start += width
        return out
