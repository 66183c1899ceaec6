"""The example of docs/python.md runs as written (the map it writes goes to
a temporary folder)."""

import os
import re

from conftest import ROOT


def test_the_docs_example_runs(tmp_path, capsys):
    text = (ROOT / "docs" / "python.md").read_text()
    (block,) = re.findall(r"```python\n(.*?)```", text, re.S)
    block = block.replace('"gdynia.exr"', repr(str(tmp_path / "gdynia.exr")))
    old = os.getcwd()
    os.chdir(ROOT)
    try:
        scope = {}
        exec(compile(block, "docs/python.md", "exec"), scope)
    finally:
        os.chdir(old)
    out = capsys.readouterr().out.splitlines()
    assert out[1] == "above_horizon"
    assert int(scope["s"].status[0]) == 0 and (scope["st"][scope["water"]] >= 0).all()
