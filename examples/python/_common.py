"""What the examples share: the size (CRUSHLAB_EXAMPLE_SIZE=small or --small: the test suite's small
specimens) and where they write (the first argument that is not an option, or runs/python/<example>)."""
import os
import sys


def small():
    return os.environ.get("CRUSHLAB_EXAMPLE_SIZE") == "small" or "--small" in sys.argv[1:]


def out_dir(example):
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    path = args[0] if args else os.path.join("runs", "python", example)
    os.makedirs(path, exist_ok=True)
    return path
