"""ObservationBuilder: named observation terms -> scaled, noisy, min-max-normalized, clipped groups."""
from __future__ import annotations

import torch
from tensordict import TensorDict

from grasp_gym.envs.base.base_config import public_fields


class ObservationBuilder:
    """Concatenates config-listed terms into the "policy" and "critic" groups, in the listed order."""

    def __init__(self, cfg, device: torch.device) -> None:
        self.device = device
        self.policy_terms = list(cfg.observations.policy)
        self.critic_terms = list(cfg.observations.critic) or self.policy_terms
        self.scales = public_fields(cfg.normalization.obs_scales)
        self.clip = cfg.normalization.clip_observations
        self.minmax = cfg.normalization.minmax
        # bounds as device tensors once: a per-step torch.as_tensor(list) would be a host-to-device copy + sync
        self.bounds = {
            name: tuple(torch.as_tensor(b, dtype=torch.float32, device=device) for b in pair)
            for name, pair in dict(cfg.normalization.minmax_bounds).items()
        }
        self.add_noise = cfg.noise.add_noise
        self.noise_level = cfg.noise.noise_level
        self.noise_scales = public_fields(cfg.noise.noise_scales)
        if self.minmax:
            missing = [t for t in self.policy_terms + self.critic_terms if t not in self.bounds]
            if missing:
                raise ValueError(f"normalization.minmax needs normalization.minmax_bounds for {sorted(set(missing))}")

    def _process(self, name: str, raw: torch.Tensor, noisy: bool) -> torch.Tensor:
        """Noise (raw units) -> min-max to [0, 1] or scale -> clip, for one term."""
        x = raw
        if noisy and self.add_noise and self.noise_scales.get(name, 0.0) != 0.0:
            x = x + (2.0 * torch.rand_like(x) - 1.0) * self.noise_scales[name] * self.noise_level
        if self.minmax:
            low, high = self.bounds[name]
            x = ((x - low) / (high - low)).clamp(0.0, 1.0)
        else:
            x = x * self.scales.get(name, 1.0)
        return x.clamp(-self.clip, self.clip)

    def build(self, terms: dict, num_envs: int) -> TensorDict:
        """TensorDict with "policy" (noisy) and "critic" (noise-free) groups from raw term tensors."""
        unknown = [t for t in self.policy_terms + self.critic_terms if t not in terms]
        if unknown:
            raise KeyError(f"observation terms {unknown} are not provided; available: {sorted(terms)}")
        policy = torch.cat([self._process(t, terms[t], True) for t in self.policy_terms], dim=-1)
        critic = torch.cat([self._process(t, terms[t], False) for t in self.critic_terms], dim=-1)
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
