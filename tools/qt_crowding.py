#!/usr/bin/env python3
"""Why exact QT is slow on a crowded node: the first round, seed by seed.

Exact QT (engine/pattern/qt_cluster.h) takes the largest greedy candidate of
every round. To prove which one that is, the fast driver grows each seed that
could still win until an upper bound on its size falls below the best exact
candidate. On a node whose segments crowd within about one diameter (a part
that barely moves) that proof costs nearly a whole growth per seed. This
script measures why, on the segments of one node (`segment_export DB NODE`,
whose '#' header carries the node's QT diameter):

  * density: the fraction of pairs within the diameter;
  * for sampled seeds, their greedy candidate's size, and after how many
    picks each loser's bound falls below the best sampled candidate: with
    the driver's bound (members + alive) and with a clique bound (members +
    the colours among the alive points, from one greedy colouring of the
    threshold graph in smallest-last order);
  * for seeds whose growths end in the same set, the size at which their
    member sets first coincide (from there the driver shares one growth);
  * the share of (step, alive point) visits at which a key changes, i.e.
    how little of each step's work changes the state.

It reimplements the greedy rule in float64 numpy over a full distance
matrix (O(n^2) memory: a few thousand segments), so sizes can differ from
the library's float32 run by ties; it is an analysis aid, not a reference.

Usage: tools/qt_crowding.py SEGMENTS.tsv [--seeds 20] [--limit 4000]
Needs python3-numpy.
"""
import argparse
import sys

import numpy as np


def read_segments(path, limit):
    diameter, rows = None, []
    with open(path) as f:
        for line in f:
            if line.startswith('#'):
                words = line.split()
                if 'diameter' in words:
                    diameter = float(words[words.index('diameter') + 1])
                continue
            rows.append([float(v) for v in line.rstrip('\n').split('\t')[1:]])
            if len(rows) == limit:
                break
    if diameter is None or not rows:
        sys.exit(f"qt_crowding: {path}: no '# ... diameter X' header or no segments")
    return np.array(rows), diameter


def smallest_last_colouring(adjacent):
    """Greedy colouring in reverse degeneracy order: colour classes are
    independent sets, so a clique holds at most one point of each colour."""
    n = len(adjacent)
    degree = adjacent.sum(1) - 1
    removed = np.zeros(n, bool)
    order = []
    for _ in range(n):
        v = int(np.argmin(np.where(removed, n + 1, degree)))
        order.append(v)
        removed[v] = True
        degree[adjacent[v] & ~removed] -= 1
    colour = -np.ones(n, int)
    for v in reversed(order):
        used = set(colour[adjacent[v] & (colour >= 0)].tolist())
        colour[v] = next(c for c in range(n) if c not in used)
    return colour


def grow(seed, d2, adjacent, colour, best=None):
    """The greedy candidate of `seed`: its members in pick order, the picks
    after which each bound first falls below `best`, and key-change counts."""
    key = d2[seed].copy()
    alive = adjacent[seed].copy()
    alive[seed] = False
    members = [seed]
    below_alive = below_colour = None
    visits = changes = 0
    while alive.any():
        if best is not None:
            if below_alive is None and len(members) + alive.sum() < best:
                below_alive = len(members)
            if below_colour is None and len(members) + len(np.unique(colour[alive])) < best:
                below_colour = len(members)
        pick = int(np.argmin(np.where(alive, key, np.inf)))  # lowest index on ties
        members.append(pick)
        alive[pick] = False
        new_key = np.maximum(key, d2[pick])
        visits += int(alive.sum())
        changes += int((alive & (new_key > key)).sum())
        alive &= adjacent[pick]
        key = new_key
    return members, below_alive, below_colour, visits, changes


def first_coincidence(a, b):
    """The first k at which the first k picks of a and of b are one set."""
    differ = set()
    for k, (p, q) in enumerate(zip(a, b), 1):
        differ ^= {p}
        differ ^= {q}
        if not differ:
            return k
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('segments')
    parser.add_argument('--seeds', type=int, default=20)
    parser.add_argument('--limit', type=int, default=4000)
    args = parser.parse_args()
    x, diameter = read_segments(args.segments, args.limit)
    n = len(x)
    sq = (x * x).sum(1)
    d2 = np.maximum(sq[:, None] + sq[None, :] - 2 * x @ x.T, 0.0)
    np.fill_diagonal(d2, 0.0)
    adjacent = d2 <= diameter * diameter
    print(f'{n} segments, diameter {diameter:.4f}, pairs within it {adjacent.mean():.3f}')
    colour = smallest_last_colouring(adjacent)
    seeds = np.random.default_rng(1).choice(n, min(args.seeds, n), replace=False)
    first = {int(s): grow(int(s), d2, adjacent, colour) for s in seeds}
    best = max(len(g[0]) for g in first.values())
    print(f'{colour.max() + 1} colours; best sampled candidate {best}')
    print('  seed  degree+1  colours  candidate  bound<best after picks: alive / colours')
    visits = changes = 0
    for s in seeds:
        members, below_alive, below_colour, v, c = grow(int(s), d2, adjacent, colour, best)
        visits, changes = visits + v, changes + c
        print(f'{s:6d} {adjacent[s].sum():9d} {len(np.unique(colour[adjacent[s]])):8d} '
              f'{len(members):10d}  {below_alive} / {below_colour}')
    print(f'keys changed at {changes / max(visits, 1):.1%} of {visits} (step, alive point) visits')
    by_set = {}
    for s, g in first.items():
        by_set.setdefault(frozenset(g[0]), []).append(s)
    for group in by_set.values():
        if len(group) < 2:
            continue
        lead = first[group[0]][0]
        meets = [first_coincidence(lead, first[s][0]) for s in group[1:]]
        print(f'{len(group)} seeds end in one set of {len(lead)}: their growths coincide '
              f'from sizes {sorted(meets)}')


if __name__ == '__main__':
    main()
