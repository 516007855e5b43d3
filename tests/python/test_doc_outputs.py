# SPDX-License-Identifier: Apache-2.0
"""The command outputs the docs print (the blocks marked `<!-- output: ARGS -->`) are what the binary
prints now: tests/tools/doc_outputs.py reruns each command and compares it line by line."""

import os
import subprocess
import sys

from conftest import BINARY

TOOL = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "tools", "doc_outputs.py")


def test_every_command_output_printed_in_the_docs_is_what_the_command_prints():
    run = subprocess.run([sys.executable, TOOL, BINARY, "--check"], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert " 0 differ" in run.stdout and not run.stdout.startswith("0 command outputs"), run.stdout


def test_a_doc_block_that_drifts_is_named_with_its_file_and_line(tmp_path):
    # The tool against a fake binary whose output differs: it must fail and name the block.
    fake = tmp_path / "amlfc"
    fake.write_text("#!/bin/sh\necho 'not what the docs print'\n")
    fake.chmod(0o755)
    run = subprocess.run([sys.executable, TOOL, str(fake), "--check"], capture_output=True, text=True)
    assert run.returncode == 1, run.stdout
    assert "docs/RESULTS.md:" in run.stdout and "differ" in run.stdout
