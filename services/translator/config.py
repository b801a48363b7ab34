"""Training settings, kept apart from the trainer so the CLI can show defaults without loading it."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class TrainConfig:
    """The first step of the shipped checkpoint's recipe (the README gives both): a small model,
    seen many times, learns faster per minute on these cores than a wide one. Measured here, one
    core each, side by side: d_model 128 at batch 64 left its loss plateau (~0.3) after about 2,500 steps (25 min);
    d_model 256 at batch 32 was still on it after 5,000 steps (44 min); d_model 128 at batch 128
    and lr 1.5e-3 left it later and ended below (held-out 89.7 % against 91.0 %, on the
    template-only generator of then)."""

    examples: int = 300_000
    minutes: float = 80.0
    steps: int | None = None  # a step budget instead of minutes: the same run on any machine's speed
    seed: int = 2
    d_model: int = 128
    d_ff: int = 384
    layers: int = 3
    heads: int = 4
    batch_size: int = 64
    lr: float = 1e-3
    warmup_steps: int = 300
    dropout: float = 0.0  # each generated example is seen about twice: little to overfit
    threads: int = 1  # two runs side by side use the two cores best; one run gains little from a second thread
    eval_examples: int = 600
    bf16: bool = True
    log_every: int = 100
    save_every_minutes: float = 10.0  # a snapshot to inspect or continue from while training runs
    init_from: str | None = None  # continue from this checkpoint (its tokenizer and weights)
