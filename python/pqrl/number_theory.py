"""Number theory of the DLP tasks, with Python ints of any size."""

from __future__ import annotations

from . import _pqrl

__all__ = ["isprime", "prime", "generator", "dlog", "label", "sample_concept"]


def isprime(n):
    """Whether n is prime (BPSW: a strong base-2 test and a strong Lucas test)."""
    return _pqrl.isprime(int(n))


def prime(bits, safe=False, smooth=None, seed=0, factorization=False):
    """A random prime of exactly `bits` bits drawn from seed `seed` (as ``pqrl prime``).

    ``safe=True``: p = 2q + 1 with q prime; ``smooth=B``: every prime factor of p - 1 below B.
    With ``factorization=True`` returns (p, [(q, e), ...] of p - 1, or None for a plain prime).
    """
    p, f = _pqrl.prime(int(bits), bool(safe), None if smooth is None else int(smooth), int(seed))
    return (p, f) if factorization else p


def generator(p, seed=None):
    """The smallest generator of Z_p^* (or, with a seed, a uniformly random one); factors p-1."""
    return _pqrl.generator(int(p), None if seed is None else int(seed))


def dlog(p, g, x, method="auto", seed=0):
    """log_g(x) in Z_p^*: method 'auto', 'bsgs', 'rho' or 'pohlig-hellman' (as ``pqrl dlog``)."""
    return _pqrl.dlog(int(p), int(g), int(x), method, int(seed))


def label(p, g, s, x):
    """f_s(x): +1 if log_g(x) lies in [s, s + (p-3)/2] (mod p-1), else -1 (as ``pqrl label``)."""
    return _pqrl.label(int(p), int(g), int(s), int(x))


def sample_concept(p, g, s, count, seed=0):
    """`count` points of the concept sampler: (xs, labels) with x = g^y for uniform y, the way
    the DLP environments draw states (the logs are not returned)."""
    xs, labels, _ = _pqrl.sample_labelled_points(int(p), int(g), int(s), int(count), int(seed))
    return xs, labels
