"""Word forms the parser should not trip over: plurals ("cups" -> cup) and small misspellings
("botle" -> bottle). Generic language work is done by libraries (lemminflect for plurals, rapidfuzz for
edit distance); which words exist is the rule base's and the scene's business. (inflect was tried
first: importing it takes over 3 s, which a CLI cannot afford.)
"""

from __future__ import annotations

import functools
from collections.abc import Iterable
from dataclasses import dataclass

import lemminflect
from rapidfuzz import process
from rapidfuzz.distance import OSA


@functools.lru_cache(maxsize=4096)
def singular(word: str) -> str | None:
    """The singular of an English plural noun, or None when ``word`` is not a plural."""
    if len(word) < 3 or not word.isalpha() or not word.endswith("s"):
        return None
    lemmas = lemminflect.getLemma(word, upos="NOUN")
    result = lemmas[0] if lemmas else None
    return result if result and result != word else None


@functools.lru_cache(maxsize=4096)
def is_english(word: str) -> bool:
    """Is ``word`` in lemminflect's English dictionary? Such words are never 'repaired' into others."""
    return bool(lemminflect.getAllLemmas(word))


def max_distance(word: str) -> int:
    """Edits (insertions, deletions, substitutions, swaps of neighbours) still taken for a slip of the
    keyboard: 1 up to 5 letters, 2 from 6; words under 3 letters are never repaired."""
    return 0 if len(word) < 3 else (1 if len(word) < 6 else 2)


@dataclass(frozen=True)
class Repair:
    said: str
    meant: str


class WordNormalizer:
    """Maps each token to a known word where it safely can; everything else is left for the parser
    to report as unknown."""

    def __init__(self, known: Iterable[str], nouns: Iterable[str]):
        self.known = frozenset(known)
        self.nouns = frozenset(nouns)
        self._choices = sorted(w for w in self.known if len(w) >= 3 and w.isalpha())

    def normalize(self, tokens: list[str]) -> tuple[list[str], set[int], list[Repair]]:
        """(tokens with repairs applied, indices of plural nouns made singular, repairs made)."""
        out: list[str] = []
        plurals: set[int] = set()
        repairs: list[Repair] = []
        for i, tok in enumerate(tokens):
            if tok in self.known or not tok.isalpha():
                out.append(tok)
                continue
            one = singular(tok)
            if one is not None:
                meant = one if one in self.nouns else self.repair(one)  # "cups" -> cup, "botles" -> bottle
                if meant is not None and meant in self.nouns:
                    out.append(meant)
                    plurals.add(i)
                    if meant != one:
                        repairs.append(Repair(tok, meant))
                    continue
            fixed = self.repair(tok)
            out.append(fixed or tok)
            if fixed is not None:
                repairs.append(Repair(tok, fixed))
        return out, plurals, repairs

    def repair(self, word: str) -> str | None:
        limit = max_distance(word)
        if limit == 0 or is_english(word):
            return None  # "kick" is a word of its own, not a slip for "pick"
        choices = self._choices if len(word) > 3 else [c for c in self._choices if c[0] == word[0]]
        close = process.extract(word, choices, scorer=OSA.distance, score_cutoff=limit, limit=8)
        if not close:
            return None
        # fewest edits first; among equals, keep the first letter ("yelow" is yellow, not below)
        best = min(close, key=lambda m: (m[1], m[0][0] != word[0], m[0]))
        return best[0]
