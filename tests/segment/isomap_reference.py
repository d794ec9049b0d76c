#!/usr/bin/python3
"""Reference ISOMAP for tests/segment/isomap_reference_test.cc.

Usage: isomap_reference.py NEIGHBORS DIMS FRAMES_IN EMBEDDING_OUT [NEIGHBORS DIMS IN OUT ...]

Each FRAMES_IN is text, one frame per line (whitespace-separated values); the
matching EMBEDDING_OUT gets scikit-learn's Isomap(n_neighbors, n_components)
embedding in the same layout. Several jobs share one run, because importing
scikit-learn takes most of the time. Exit status 3 when numpy or scikit-learn
is missing (the test then skips).
"""
import sys
import warnings

try:
    import numpy as np
    from sklearn.manifold import Isomap
except ImportError as e:  # the caller turns this into a clear skip
    print(f"missing: {e}", file=sys.stderr)
    sys.exit(3)


def embed(neighbors, dims, frames_in, embedding_out):
    frames = np.loadtxt(frames_in, dtype=np.float64, ndmin=2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # disconnected graphs warn; they are part of the test
        embedding = Isomap(n_neighbors=neighbors, n_components=dims,
                           eigen_solver="dense", path_method="D").fit_transform(frames)
    np.savetxt(embedding_out, embedding, fmt="%.10g")


def main():
    args = sys.argv[1:]
    if not args or len(args) % 4:
        sys.exit(__doc__)
    for i in range(0, len(args), 4):
        embed(int(args[i]), int(args[i + 1]), args[i + 2], args[i + 3])


if __name__ == "__main__":
    main()
