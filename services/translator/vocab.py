"""The word-level tokenizer shared by encoder and decoder, trained on the normalised corpus."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Iterable

from tokenizers import Tokenizer, models, pre_tokenizers

from .compact import target_vocabulary

PAD, EOS, UNK = "<pad>", "</s>", "<unk>"
MAX_NUMBERS = 64
MAX_PAIRS = 8
MAX_SLOTS = 32
MIN_WORD_COUNT = 4


def build_tokenizer(inputs: Iterable[list[str]], min_count: int = MIN_WORD_COUNT) -> Tokenizer:
    """Word-level vocabulary: specials, every target token, then input words seen often enough.
    Rare words map to <unk>, which the corpus's filler teaches the model to ignore."""
    counts = Counter(w for words in inputs for w in words)
    vocab: dict[str, int] = {}
    for tok in [PAD, EOS, UNK, *target_vocabulary(MAX_NUMBERS, MAX_PAIRS, MAX_SLOTS)]:
        vocab.setdefault(tok, len(vocab))
    for word, n in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])):
        if n >= min_count:
            vocab.setdefault(word, len(vocab))
    tok = Tokenizer(models.WordLevel(vocab=vocab, unk_token=UNK))
    tok.pre_tokenizer = pre_tokenizers.WhitespaceSplit()
    return tok


def load_tokenizer(path: str | Path) -> Tokenizer:
    return Tokenizer.from_file(str(path))


def encode_words(tok: Tokenizer, words: list[str]) -> list[int]:
    return tok.encode(words, is_pretokenized=True).ids + [tok.token_to_id(EOS)]
