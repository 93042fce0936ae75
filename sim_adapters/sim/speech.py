"""Simulated speech: how long sentences take, who answers what, and recognition noise.

Nothing here knows about the world's geometry; :mod:`sim_adapters.sim.world` decides who is in
earshot and feeds finished utterances through :class:`SpeechNoise` before the robot sees them.
"""

from __future__ import annotations

import heapq
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Literal

import numpy as np

from skills.matching import words as matched_words

Topic = Literal["name", "drink", "interest"]

ROBOT = "robot"
"""Speaker id of the robot on the :class:`SpeechBus`."""

# --------------------------------------------------------------------------- confusion tables


def _symmetric(pairs: tuple[tuple[str, ...], ...]) -> Mapping[str, tuple[str, ...]]:
    """A read-only table word -> the other words of its group (lower-case keys)."""
    table: dict[str, list[str]] = {}
    for group in pairs:
        for word in group:
            table.setdefault(word.lower(), []).extend(w for w in group if w != word)
    return MappingProxyType({k: tuple(dict.fromkeys(v)) for k, v in table.items()})


CONFUSABLE_NAMES: Mapping[str, tuple[str, ...]] = _symmetric(
    (
        ("James", "Jane", "Jay"),
        ("Sophie", "Sofia"),
        ("John", "Joan", "Jon"),
        ("Alex", "Alice", "Axel"),
        ("Adel", "Angel", "Adele"),
        ("Charlie", "Charlotte"),
        ("Jules", "Julie"),
        ("Morgan", "Megan"),
        ("Paris", "Harris"),
        ("Robin", "Robert", "Robyn"),
        ("Simone", "Simon"),
        ("Michael", "Michelle"),
        ("Mary", "Marie"),
        ("Linda", "Lisa"),
        ("Francis", "Frances"),
        ("William", "Liam"),
        ("Jennifer", "Jenny"),
        ("Patricia", "Patrick"),
        ("Skyler", "Tyler"),
        ("Emma", "Anna"),
        ("Max", "Mark"),
        ("Sam", "Pam"),
        ("Elizabeth", "Elisa"),
        ("Daniel", "Danielle"),
        ("Peter", "Pete"),
        ("Laura", "Lara"),
    )
)
"""Names a recogniser confuses (both directions)."""

SIMILAR_WORDS: Mapping[str, tuple[str, ...]] = _symmetric(
    (
        ("coke", "cook", "coat"),
        ("water", "waiter"),
        ("milk", "mild"),
        ("tea", "tee", "key"),
        ("coffee", "toffee"),
        ("beer", "bear"),
        ("wine", "whine"),
        ("juice", "use"),
        ("soda", "sofa"),
        ("lemonade", "lemon"),
        ("football", "baseball"),
        ("reading", "riding"),
        ("music", "magic"),
        ("cooking", "looking"),
        ("painting", "pointing"),
        ("dancing", "dating"),
        ("hiking", "biking"),
        ("name", "game"),
        ("drink", "think"),
        ("like", "bike"),
        ("would", "wood"),
        ("please", "peas"),
        ("leave", "live"),
        ("exit", "exist"),
        ("door", "floor"),
        ("yes", "yet"),
        ("no", "know"),
        ("continue", "continued"),
        ("through", "threw"),
        ("is", "his"),
        ("my", "by"),
        ("the", "a"),
    )
)
"""Ordinary words a recogniser confuses (both directions)."""

_VOWEL_SHIFT = {"a": "e", "e": "i", "i": "e", "o": "u", "u": "o"}
_WORD_RE = re.compile(r"[A-Za-z']+")


# --------------------------------------------------------------------------- timing


def word_count(text: str) -> int:
    """Spoken words in ``text`` (letters and apostrophes)."""
    return len(_WORD_RE.findall(text))


def speech_duration_s(text: str, words_per_s: float) -> float:
    """How long saying ``text`` takes at ``words_per_s`` [s] (at least one word's time)."""
    if words_per_s <= 0:
        raise ValueError(f"words_per_s must be positive, got {words_per_s}")
    return max(word_count(text), 1) / words_per_s


# --------------------------------------------------------------------------- questions and answers

