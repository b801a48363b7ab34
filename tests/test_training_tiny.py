"""A tiny training run from scratch: the loss falls and the checkpoint loads on both backends."""

import pytest

from services.translator.config import TrainConfig
from services.translator.train import train


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    out = tmp_path_factory.mktemp("ckpt")
    # a step budget, not minutes: on a loaded machine a timed run made too few steps for its loss to fall
    cfg = TrainConfig(examples=600, minutes=5, steps=150, seed=1, d_model=64, d_ff=128, layers=1, heads=2,
                      batch_size=16, lr=3e-3, warmup_steps=10, threads=1, eval_examples=0)
    info = train(cfg, out, log=lambda *_: None)
    return out, info


def test_loss_falls(tiny):
    _, info = tiny
    assert info["steps"] == 150
    assert info["final_loss"] < 0.7 * info["initial_loss"]


def test_checkpoint_files_and_both_backends_load(tiny):
    from services.translator.errors import TranslationError
    from services.translator.translate import Translator

    out, _ = tiny
    assert (out / "model.safetensors").exists() and (out / "tokenizer.json").exists()
    assert (out / "ct2-int8" / "model.bin").exists()
    text = "start at 38.7969 N, 75.1538 W move south 30 m end at 38.7968 N, 75.1535 W"
    for backend in ("ctranslate2", "transformers"):
        t = Translator(backend=backend, checkpoint=out, device="cpu")
        # an untrained model may well be wrong; it must answer with a valid mission or a clear error
        try:
            result = t.translate(text)
            assert result.tokens.startswith("[S: ")
        except TranslationError as exc:
            assert str(exc).startswith("no valid mission")


def test_training_continues_from_a_checkpoint(tiny, tmp_path):
    out, first = tiny
    cfg = TrainConfig(examples=300, minutes=0.1, seed=2, batch_size=16, lr=1e-3, warmup_steps=5, threads=1,
                      eval_examples=0, init_from=str(out))
    info = train(cfg, tmp_path / "more", log=lambda *_: None)
    assert info["initial_loss"] < first["initial_loss"]  # it starts from what was learnt
    assert info["history"][-1]["steps"] == first["steps"]


def test_a_step_budget_runs_exactly_that_many_steps(tmp_path):
    cfg = TrainConfig(examples=300, minutes=30, steps=12, seed=3, d_model=32, d_ff=64, layers=1, heads=2,
                      batch_size=16, warmup_steps=4, threads=1, eval_examples=0)
    assert train(cfg, tmp_path / "steps", log=lambda *_: None)["steps"] == 12
