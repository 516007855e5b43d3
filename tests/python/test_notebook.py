"""examples/quickstart.ipynb executed headless, as a user's Jupyter would: any error fails."""

import os
import subprocess
import sys

EXAMPLES = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "examples")


def test_quickstart_runs(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg", MPLCONFIGDIR=str(tmp_path / "mpl"), JUPYTER_PLATFORM_DIRS="1",
               HOME=str(tmp_path))
    p = subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute",
                        "--ExecutePreprocessor.timeout=120", "--ExecutePreprocessor.kernel_name=python3",
                        "--output-dir", str(tmp_path), os.path.join(EXAMPLES, "quickstart.ipynb")],
                       capture_output=True, text=True, env=env, cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-4000:]
    assert (tmp_path / "quickstart.ipynb").stat().st_size > 10000  # the outputs, figures included
