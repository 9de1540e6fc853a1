"""The README's "From Python" section works as written."""
import pathlib
import re

import glare

README = pathlib.Path(__file__).resolve().parents[2] / "README.md"


def _section():
    text = README.read_text()
    start = text.index("## From Python")
    end = text.index("\n## ", start + 1)
    return text[start:end]


def test_install_is_one_command():
    blocks = re.findall(r"```sh\n(.*?)```", _section(), re.S)
    commands = [l.split("#")[0].strip() for b in blocks for l in b.splitlines() if l.strip()]
    assert commands == ["pip install ./python"]


def test_three_lines_compute_a_glare_image():
    (code,) = re.findall(r"```python\n(.*?)```", _section(), re.S)
    lines = [l for l in code.splitlines() if l.strip()]
    assert len(lines) == 3
    scope = {}
    exec(code, scope)
    img = scope["img"]
    assert isinstance(img, glare.Image)
    strong = [(round(p.w, 5), p.p) for p in img.peaks if p.relative > 0.1]
    assert strong == [(0.44675, 0), (0.90643, 3), (0.98728, 3)]
    # the numbers the section quotes are the ones computed
    for w, _ in strong:
        assert f"{w:.5f}" in _section()
