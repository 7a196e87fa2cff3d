"""The README is a front page: short, with short paragraphs, and no timing tied to a day or a
machine's load (times come from the commands; docs/speed.md says how they were measured). Its figures
are held to what the commands print by the tests that run them: Table 4 by tests/tests/master.rs
(`master_reproduces_table4`), the fmpy example's line by test_examples.py, the physics command's line
by tools/tests/cli.rs."""

import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()
MAX_LINES = 150
MAX_PARAGRAPH_WORDS = 80


def paragraphs(text):
    """The prose blocks of `text`: code fences, tables and headings left out."""
    prose = re.sub(r"```.*?```", "", text, flags=re.S)
    for block in re.split(r"\n\s*\n", prose):
        block = block.strip()
        if block and not block.startswith(("|", "#")):
            yield block


def test_readme_is_at_most_150_lines():
    assert len(README.splitlines()) <= MAX_LINES


def test_no_readme_paragraph_is_over_80_words():
    long = [(len(p.split()), p[:60]) for p in paragraphs(README) if len(p.split()) > MAX_PARAGRAPH_WORDS]
    assert long == []


def test_the_paragraph_rule_sees_a_long_paragraph():
    assert len(list(paragraphs("# t\n\n" + "word " * 81 + "\n\n| a | b |\n"))) == 1


def test_readme_times_name_no_day_and_no_load():
    dated = re.findall(r"\b20\d\d-\d\d-\d\d\b|load average|machine ran", README)
    assert dated == []


def test_readme_opens_with_the_two_commands():
    fence = re.search(r"```sh\n(.*?)```", README, flags=re.S).group(1).splitlines()
    assert fence[0].startswith("scripts/install-build-deps.sh && cargo run --release -p mrf-tools -- reproduce")
    assert fence[1].startswith("./test.sh")
    assert (ROOT / ".ci" / "run").read_text().strip().endswith("exec ./test.sh")


def test_the_dask_driver_installs_without_the_test_stack():
    """docs/sweeps.md's install of the Dask driver (the only way once given was the whole test
    setup) takes the binding's own requirements, which hold its build tool and Dask and nothing of the
    tests."""
    sweeps = (ROOT / "docs" / "sweeps.md").read_text()
    install = sweeps[sweeps.index("**Installing the driver**"):]
    command = re.search(r"```sh\n(.*?)```", install, flags=re.S).group(1)
    assert "pip install -r mrf-py/requirements-dask.txt" in command
    assert "maturin build --release -m mrf-py/Cargo.toml" in command
    wanted = [line.split("==")[0] for line in (ROOT / "mrf-py" / "requirements-dask.txt").read_text().splitlines()
              if line.strip() and not line.startswith("#")]
    assert wanted == ["maturin", "dask[distributed]"]
