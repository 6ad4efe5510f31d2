"""The training diagnostics of GraphedPPO (algorithms/diagnostics.py) as a run's record: one host read per
measurement, a history kept in memory (speedrun.py writes it into its result), TensorBoard scalars under
"Diagnostics/" and a short console block after rsl-rl's own (docs/diagnostics.md)."""

from __future__ import annotations

import torch

# the env's episode log entries kept beside the diagnostics: the reward terms' episode sums and the success rates
EPISODE_PREFIXES = ("rew_", "Success/")


def read_record(it: int, diagnostics: dict, episode_log: dict | None) -> dict:
    """{"iteration": it, name: float, ...} of the diagnostics and the last episode log, read in one host copy."""
    episode = {k: v for k, v in (episode_log or {}).items() if k.startswith(EPISODE_PREFIXES)}
    names = list(diagnostics) + list(episode)
    values = [torch.as_tensor(v, dtype=torch.float32).reshape(()) for v in (*diagnostics.values(), *episode.values())]
    devices = {v.device for v in values}
    device = next(iter(devices)) if len(devices) == 1 else torch.device("cpu")
    read = torch.stack([v.to(device) for v in values]).tolist() if values else []
    return {"iteration": it, **dict(zip(names, read))}


def write_scalars(writer, record: dict) -> None:
    """The diagnostics (not the episode entries, which rsl-rl's logger writes itself) under Diagnostics/."""
    it = record["iteration"]
    for name, value in record.items():
        if name != "iteration" and not name.startswith(EPISODE_PREFIXES):
            writer.add_scalar(f"Diagnostics/{name}", value, it)


def console_block(record: dict, width: int = 80) -> str:
    """A few lines for the console: each spiking layer, the action std, the critic's fit, the update's size."""
    lines = [f" Diagnostics (iteration {record['iteration']}) ".center(width, "-")]
    for net in ("actor", "critic"):
        if f"{net}/firing_rate" in record:
            lines.append(
                f"{net:>6} LIF: rate {record[f'{net}/firing_rate']:.3f}, silent {100 * record[f'{net}/silent']:.1f} %, "
                f"saturated {100 * record[f'{net}/saturated']:.1f} %, membrane {record[f'{net}/membrane_mean']:.2f} "
                f"+- {record[f'{net}/membrane_std']:.2f}"
            )
    stds = [record[k] for k in sorted(k for k in record if k.startswith("actor/action_std_"))]
    if stds:
        lines.append("action std: " + " ".join(f"{s:.3f}" for s in stds))
    lines.append(
        f"critic: explained variance {record['critic/explained_variance']:.3f}, value mean "
        f"{record['critic/value_mean']:.1f} against return mean {record['critic/return_mean']:.1f} and reward "
        f"horizon value {record['critic/reward_horizon_value']:.1f}"
    )
    if "actor/update_kl" in record:
        rates = f"lr {record['actor/learning_rate']:.1e}"
        if "critic/learning_rate" in record:
            rates += f" (critic {record['critic/learning_rate']:.1e})"
        lines.append(f"update KL {record['actor/update_kl']:.4f}, {rates}")
    return "\n".join(lines)
