"""Training settings, kept apart from the trainer so the CLI can show defaults without loading it."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class TrainConfig:
    examples: int = 300_000
    minutes: float = 65.0
    seed: int = 0
    d_model: int = 256
    d_ff: int = 512
    layers: int = 3
    heads: int = 4
    batch_size: int = 64
    lr: float = 7e-4
    warmup_steps: int = 300
    dropout: float = 0.0  # every example is new: nothing to overfit
    threads: int = 2
    eval_examples: int = 600
    bf16: bool = True
    log_every: int = 100
    save_every_minutes: float = 10.0  # a snapshot to inspect or continue from while training runs
    init_from: str | None = None  # continue from this checkpoint (its tokenizer and weights)
