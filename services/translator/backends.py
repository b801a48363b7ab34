"""Two ways to run the same checkpoint: CTranslate2 (fast, no torch) and transformers (reference).

Both take source words and return an n-best list of (target tokens, score), and can score a
given target token by token, which is where per-command confidence comes from.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

from .errors import ModelMissingError
from .vocab import EOS, UNK

CT2_DIR = "ct2-int8"


@dataclass(frozen=True)
class Hypothesis:
    tokens: list[str]
    score: float  # log-probability per token, as both engines normalise beam scores


class Backend(Protocol):
    name: str
    device: str
    vocabulary: list[str]

    def nbest(self, words: list[str], n: int, max_len: int, banned: list[str] = ()) -> list[Hypothesis]: ...

    def token_logprobs(self, words: list[str], target: list[str]) -> list[float]: ...


def cuda_available() -> bool:
    try:
        import ctranslate2

        return ctranslate2.get_cuda_device_count() > 0
    except (ImportError, RuntimeError):
        return False


class CT2Backend:
    name = "ctranslate2"

    def __init__(self, checkpoint: Path, device: str = "auto", threads: int = 1, compute_type: str | None = None) -> None:
        import ctranslate2

        path = checkpoint / CT2_DIR
        if not (path / "model.bin").exists():
            raise ModelMissingError(f"no CTranslate2 model in {path}: run `w2w train` (it converts at the end)")
        self.device = ("cuda" if cuda_available() else "cpu") if device == "auto" else device
        compute = compute_type or ("int8_float16" if self.device == "cuda" else "int8")
        self._tr = ctranslate2.Translator(str(path), device=self.device, compute_type=compute,
                                          inter_threads=1, intra_threads=threads)
        self.vocabulary = json.loads((path / "shared_vocabulary.json").read_text(encoding="utf-8"))

    def nbest(self, words: list[str], n: int, max_len: int, banned: list[str] = ()) -> list[Hypothesis]:
        (res,) = self._tr.translate_batch([words + [EOS]], beam_size=n, num_hypotheses=n,
                                          max_decoding_length=max_len, return_scores=True, disable_unk=True,
                                          suppress_sequences=[[t] for t in banned] or None)
        return [Hypothesis(list(h), float(s)) for h, s in zip(res.hypotheses, res.scores)]

    def token_logprobs(self, words: list[str], target: list[str]) -> list[float]:
        (res,) = self._tr.score_batch([words + [EOS]], [target])
        return [float(x) for x in res.log_probs]


class HFBackend:
    name = "transformers"

    def __init__(self, checkpoint: Path, device: str = "auto", threads: int = 2) -> None:
        import torch
        from transformers import T5ForConditionalGeneration

        from .vocab import load_tokenizer

        if not (checkpoint / "model.safetensors").exists():
            raise ModelMissingError(f"no checkpoint in {checkpoint}: run `w2w train`")
        torch.set_num_threads(threads)
        self._torch = torch
        self.device = ("cuda" if torch.cuda.is_available() else "cpu") if device == "auto" else device
        self._model = T5ForConditionalGeneration.from_pretrained(str(checkpoint), dtype=torch.float32).to(self.device).eval()
        self._tok = load_tokenizer(checkpoint / "tokenizer.json")
        vocab = self._tok.get_vocab()
        self.vocabulary = sorted(vocab, key=vocab.get)

    def _ids(self, words: list[str]):
        ids = self._tok.encode(words + [EOS], is_pretokenized=True).ids
        return self._torch.tensor([ids], device=self.device)

    def nbest(self, words: list[str], n: int, max_len: int, banned: list[str] = ()) -> list[Hypothesis]:
        bad = [[self._tok.token_to_id(t)] for t in [*banned, UNK] if self._tok.token_to_id(t) is not None]
        with self._torch.inference_mode():
            out = self._model.generate(self._ids(words), num_beams=n, num_return_sequences=n, max_new_tokens=max_len,
                                       output_scores=True, return_dict_in_generate=True, do_sample=False,
                                       length_penalty=1.0, early_stopping=True, bad_words_ids=bad or None)
        hyps = []
        for seq, score in zip(out.sequences, out.sequences_scores):
            ids = [i for i in seq.tolist()[1:] if i not in (0, 1)]
            hyps.append(Hypothesis([self._tok.id_to_token(i) for i in ids], float(score)))
        return hyps

    def token_logprobs(self, words: list[str], target: list[str]) -> list[float]:
        torch = self._torch
        labels = self._tok.encode(target + [EOS], is_pretokenized=True).ids
        with torch.inference_mode():
            logits = self._model(input_ids=self._ids(words), labels=torch.tensor([labels], device=self.device)).logits
        logp = torch.log_softmax(logits[0].float(), dim=-1)
        return [float(logp[i, t]) for i, t in enumerate(labels)]


def load_backend(kind: str, checkpoint: Path, device: str = "auto") -> Backend:
    threads = int(os.environ.get("W2W_TRANSLATOR_THREADS", "0")) or None
    if kind == "ctranslate2":
        return CT2Backend(checkpoint, device, threads or 1)
    if kind == "transformers":
        return HFBackend(checkpoint, device, threads or 2)
    raise ValueError(f"unknown translator backend {kind!r}: choose ctranslate2 or transformers")