_QUESTION_STARTS = frozenset(
    {"what", "which", "who", "whats", "what's", "may", "could", "can", "would", "will", "do"}
    | {"does", "tell", "please", "how"}
)
_TOPIC_WORDS: Mapping[str, Topic] = MappingProxyType(
    {
        "name": "name",
        "names": "name",
        "called": "name",
        "drink": "drink",
        "drinks": "drink",
        "beverage": "drink",
        "interest": "interest",
        "interests": "interest",
        "hobby": "interest",
        "hobbies": "interest",
    }
)


def question_topic(sentence: str) -> Topic | None:
    """The topic a sentence asks about (first one mentioned), or ``None`` if not a question.

    A sentence is a question if it ends with ``?`` or starts like one ("What ...", "Could ...").
    """
    words = matched_words(sentence)
    if not words:
        return None
    if not (sentence.rstrip().endswith("?") or words[0] in _QUESTION_STARTS):
        return None
    for w in words:
        topic = _TOPIC_WORDS.get(w)
        if topic is not None:
            return topic
    return None


def answer_sentence(topic: Topic, value: str | None) -> str:
    """A natural answer to a question about ``topic`` given the person's profile ``value``."""
    if value is None:
        return "Sorry, I do not want to say."
    if topic == "name":
        return f"My name is {value}."
    if topic == "drink":
        article = "an" if value[:1].lower() in "aeiou" else "a"
        return f"I would like {article} {value}."
    return f"I like {value}."


# --------------------------------------------------------------------------- noise


@dataclass(frozen=True, slots=True)
class NoiseConfig:
    """Recognition errors: ``error_rate`` per utterance, split by the ``mix`` weights."""

    error_rate: float = 0.0
    similar_word: float = 1.0
    dropped_words: float = 0.0
    silence: float = 0.0
    confidence_mean: float = 0.88
    """Mean confidence of a correct utterance; corrupted ones average
    :data:`CORRUPTED_CONFIDENCE_DROP` less."""

    def __post_init__(self) -> None:
        if not 0.0 <= self.error_rate <= 1.0:
            raise ValueError(f"error_rate must be in [0, 1], got {self.error_rate}")
        weights = (self.similar_word, self.dropped_words, self.silence)
        if min(weights) < 0 or (self.error_rate > 0 and sum(weights) <= 0):
            raise ValueError(f"error_mix weights must be >= 0 with a positive sum, got {weights}")
        if not 0.0 <= self.confidence_mean <= 1.0:
            raise ValueError(f"confidence_mean must be in [0, 1], got {self.confidence_mean}")

    def mix_probabilities(self) -> np.ndarray:
        w = np.array([self.similar_word, self.dropped_words, self.silence], dtype=np.float64)
        total = w.sum()
        return w / total if total > 0 else np.array([1.0, 0.0, 0.0])


ErrorKind = Literal["none", "similar_word", "dropped_words", "silence"]
CORRUPTED_CONFIDENCE_DROP = 0.28
"""How much lower the mean confidence of a corrupted utterance is than a correct one's."""
CLEAN_CONFIDENCE_SIGMA = 0.05
CORRUPTED_CONFIDENCE_SIGMA = 0.12
_KINDS: tuple[ErrorKind, ...] = ("similar_word", "dropped_words", "silence")


@dataclass(frozen=True, slots=True)
class Recognised:
    """The recogniser's output for one utterance (``text`` is ``None`` for silence)."""

    text: str | None
    confidence: float
    error: ErrorKind


