"""Train the translator from scratch: corpus -> tokenizer -> T5 -> checkpoint (``w2w train``).

Seeded end to end. Sized by measurement on 2 CPU cores: see the issue note and README.
"""

from __future__ import annotations

import json
import math
import os
import random
import time
from dataclasses import asdict
from multiprocessing import Pool
from pathlib import Path

from .config import TrainConfig
from .corpus import generate
from .dataset import pairs
from .vocab import MAX_NUMBERS, build_tokenizer, encode_words

DEFAULT_CHECKPOINT = Path(__file__).with_name("checkpoint")


def _chunk(args: tuple[int, int]) -> list[tuple[list[str], list[str]]]:
    n, seed = args
    return list(pairs(generate(n, seed=seed)))


def make_pairs(n: int, seed: int, workers: int = 2) -> list[tuple[list[str], list[str]]]:
    per = 5000
    jobs = [(min(per, n - i), seed * 1_000_003 + i // per) for i in range(0, n, per)]
    if workers > 1 and len(jobs) > 1:
        with Pool(workers) as pool:
            chunks = pool.map(_chunk, jobs)
    else:
        chunks = [_chunk(j) for j in jobs]
    return [p for c in chunks for p in c]


def model_config(vocab_size: int, cfg: TrainConfig):
    from transformers import T5Config

    return T5Config(
        vocab_size=vocab_size, d_model=cfg.d_model, d_kv=cfg.d_model // cfg.heads, d_ff=cfg.d_ff,
        num_layers=cfg.layers, num_decoder_layers=cfg.layers, num_heads=cfg.heads,
        relative_attention_num_buckets=32, relative_attention_max_distance=128,
        dropout_rate=cfg.dropout, feed_forward_proj="relu", tie_word_embeddings=True,
        pad_token_id=0, eos_token_id=1, decoder_start_token_id=0,
    )


def _batches(data, batch_size: int, rng: random.Random):
    """Length-bucketed batches, padded to a multiple of 8 (odd lengths make the CPU allocator balloon)."""
    import torch

    order = sorted(range(len(data)), key=lambda i: (len(data[i][0]) + rng.random() * 6))
    batches = [order[i:i + batch_size] for i in range(0, len(order), batch_size)]
    rng.shuffle(batches)
    for b in batches:
        src = [data[i][0] for i in b]
        tgt = [data[i][1] for i in b]
        ls = -(-max(map(len, src)) // 8) * 8
        lt = -(-max(map(len, tgt)) // 8) * 8
        x = torch.zeros(len(b), ls, dtype=torch.long)
        m = torch.zeros(len(b), ls, dtype=torch.long)
        y = torch.full((len(b), lt), -100, dtype=torch.long)
        for j, (s, t) in enumerate(zip(src, tgt)):
            x[j, :len(s)] = torch.tensor(s)
            m[j, :len(s)] = 1
            y[j, :len(t)] = torch.tensor(t)
        yield x, m, y


def save_checkpoint(model, tok, out_dir: Path) -> None:
    """fp16 safetensors (half the size; the CPU path loads it back as fp32), the tokenizer in the
    form transformers and CTranslate2's converter read, and the int8 CTranslate2 model."""
    from transformers import PreTrainedTokenizerFast

    from .vocab import EOS, PAD, UNK

    out_dir.mkdir(parents=True, exist_ok=True)
    model.half().save_pretrained(out_dir, safe_serialization=True)
    PreTrainedTokenizerFast(tokenizer_object=tok, pad_token=PAD, eos_token=EOS, unk_token=UNK).save_pretrained(out_dir)
    export_ct2(out_dir)


def snapshot(model, tok, folder: Path) -> None:
    """The weights as they are now (fp32, no CTranslate2 export): cheap enough to do often."""
    import copy

    from transformers import PreTrainedTokenizerFast

    from .vocab import EOS, PAD, UNK

    folder.mkdir(parents=True, exist_ok=True)
    copy.deepcopy(model).save_pretrained(folder, safe_serialization=True)
    PreTrainedTokenizerFast(tokenizer_object=tok, pad_token=PAD, eos_token=EOS, unk_token=UNK).save_pretrained(folder)


def export_ct2(checkpoint: Path) -> Path:
    from ctranslate2.converters import TransformersConverter

    from .backends import CT2_DIR

    target = checkpoint / CT2_DIR
    TransformersConverter(str(checkpoint)).convert(str(target), quantization="int8", force=True)
    return target


def held_out_accuracy(model, data, batch_size: int = 64) -> dict:
    """Teacher-forced accuracy on pairs the training never saw: per token, and whole targets."""
    import torch

    tokens = right = exact = 0
    model.eval()
    with torch.inference_mode():
        for x, m, y in _batches(data, batch_size, random.Random(0)):
            pred = model(input_ids=x, attention_mask=m, labels=y).logits.argmax(-1)
            mask = y != -100
            hits = (pred == y) & mask
            tokens += int(mask.sum())
            right += int(hits.sum())
            exact += int((hits | ~mask).all(dim=1).sum())
    model.train()
    return {"token_accuracy": right / max(1, tokens), "exact": exact / max(1, len(data))}


def train(cfg: TrainConfig, out_dir: Path = DEFAULT_CHECKPOINT, log=print) -> dict:
    import torch
    from transformers import T5ForConditionalGeneration

    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    torch.set_num_threads(cfg.threads)
    torch.manual_seed(cfg.seed)
    rng = random.Random(cfg.seed)
    t0 = time.time()
    raw = make_pairs(cfg.examples + cfg.eval_examples, cfg.seed, workers=max(1, cfg.threads))
    log(f"corpus: {len(raw)} pairs in {time.time() - t0:.0f} s")
    eval_raw, train_raw = raw[:cfg.eval_examples], raw[cfg.eval_examples:]
    history = []
    if cfg.init_from:
        from .vocab import load_tokenizer

        init = Path(cfg.init_from)
        tok = load_tokenizer(init / "tokenizer.json")
        model = T5ForConditionalGeneration.from_pretrained(str(init), dtype=torch.float32)
        if (init / "training.json").exists():
            previous = json.loads((init / "training.json").read_text())
            history = previous.pop("history", []) + [previous]
        log(f"continuing from {init}")
    else:
        tok = build_tokenizer(src for src, _ in train_raw)
        model = T5ForConditionalGeneration(model_config(tok.get_vocab_size(), cfg))
    log(f"vocabulary: {tok.get_vocab_size()} tokens")
    enc = lambda words: encode_words(tok, words)
    data = [(enc(s), enc(t)) for s, t in train_raw]

    n_params = sum(p.numel() for p in model.parameters())
    log(f"model: {n_params / 1e6:.2f} M parameters")
    opt = torch.optim.AdamW(model.parameters(), lr=cfg.lr, weight_decay=0.01)
    deadline = time.time() + cfg.minutes * 60
    steps_per_epoch = math.ceil(len(data) / cfg.batch_size)
    est_total = steps_per_epoch * 50  # schedule by time: decay is driven by the deadline below
    step, seen, losses = 0, 0, []
    model.train()
    start = time.time()
    last_save = start
    done = False
    epoch = 0
    while not done:
        epoch += 1
        for x, m, y in _batches(data, cfg.batch_size, rng):
            frac = (min(1.0, step / cfg.steps) if cfg.steps else
                    min(1.0, (time.time() - start) / max(1.0, deadline - start)))
            warm = min(1.0, (step + 1) / cfg.warmup_steps)
            for g in opt.param_groups:
                g["lr"] = cfg.lr * warm * max(0.02, 0.5 * (1 + math.cos(math.pi * frac)))
            with torch.autocast("cpu", dtype=torch.bfloat16, enabled=cfg.bf16):
                loss = model(input_ids=x, attention_mask=m, labels=y).loss
            opt.zero_grad(set_to_none=True)
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
            opt.step()
            step += 1
            seen += len(x)
            losses.append(loss.item())
            if step % cfg.log_every == 0:
                el = time.time() - start
                log(f"step {step} epoch {epoch} loss {sum(losses[-cfg.log_every:]) / cfg.log_every:.4f} {seen / el:.0f} ex/s {el / 60:.1f} min")
            if time.time() - last_save >= cfg.save_every_minutes * 60:
                snapshot(model, tok, out_dir.with_name(out_dir.name + "-snapshot"))
                last_save = time.time()
            if (step >= cfg.steps) if cfg.steps else (time.time() >= deadline or step >= est_total):
                done = True
                break
    held_out = held_out_accuracy(model, [(enc(a), enc(b)) for a, b in eval_raw]) if eval_raw else {}
    log(f"held-out (teacher-forced): {held_out}")
    model.eval()
    save_checkpoint(model, tok, out_dir)
    info = {"config": asdict(cfg), "parameters": n_params, "steps": step, "examples_seen": seen,
            "initial_loss": sum(losses[:20]) / max(1, len(losses[:20])),
            "final_loss": sum(losses[-100:]) / max(1, len(losses[-100:])),
            "train_minutes": (time.time() - start) / 60, "held_out": held_out, "vocab_size": tok.get_vocab_size(),
            "max_numbers": MAX_NUMBERS, "history": history}
    (out_dir / "training.json").write_text(json.dumps(info, indent=1))
    log(json.dumps(info))
    return info
