#!/usr/bin/python3
"""Reference ISOMAP for tests/segment/isomap_reference_test.cc.

Usage: isomap_reference.py FRAMES_IN EMBEDDING_OUT NEIGHBORS DIMS

FRAMES_IN is text, one frame per line (whitespace-separated values). Writes
scikit-learn's Isomap(n_neighbors, n_components) embedding in the same layout.
Exit status 3 when numpy or scikit-learn is missing (the test then skips).
"""
import sys
import warnings

try:
    import numpy as np
    from sklearn.manifold import Isomap
except ImportError as e:  # the caller turns this into a clear skip
    print(f"missing: {e}", file=sys.stderr)
    sys.exit(3)


def main():
    frames_in, embedding_out, neighbors, dims = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    frames = np.loadtxt(frames_in, dtype=np.float64, ndmin=2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # disconnected graphs warn; they are part of the test
        embedding = Isomap(n_neighbors=neighbors, n_components=dims,
                           eigen_solver="dense", path_method="D").fit_transform(frames)
    np.savetxt(embedding_out, embedding, fmt="%.10g")


if __name__ == "__main__":
    main()
