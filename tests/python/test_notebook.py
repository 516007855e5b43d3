# SPDX-License-Identifier: Apache-2.0
"""examples/quickstart.ipynb executed headless, as a reader's Jupyter runs it: without PYTHONPATH
(the notebook finds the module in the repository's build/python), any error fails, and every cell
that draws a figure holds it as a PNG, the ride log's fit and margin among them."""

import json
import os
import subprocess
import sys

EXAMPLES = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "examples")


def module_dir():
    """The build's python/ directory, which ctest puts on PYTHONPATH (tests/CMakeLists.txt)."""
    for entry in os.environ.get("PYTHONPATH", "").split(os.pathsep):
        if os.path.isdir(os.path.join(entry, "amlfc")):
            return os.path.abspath(entry)
    raise AssertionError("no directory with the amlfc module on PYTHONPATH")


def execute(tmp_path):
    """Runs a copy of the notebook laid out as in a checkout: top/examples/ beside top/build/python."""
    top = tmp_path / "checkout"
    (top / "examples").mkdir(parents=True)
    (top / "build").mkdir()
    os.symlink(module_dir(), top / "build" / "python")
    source = top / "examples" / "quickstart.ipynb"
    source.write_bytes(open(os.path.join(EXAMPLES, "quickstart.ipynb"), "rb").read())
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "MPLBACKEND")}
    env.update(MPLCONFIGDIR=str(tmp_path / "mpl"), JUPYTER_PLATFORM_DIRS="1", HOME=str(tmp_path))
    out = tmp_path / "out"
    p = subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute",
                        "--ExecutePreprocessor.timeout=180", "--ExecutePreprocessor.kernel_name=python3",
                        "--output-dir", str(out), str(source)],
                       capture_output=True, text=True, env=env, cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-4000:]
    return top, json.load(open(out / "quickstart.ipynb"))


def test_quickstart_finds_the_module_and_draws_every_figure(tmp_path):
    top, nb = execute(tmp_path)
    code = [c for c in nb["cells"] if c["cell_type"] == "code"]
    # The first cell prints where the module came from: the checkout's build/python.
    first = "".join("".join(o.get("text", "")) for o in code[0]["outputs"] if o.get("output_type") == "stream")
    assert str(top / "build" / "python") in first, first
    drawing = [c for c in code if "plt.show()" in "".join(c["source"])]
    assert len(drawing) >= 5
    # The ride log's cell (docs/LOGS.md): a log fitted, its held-out replay and margin drawn.
    assert any("amlfc.log_fit(" in "".join(c["source"]) and "amlfc.log_margin(" in "".join(c["source"])
               for c in drawing)
    for c in drawing:
        pngs = [o for o in c["outputs"] if "image/png" in o.get("data", {})]
        assert len(pngs) >= 1, "".join(c["source"])[:200]
