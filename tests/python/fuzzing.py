"""Mutation fuzzing helpers shared by test_fuzz_inputs.py (the bounded, seeded run of `make test`) and `make fuzz`
(the same tests with CABLENAV_FUZZ_SCALE examples per test multiplied and a fresh seed).

A mutation works on the lines of a valid input: delete / duplicate / swap lines, replace a value or one token of
a value with a nasty token, insert a line, truncate, insert a character. Every reader must then end in one of two
ways: it accepts the input (and its output holds no NaN), or it raises cablenav.InputError whose message is one
line starting with the file name. Any other exception, a crash or a hang fails: every input runs under a
faulthandler watchdog that ends the process (with the Python stack) if one input takes longer than WATCHDOG_S.
"""

from __future__ import annotations

import contextlib
import faulthandler
import math
import os
import sys
from typing import Callable, List, Sequence

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

import cablenav

#: examples per test are multiplied by this (make fuzz: 20)
SCALE = max(1, int(os.environ.get("CABLENAV_FUZZ_SCALE", "1")))
#: `make fuzz` sets a fresh seed (printed); `make test` runs derandomized (the same inputs every time)
SEED = os.environ.get("CABLENAV_FUZZ_SEED")
#: seconds one input may take before the watchdog ends the process: a hang, not a speed test
WATCHDOG_S = 60.0

NASTY = (
    "",
    " ",
    "0",
    "-0",
    "1",
    "-1",
    "0.5",
    "3.14159",
    "1e-320",
    "1e308",
    "1e309",
    "-1e309",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "0x1p3",
    "1e10",
    "-1e10",
    "4294967296",
    "18446744073709551616",
    "-2147483649",
    "1e300",
    "abc",
    "1,2",
    "1 2",
    "1 2 3",
    "1 2 3 4 5 6",
    "1 2 3 4 5 6 7",
    "0 0 0",
    "[",
    "]",
    "[x]",
    "=",
    "==",
    ";",
    "#",
    ",",
    "\t",
    "\u00e9",
    "\u2212" "1",
    "\x00",
    "\x7f",
    "true",
    "yes",
    "free",
    "slice",
    "sphere",
    "zyz",
    "x y z",
    "phi theta sigma",
    "x y z phi theta sigma",
    "full",
    "reduced",
)


def fuzz_settings(examples: int):
    """Hypothesis settings for one fuzz test: `examples` inputs (times SCALE), no deadline (the watchdog bounds
    each input), no example database, derandomized unless CABLENAV_FUZZ_SEED is set."""
    return settings(
        max_examples=examples * SCALE,
        deadline=None,
        database=None,
        derandomize=SEED is None,
        suppress_health_check=list(HealthCheck),
        print_blob=True,
    )


def nasty_token():
    return st.one_of(st.sampled_from(NASTY), st.text(max_size=12))


def mutation():
    """One edit of a list of lines (indices are taken modulo the current length)."""
    i = st.integers(0, 10**6)
    return st.one_of(
        st.tuples(st.just("delete"), i),
        st.tuples(st.just("dup"), i),
        st.tuples(st.just("swap"), i, i),
        st.tuples(st.just("value"), i, nasty_token()),
        st.tuples(st.just("token"), i, i, nasty_token()),
        st.tuples(st.just("field"), i, i, nasty_token()),
        st.tuples(st.just("insert"), i, st.one_of(st.sampled_from(NASTY), st.text(max_size=30))),
        st.tuples(st.just("truncate"), i),
        st.tuples(st.just("char"), i, i, st.characters()),
    )


def mutations(max_size: int = 4):
    return st.lists(mutation(), min_size=1, max_size=max_size)


def apply(lines: Sequence[str], edits) -> str:
    """Apply the edits to a copy of `lines`; the result as text (newline-terminated lines)."""
    out: List[str] = list(lines)
    for e in edits:
        op = e[0]
        if not out:
            out = [""]
        k = e[1] % len(out)
        if op == "delete":
            del out[k]
        elif op == "dup":
            out.insert(k, out[k])
        elif op == "swap":
            j = e[2] % len(out)
            out[k], out[j] = out[j], out[k]
        elif op == "value":  # "key = value": a new value (or, without '=', the whole line)
            key, eq, _ = out[k].partition("=")
            out[k] = f"{key}= {e[2]}" if eq else e[2]
        elif op == "token":  # one whitespace-separated token of the value
            key, eq, value = out[k].partition("=")
            toks = value.split()
            if toks:
                toks[e[2] % len(toks)] = e[3]
            out[k] = f"{key}= {' '.join(toks)}" if eq else " ".join(toks)
        elif op == "field":  # one comma-separated field of a CSV line
            fields = out[k].split(",")
            fields[e[2] % len(fields)] = e[3]
            out[k] = ",".join(fields)
        elif op == "insert":
            out.insert(k, e[2])
        elif op == "truncate":  # cut the text at a character
            text = "\n".join(out)
            text = text[: e[1] % (len(text) + 1)]
            out = text.split("\n")
        elif op == "char":
            s = out[k]
            j = e[2] % (len(s) + 1)
            out[k] = s[:j] + e[3] + s[j:]
    return "\n".join(out) + "\n"


@contextlib.contextmanager
def watchdog(what: str):
    """End the process with a stack dump if the body runs longer than WATCHDOG_S (a hang in C++ included)."""
    faulthandler.dump_traceback_later(WATCHDOG_S, exit=True, file=sys.__stderr__)
    try:
        yield
    finally:
        faulthandler.cancel_dump_traceback_later()


def check_input_error(e: BaseException, file: str, text: str = "") -> None:
    """An InputError of a reader: one line, starting with the file's name, saying something after it."""
    assert isinstance(e, cablenav.InputError), (type(e), e, text)
    msg = str(e)
    assert "\n" not in msg and "\r" not in msg, (msg, text)
    assert msg.startswith(f"{file}: ") and len(msg) > len(file) + 2, (msg, text)


def outcome(fn: Callable, file: str, text: str = ""):
    """Run one reader on one input: its result if accepted, None after a well-formed InputError. Anything else
    (another exception type, a message on several lines or not naming the file) fails the test."""
    with watchdog(file):
        try:
            return fn()
        except cablenav.InputError as e:
            check_input_error(e, file, text)
            return None


def all_finite(values) -> bool:
    import numpy as np

    a = np.asarray(values, dtype=float)
    return bool(np.isfinite(a).all())


def no_nan(values) -> bool:
    import numpy as np

    a = np.asarray(values, dtype=float)
    return not bool(np.isnan(a).any())


def is_finite_number(v) -> bool:
    return isinstance(v, float) and math.isfinite(v)