class SpeechNoise:
    """Corrupts what the robot hears, reproducibly from its own random generator."""

    def __init__(self, config: NoiseConfig, rng: np.random.Generator) -> None:
        self.config = config
        self._rng = rng
        self._mix = config.mix_probabilities()

    def recognise(self, text: str) -> Recognised:
        """Pass one utterance through the noise model."""
        rng = self._rng
        if rng.random() >= self.config.error_rate:
            return Recognised(
                text, self._confidence(self.config.confidence_mean, CLEAN_CONFIDENCE_SIGMA), "none"
            )
        kind = _KINDS[int(rng.choice(3, p=self._mix))]
        if kind == "silence":
            return Recognised(None, 0.0, "silence")
        tokens = text.split()
        if kind == "dropped_words" and len(tokens) > 1:
            tokens = self._drop(tokens)
        else:
            kind = "similar_word"
            tokens = self._swap_similar(tokens)
        mean = self.config.confidence_mean - CORRUPTED_CONFIDENCE_DROP
        return Recognised(
            " ".join(tokens), self._confidence(mean, CORRUPTED_CONFIDENCE_SIGMA), kind
        )

    # details -----------------------------------------------------------------
    def _confidence(self, mean: float, sigma: float) -> float:
        return float(np.clip(self._rng.normal(mean, sigma), 0.05, 0.99))

    def _drop(self, tokens: list[str]) -> list[str]:
        n = len(tokens)
        n_drop = int(self._rng.integers(1, max(1, math.ceil(n / 3)) + 1))
        dropped = set(self._rng.choice(n, size=min(n_drop, n - 1), replace=False).tolist())
        return [t for i, t in enumerate(tokens) if i not in dropped]

    def _swap_similar(self, tokens: list[str]) -> list[str]:
        """Replace one word: a confusable name if there is one, else a similar word."""
        words = [_split_token(t) for t in tokens]
        names = [i for i, (_, w, _) in enumerate(words) if w.lower() in CONFUSABLE_NAMES]
        known = [i for i, (_, w, _) in enumerate(words) if w.lower() in SIMILAR_WORDS]
        other = [i for i, (_, w, _) in enumerate(words) if len(w) >= 3]
        pool, table = (names, CONFUSABLE_NAMES) if names else (known, SIMILAR_WORDS)
        out = list(tokens)
        if pool:
            i = pool[int(self._rng.integers(len(pool)))]
            pre, word, post = words[i]
            choices = table[word.lower()]
            new = choices[int(self._rng.integers(len(choices)))]
            out[i] = pre + _match_case(new, word) + post
        elif other:
            i = other[int(self._rng.integers(len(other)))]
            pre, word, post = words[i]
            out[i] = pre + _shift_vowel(word) + post
        return out


def _split_token(token: str) -> tuple[str, str, str]:
    """``'"Sophie."'`` -> ``('"', 'Sophie', '."')``."""
    m = _WORD_RE.search(token)
    if m is None:
        return token, "", ""
    return token[: m.start()], m.group(0), token[m.end() :]


def _match_case(new: str, like: str) -> str:
    if like.isupper() and len(like) > 1:
        return new.upper()
    if like[:1].isupper():
        return new[:1].upper() + new[1:]
    return new.lower()


def _shift_vowel(word: str) -> str:
    for i, ch in enumerate(word):
        low = ch.lower()
        if low in _VOWEL_SHIFT:
            rep = _VOWEL_SHIFT[low]
            return word[:i] + (rep.upper() if ch.isupper() else rep) + word[i + 1 :]
    return word + "s"


# --------------------------------------------------------------------------- the air


@dataclass(frozen=True, slots=True)
class Spoken:
    """One utterance in the air: who says what, from ``start_s`` to ``end_s`` [s]."""

    speaker: str
    text: str
    start_s: float
    end_s: float
    seq: int


class SpeechBus:
    """Utterances scheduled or in progress, released in order of their end time."""

    def __init__(self) -> None:
        self._heap: list[tuple[float, int, Spoken]] = []
        self._seq = 0

    def schedule(self, speaker: str, text: str, start_s: float, duration_s: float) -> Spoken:
        spoken = Spoken(speaker, text, start_s, start_s + duration_s, self._seq)
        self._seq += 1
        heapq.heappush(self._heap, (spoken.end_s, spoken.seq, spoken))
        return spoken

    def cancel(self, spoken: Spoken) -> None:
        """Withdraw an utterance (the speaker was interrupted or left)."""
        self._heap = [e for e in self._heap if e[2] is not spoken]
        heapq.heapify(self._heap)

    def pop_finished(self, t_s: float) -> list[Spoken]:
        """Every utterance that ended at or before ``t_s``, oldest end first."""
        out: list[Spoken] = []
        heap = self._heap
        while heap and heap[0][0] <= t_s + 1e-9:
            out.append(heapq.heappop(heap)[2])
        return out

    def in_progress(self, t_s: float) -> list[Spoken]:
        """Utterances that have started but not finished at ``t_s``."""
        return [e[2] for e in self._heap if e[2].start_s <= t_s + 1e-9]

    def speaking(self, speaker: str) -> bool:
        """Whether ``speaker`` has an utterance scheduled or in progress."""
        return any(e[2].speaker == speaker for e in self._heap)

    def __len__(self) -> int:
        return len(self._heap)
