"""The ``ehd`` command run in-process for the tests: ``run_cli(capsys, *args) -> (code, stdout, stderr)``."""

from __future__ import annotations


def run_cli(capsys, *args):
    from ehdcollide.cli import main

    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err
