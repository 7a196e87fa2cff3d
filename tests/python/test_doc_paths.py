"""The pages that tell where code lives (ARCHITECTURE.md, docs/layout.md, the README) name only paths that
exist: a path in backticks is a tracked file or folder, or the end of one (`api/fmi3.rs` inside
fmu-export/src). Built outputs (target/, out/) are left out. ARCHITECTURE.md once cited
model-description/src/xml.rs and mrf-bearing/src/rotor.rs, neither of which existed."""

import pathlib
import re
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAGES = ["ARCHITECTURE.md", "docs/layout.md", "README.md"]
PATH = re.compile(r"`([A-Za-z0-9_.-]+(?:/[A-Za-z0-9_.-]+)*(?:\.(?:rs|py|md|toml|sh|txt|json|mo)|/))`")
BUILT = ("target/", "out/", ".venv/", "~/")


def tracked():
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True,
                           check=True).stdout.split()
    folders = {str(pathlib.PurePosixPath(f).parent) + "/" for f in files}
    for folder in list(folders):
        parts = folder.rstrip("/").split("/")
        folders.update("/".join(parts[:i]) + "/" for i in range(1, len(parts)))
    return set(files) | folders


def named_paths(page):
    for path in PATH.findall((ROOT / page).read_text()):
        path = path.removeprefix("./")
        if "/" in path.rstrip("/") or path.endswith("/"):
            if not path.startswith(BUILT) and not re.fullmatch(r"[0-9.]+/", path):
                yield path


def exists(path, paths):
    return path in paths or any(p.endswith("/" + path) for p in paths)


def test_every_path_the_pages_name_exists():
    paths = tracked()
    missing = [f"{page}: {path}" for page in PAGES for path in named_paths(page) if not exists(path, paths)]
    assert missing == []


def test_a_path_that_does_not_exist_is_seen():
    paths = tracked()
    assert not exists("model-description/src/xml.rs", paths)
    assert not exists("mrf-bearing/src/rotor.rs", paths)
    assert exists("api/fmi3.rs", paths) and exists("modelDescription/src/xml.rs", paths)
