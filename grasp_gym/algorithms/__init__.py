"""PPO variants built on rsl-rl-lib 5."""
