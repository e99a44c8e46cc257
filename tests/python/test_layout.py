"""examples/ in LAMMPS' layout, studies out of it (issue 13, item 3).

Every examples/<scene>/ holds an in.* deck, a short README (< 6 KB), a dated
reference log (log.<DDMonYY>.*) and its data file or a generator (or a deck that builds
its discs itself); no
results/ directory or per-seed JSON remains there.  Every studies/<name>/ has a
README that names its regenerate command and exactly one results file.
"""
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted(p for p in (ROOT / "examples").iterdir() if p.is_dir())
STUDIES = sorted(p for p in (ROOT / "studies").iterdir() if p.is_dir()) if (ROOT / "studies").is_dir() else []
DATED_LOG = re.compile(r"^log\.\d{1,2}[A-Z][a-z]{2}\d{2}\..+")
# scenes whose study material has not been moved out yet (README still a lab notebook,
# or no dated LAMMPS log of the deck): the layout test fails there, strictly
PENDING = {}


def _scene(p):
    marks = [pytest.mark.xfail(strict=True, reason=PENDING[p.name])] if p.name in PENDING else []
    return pytest.param(p, id=p.name, marks=marks)


@pytest.mark.parametrize("ex", [_scene(p) for p in EXAMPLES])
def test_example_layout(ex):
    files = [f.name for f in ex.iterdir() if f.is_file()]
    assert any(f.startswith("in.") for f in files), "no in.* deck"
    readme = ex / "README.md"
    assert readme.is_file() and readme.stat().st_size < 6 * 1024, "README missing or over 6 KB"
    assert any(DATED_LOG.match(f) for f in files), "no dated reference log log.<DDMonYY>.*"
    data = [f for f in files if f.startswith("data.") or f.endswith(".data")]
    gens = [f for f in files if re.match(r"(make_|gen).*\.py$", f)]
    reads = any("read_data" in (ex / f).read_text() for f in files if f.startswith("in."))
    assert data or gens or not reads, "the deck reads a data file, but neither it nor a generator is here"
    assert not (ex / "results").exists(), "results/ belongs in studies/"


def test_no_results_in_examples():
    assert not list((ROOT / "examples").glob("*/results"))
    per_seed = [p for p in (ROOT / "examples").rglob("*.json") if re.search(r"_s\d+", p.stem)]
    assert not per_seed, per_seed


@pytest.mark.parametrize("st", STUDIES, ids=[p.name for p in STUDIES])
def test_study_layout(st):
    readme = (st / "README.md").read_text()
    scripts = [f.name for f in st.glob("*.py")]
    assert scripts and any(f"python {s}" in readme for s in scripts), "README names no regenerate command"
    assert "Regenerate" in readme
    results = [f.name for f in st.iterdir() if f.is_file() and f.stem == "results"]
    assert len(results) == 1, results


def test_studies_exist():
    assert {p.name for p in STUDIES} >= {"creep-glen", "slab-nye"}


# examples whose outputs are checked statically below (the glacier's are run and
# checked by test_example_outputs.py)
CLEAN = ("slope", "moduli")


def example_outputs(ex):
    """Names an example writes when run as its README says: the generators'
    --out/--params defaults, the decks' dump files (``${tag}`` etc. replaced by a
    value) and LAMMPS' log.lammps."""
    out = {"log.lammps"}
    for gen in ex.glob("make_*.py"):
        out |= set(re.findall(r'add_argument\("--(?:out|params)", default="([^"]+)"',
                              gen.read_text()))
    for deck in ex.glob("in.*"):
        for name in re.findall(r"\bdump\s+\S+\s+\S+\s+\S+\s+\S+\s+(\S+)", deck.read_text()):
            out.add(re.sub(r"\$\{\w+\}|\$\w", "40", name))
    return sorted(out)


@pytest.mark.parametrize("name", CLEAN)
def test_example_outputs_are_ignored(name):
    """Running the example leaves `git status` clean: everything it writes is
    ignored by git and none of it is tracked."""
    import shutil
    import subprocess

    ex = ROOT / "examples" / name
    out = [str((ex / f).relative_to(ROOT)) for f in example_outputs(ex)]
    assert len(out) >= 3, out
    if shutil.which("git") is None or subprocess.run(
            ["git", "-C", str(ROOT), "rev-parse", "--git-dir"], capture_output=True).returncode:
        pytest.skip("not a git checkout")
    p = subprocess.run(["git", "-C", str(ROOT), "check-ignore", "--no-index", *out],
                       capture_output=True, text=True)
    assert set(p.stdout.split()) == set(out), sorted(set(out) - set(p.stdout.split()))
    tracked = subprocess.run(["git", "-C", str(ROOT), "ls-files", "--", *out],
                             capture_output=True, text=True).stdout.split()
    assert not tracked, tracked
