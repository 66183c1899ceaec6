"""The type stubs shipped in the wheel match the extension module: every
public name and every method or property on both sides."""

import ast
from pathlib import Path

import shorefix
import shorefix._shorefix as ext
from conftest import GDYNIA, SIGMA_TABLE


def stub_tree():
    path = Path(shorefix.__file__).parent / "_shorefix.pyi"
    assert (Path(shorefix.__file__).parent / "py.typed").is_file()
    return ast.parse(path.read_text())


def test_stubs_name_every_public_item():
    tree = stub_tree()
    names = set()
    classes = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        if isinstance(node, ast.ClassDef):
            classes[node.name] = {
                n.name if isinstance(n, ast.FunctionDef) else n.target.id
                for n in node.body
                if isinstance(n, ast.FunctionDef)
                or (isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name))
            }
    public = {n for n in dir(ext) if not n.startswith("_")} | {"__version__"}
    assert public == names
    for cls, members in classes.items():
        runtime = {n for n in dir(getattr(ext, cls)) if not n.startswith("_")}
        if cls in ("Located", "Sampled"):
            # Their arrays are looked up by __getattr__, the rest are real.
            assert runtime == {n for n in members if n in ("shape", "keys")}
            fields = {m for m in members if not m.startswith("_")} - {"shape", "keys"}
            if cls == "Located":
                cam = shorefix.Camera.from_toml(GDYNIA.read_text() + SIGMA_TABLE)
                assert set(cam.locate(960.0, 700.0).keys()) == fields
            else:
                assert {"status", "lat", "east", "footprint_cross"} <= fields
        else:
            assert runtime == {m for m in members if not m.startswith("_")}, cls


def test_docstrings_state_units():
    assert "degrees" in shorefix.Camera.locate.__doc__
    assert "metres" in shorefix.Camera.project.__doc__
    assert "pixels" in shorefix.Camera.calibrate.__doc__
    for f in (shorefix.Camera.from_file, shorefix.Lut.open, shorefix.write_lut, shorefix.status_name):
        assert f.__doc__ and len(f.__doc__) > 40
