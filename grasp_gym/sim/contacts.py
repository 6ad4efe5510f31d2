"""Contact-capacity errors: say which buffer overflowed and what to set instead of dropping contacts."""


class ContactCapacityError(RuntimeError):
    """Raised when MuJoCo Warp had to drop contacts or constraints (nconmax/njmax too small)."""


def overflow_message(nconmax: int, njmax: int, num_worlds: int, nacon: int, max_nefc: int) -> str:
    """One-line explanation of a contact/constraint overflow with the values needed."""
    need_con = -(-nacon // max(num_worlds, 1))  # ceil: contacts per world actually requested
    return (
        f"MuJoCo Warp contact buffer overflow: {nacon} contacts over {num_worlds} worlds exceed "
        f"sim.nconmax={nconmax} per world (need >= {need_con}), or constraints exceed sim.njmax={njmax} "
        f"(largest world asked for {max_nefc}); raise sim.nconmax / sim.njmax "
        f"(e.g. --set sim.nconmax={max(2 * need_con, nconmax + 1)} --set sim.njmax={max(2 * max_nefc, njmax + 1)})"
    )
