"""Number theory with Python ints of any size, against brute force and the CLI."""

import pytest

import pqrl


def brute_isprime(n):
    return n >= 2 and all(n % d for d in range(2, int(n**0.5) + 1))


def test_isprime_matches_trial_division_and_big_known_values():
    assert [n for n in range(2000) if pqrl.isprime(n)] == [n for n in range(2000) if brute_isprime(n)]
    assert pqrl.isprime(2**521 - 1) and not pqrl.isprime(2**523 - 1)
    assert not pqrl.isprime(3317044064679887385961981)  # strong pseudoprime to 13 bases
    assert not pqrl.isprime(-7)


@pytest.mark.parametrize("kwargs,flag", [({}, []), ({"safe": True}, ["--safe"]), ({"smooth": 1 << 12}, ["--smooth", 1 << 12])])
def test_prime_equals_the_cli(cli, kwargs, flag):
    p = pqrl.prime(96, seed=7, **kwargs)
    assert p == int(cli("prime", "--bits", 96, "--seed", 7, *flag))
    assert p.bit_length() == 96 and pqrl.isprime(p)
    if kwargs.get("safe"):
        assert pqrl.isprime((p - 1) // 2)
    if "smooth" in kwargs:
        _, factors = pqrl.prime(96, seed=7, factorization=True, **kwargs)
        product = 1
        for q, e in factors:
            assert q < kwargs["smooth"] and pqrl.isprime(q)
            product *= q**e
        assert product == p - 1


def test_generator_and_dlog_with_large_ints():
    p = pqrl.prime(200, smooth=1 << 16, seed=3)
    g = pqrl.generator(p)
    x = pow(g, 123456789123456789123456789, p)
    y = pqrl.dlog(p, g, x)
    assert pow(g, y, p) == x and y == 123456789123456789123456789 % (p - 1)
    small = 1000003
    g = pqrl.generator(small)
    assert len({pow(g, k, small) for k in range(small - 1)}) == small - 1
    for method in ("bsgs", "rho", "pohlig-hellman", "auto"):
        assert pqrl.dlog(small, g, 424242, method=method) == next(k for k in range(small) if pow(g, k, small) == 424242)
    with pytest.raises(ValueError):
        pqrl.dlog(small, g, 5, method="magic")


def test_label_is_the_interval_concept(cli):
    p = 1019
    g = pqrl.generator(p)
    s = 100
    half = (p - 3) // 2
    for x in range(1, p):
        y = pqrl.dlog(p, g, x)
        want = 1 if (y - s) % (p - 1) <= half else -1
        assert pqrl.label(p, g, s, x) == want
    assert int(cli("label", "--p", p, "--g", g, "--s", s, "--x", 77)) == pqrl.label(p, g, s, 77)


def test_concept_sampler_is_seeded_and_labels_correctly():
    p = pqrl.prime(40, safe=True, seed=1)
    g, s = pqrl.generator(p), 12345
    xs, labels = pqrl.sample_concept(p, g, s, 50, seed=4)
    assert (xs, labels) == pqrl.sample_concept(p, g, s, 50, seed=4)
    assert xs != pqrl.sample_concept(p, g, s, 50, seed=5)[0]
    assert all(1 <= x < p and pqrl.label(p, g, s, x) == lab for x, lab in zip(xs, labels))
