"""Execute a notebook headless, as a reader would (a fresh kernel of this interpreter's
environment, every cell in order), and check that it drew its figures: a cell that raises
fails the run, and so does a notebook with fewer PNG figures than it says it makes (the
`"figures"` number in its metadata under `ep`). Needs nbclient, nbformat and ipykernel
(scripts/python-tests.sh installs them).

    python scripts/run-notebook.py examples/python/tour.ipynb [--out EXECUTED.ipynb]
"""

import argparse
import pathlib
import sys

import nbformat
from nbclient import NotebookClient


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("notebook", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, help="write the executed notebook here")
    args = parser.parse_args()
    nb = nbformat.read(args.notebook, as_version=4)
    client = NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(args.notebook.parent)}})
    client.execute()
    figures = sum(
        1
        for cell in nb.cells
        if cell.cell_type == "code"
        for out in cell.get("outputs", [])
        if "image/png" in out.get("data", {})
    )
    wanted = nb.metadata.get("ep", {}).get("figures", 1)
    if args.out:
        nbformat.write(nb, args.out)
    if figures < wanted:
        sys.exit(f"{args.notebook}: {figures} figures drawn, {wanted} expected")
    print(f"{args.notebook}: {len(nb.cells)} cells executed, {figures} figures drawn")


if __name__ == "__main__":
    main()
