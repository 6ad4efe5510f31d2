"""Evaluation of trained policies: success rates, videos, exported policy files."""
