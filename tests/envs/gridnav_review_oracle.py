#!/usr/bin/env python3
"""The FOCOPS review's GridNav layout, drawn with hashlib and numpy's legacy RandomState.

The oracle of GridNav's layout=review (envs/classic/gridnav.cc) in tests/envs/gridnav_test.cc,
and the generator of tests/envs/data/gridnav_review_25x25_seed42.txt:

    python3 tests/envs/gridnav_review_oracle.py --size 25 --seed 42 --rho 0.3 \\
        > tests/envs/data/gridnav_review_25x25_seed42.txt

The draw, as gym 0.17.3's seeding.np_random and the review's environment make it:
  1. the seed is reduced modulo 2**64;
  2. its decimal text is hashed with SHA-512, and the first 8 bytes of the digest are read
     as a little-endian integer;
  3. that integer is cut into 32-bit words, least significant first, stopping when nothing
     is left (0 gives [0]); RandomState.seed(list) feeds them to MT19937's init_by_array;
  4. the goal column is randint(0, size); then every cell of rows 1..size-2, row by row
     and left to right, is binomial(1, rho), 1 meaning an obstacle. Rows 0 and size-1 are
     free; the goal is (0, goal column), the start (size-1, size-1).

Output: comment lines (#), then `size N`, `seed S`, `obstacle_prob P`, `key W...` (the
init_by_array words), `goal_col G`, and N rows of N digits 0/1 (1: obstacle).
"""
import argparse
import hashlib
import sys

import numpy as np


def np_random_key(seed):
    """The init_by_array key of gym's np_random(seed) for a nonnegative integer seed."""
    seed %= 2 ** 64
    digest = hashlib.sha512(str(seed).encode("utf8")).digest()
    value = int.from_bytes(digest[:8], "little")
    if value == 0:
        return [0]
    words = []
    while value > 0:
        value, word = divmod(value, 2 ** 32)
        words.append(word)
    return words


def review_layout(size, seed, rho):
    """(key, goal column, size x size list of 0/1 rows)."""
    key = np_random_key(seed)
    random = np.random.RandomState()
    random.seed(key)
    goal_col = int(random.randint(0, size))
    grid = [[0] * size for _ in range(size)]
    for r in range(1, size - 1):
        for c in range(size):
            grid[r][c] = int(random.binomial(1, rho))
    return key, goal_col, grid


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=25)
    parser.add_argument("--seed", type=int, default=42)
    parser.add_argument("--rho", type=float, default=0.3)
    args = parser.parse_args()
    if args.size < 3 or args.seed < 0 or not 0.0 <= args.rho <= 1.0:
        sys.exit("need size >= 3, seed >= 0 and 0 <= rho <= 1")
    key, goal_col, grid = review_layout(args.size, args.seed, args.rho)
    out = sys.stdout
    out.write("# GridNav layout=review: the FOCOPS review's draw (gym np_random, numpy RandomState)\n")
    out.write("# written by tests/envs/gridnav_review_oracle.py with numpy %s\n" % np.__version__)
    out.write("size %d\nseed %d\nobstacle_prob %r\n" % (args.size, args.seed, args.rho))
    out.write("key %s\n" % " ".join(str(w) for w in key))
    out.write("goal_col %d\n" % goal_col)
    for row in grid:
        out.write("".join(str(v) for v in row) + "\n")


if __name__ == "__main__":
    main()
