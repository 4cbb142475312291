"""What the FE plot scripts share: the command line, the case file stored in a run, saving.

Used by plot_fe_*.py (run with /usr/bin/python3: h5py, numpy, matplotlib).
"""
import argparse
import json
import os
import re


def parse_args(doc):
    """`script run.h5 [--out DIR]`."""
    ap = argparse.ArgumentParser(description=doc)
    ap.add_argument("h5")
    ap.add_argument("--out", default=".")
    return ap.parse_args()


def case_json(f):
    """The case file stored in /meta of an open run file, as a dict (comments removed)."""
    text = f["/meta"].attrs["case_text"]
    text = text.decode() if isinstance(text, bytes) else text
    return json.loads(re.sub(r"//[^\n]*", "", text))


def save(fig, out, name):
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, name)
    fig.savefig(path, dpi=120)
    return path
