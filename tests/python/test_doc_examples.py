"""The examples of the doc pages run (issue 13): they must not drift from the code.

LAMMPS blocks: every fenced block without a language (or ``lammps``) under an
"Examples" heading of a doc/*.md page, and any other fenced block marked with
an HTML comment on the line(s) just above it:

    <!-- doc-test: skip REASON -->      not run (the reason is reported)
    <!-- doc-test: preamble NAME -->    run after the prepared system NAME (PREAMBLES)

A block that reads or creates its own box (``read_data``, ``create_box``) runs
as it is; any other block runs after the preamble "lattice" (a small lattice
of 36 discs joined by beams along the Delaunay edges of icedem.lattice, in
``data.lattice`` of the working folder).  Each block is followed by ``run 2``
so that settings only checked at init (and the first steps) are exercised.
A block fails the test when lmp exits with an error.

Python: ``python`` blocks run unless marked skip; the command-line block of
doc/python.md (``preamble cli``) runs each ``icedem`` command on a small dump,
with its optional [...] parts left out; the functions listed in doc/python.md
exist with the parameter names given there.
"""

import inspect
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from icedem_testlib import deck_header, run_lmp, write_data

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "doc"

DIRECTIVE = re.compile(r"<!--\s*doc-test:\s*(\w+)\s*(.*?)\s*-->")

# Directives for blocks whose page cannot carry them.  Key: (page, index of the block
# among the page's fenced blocks).
EXTERNAL_DIRECTIVES = {}


@dataclass
class Block:
    page: str
    index: int        # among the page's fenced blocks
    line: int         # 1-based line of the opening fence
    lang: str
    section: str      # last heading above it
    text: str
    directive: tuple  # (word, argument) or None

    @property
    def id(self):
        return f"{self.page}:{self.line}"


def doc_blocks(page):
    lines = page.read_text().splitlines()
    blocks, section, k = [], "", 0
    while k < len(lines):
        line = lines[k]
        h = re.match(r"#+\s+(.*)", line)
        if h:
            section = h.group(1).strip()
        m = re.match(r"^(\s*)```\s*([\w+-]*)\s*$", line)
        if not m:
            k += 1
            continue
        start, indent, lang = k, m.group(1), m.group(2).lower()
        body = []
        k += 1
        while k < len(lines) and not lines[k].strip().startswith("```"):
            body.append(lines[k][len(indent):] if lines[k].startswith(indent) else lines[k])
            k += 1
        k += 1
        directive = None
        j = start - 1
        while j >= 0 and not lines[j].strip():
            j -= 1
        if j >= 0:
            d = DIRECTIVE.search(lines[j])
            if d:
                directive = (d.group(1), d.group(2))
        idx = len(blocks)
        directive = EXTERNAL_DIRECTIVES.get((page.name, idx), directive)
        blocks.append(Block(page.name, idx, start + 1, lang, section, "\n".join(body) + "\n",
                            directive))
    return blocks


ALL_BLOCKS = [b for p in sorted(DOC.glob("*.md")) for b in doc_blocks(p)]


def is_lammps(b):
    if b.lang not in ("", "lammps"):
        return False
    return b.section.lower() == "examples" or b.directive is not None


LAMMPS_BLOCKS = [b for b in ALL_BLOCKS if is_lammps(b)]
PYTHON_BLOCKS = [b for b in ALL_BLOCKS if b.lang == "python"]


def _params(b):
    if b.directive and b.directive[0] == "skip":
        return pytest.param(b, id=b.id, marks=pytest.mark.skip(reason=b.directive[1] or "skip"))
    return pytest.param(b, id=b.id)


# ---- the prepared small systems -------------------------------------------------------

def make_lattice(path):
    """data.lattice: 12 x 3 discs (radius ~0.3 m) in x in (-3.3, 3.3), y in (0.4, 1.5), between
    the walls of the fix icedem/wall examples; beams along the Delaunay edges with
    d <= 1.2 (r1 + r2) (icedem.lattice.delaunay_beams); 2 atom types (every 5th disc type 2),
    2 bond types, room for 10 beams per disc."""
    from icedem.lattice import delaunay_beams

    rng = np.random.default_rng(13)
    a, h = 0.6, 0.6 * np.sqrt(3) / 2
    x = np.array([[-3.3 + (i + 0.5 * (j % 2)) * a, 0.4 + j * h]
                  for j in range(3) for i in range(12)])
    x += rng.uniform(-0.01, 0.01, x.shape)
    r = 0.3 * (1 + rng.uniform(-0.05, 0.05, len(x)))
    beams = delaunay_beams(x, r, 1.2)
    pairs = getattr(beams, "pairs", beams)
    bonds = [(int(i) + 1, int(j) + 1) for i, j in np.asarray(pairs)]
    assert len(bonds) > 60
    types = np.where(np.arange(len(x)) % 5 == 4, 2, 1)
    write_data(path, x, r, bonds=bonds, box=(-4.5, 4.5, -1.5, 3.5), types=types,
               nbondtypes=2, extra_bonds=10, extra_special=40, density=917.0)


PREAMBLES = {
    "lattice": deck_header(boundary="f f p", cutoff=3.0) + """read_data data.lattice
group ice type 1
set group all density/disc 917.0
pair_style icedem/contact
pair_coeff * * 1.0e9 3.0e4
bond_style icedem/beam
bond_coeff * 1.0e9 2.5e8 3.0e4 50.0 1.0e6
fix 1 all icedem/nve
timestep 1.0e-6
""",
}


@pytest.fixture(scope="module")
def lattice_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("doclattice")
    make_lattice(d / "data.lattice")
    return d


def _workdir(tmp_path, lattice_dir):
    (tmp_path / "data.lattice").write_bytes((lattice_dir / "data.lattice").read_bytes())
    return tmp_path


# ---- LAMMPS blocks ---------------------------------------------------------------------

def test_blocks_found():
    """The extraction finds the examples (so that a parser change cannot silently run none)."""
    pages = {b.page for b in LAMMPS_BLOCKS}
    commands = [p.name for p in DOC.glob("*.md")
                if re.match(r"# .*icedem/.* command", p.read_text().splitlines()[0])]
    assert len(commands) >= 11    # one page per style (icedem/write_beams, read_beams are gone)
    assert set(commands) <= pages, set(commands) - pages    # every command page has examples
    assert len(LAMMPS_BLOCKS) >= 14


def lammps_deck(b):
    standalone = re.search(r"^\s*(read_data|create_box|read_restart)\b", b.text, re.M)
    name = b.directive[1] if b.directive and b.directive[0] == "preamble" else "lattice"
    pre = "" if standalone and not (b.directive and b.directive[0] == "preamble") \
        else PREAMBLES[name]
    return pre + f"# ---- {b.id}\n" + b.text + "\nrun 2\n"


@pytest.mark.parametrize("block", [_params(b) for b in LAMMPS_BLOCKS])
def test_lammps_example(block, tmp_path, lattice_dir):
    work = _workdir(tmp_path, lattice_dir)
    rc, out = run_lmp(lammps_deck(block), work, check=False, timeout=120)
    err = [line for line in out.splitlines() if line.startswith("ERROR")]
    assert rc == 0 and not err, (f"{block.id} ({block.section}) fails:\n"
                                 + "\n".join(err or out.splitlines()[-20:]))
    assert "Total wall time" in out


def test_a_bad_example_fails(tmp_path, lattice_dir):
    """The check is real: the old dtcrit block (compute dtc defined twice) fails."""
    bad = Block("x.md", 0, 1, "", "Examples",
                "compute dtc all icedem/dtcrit\ncompute dtc all icedem/dtcrit safety 0.5\n", None)
    rc, out = run_lmp(lammps_deck(bad), _workdir(tmp_path, lattice_dir), check=False)
    assert rc != 0 and "ERROR" in out


def test_directive_parsing(tmp_path):
    page = tmp_path / "p.md"
    page.write_text("## Examples\n\n```\nrun 0\n```\n\n<!-- doc-test: skip too slow -->\n"
                    "```\nrun 1\n```\n\n## Description\n\n<!-- doc-test: preamble lattice -->\n"
                    "\n```\nrun 2\n```\n\n```\nnot lammps\n```\n")
    bl = doc_blocks(page)
    assert [b.directive for b in bl] == [None, ("skip", "too slow"), ("preamble", "lattice"),
                                         None]
    assert [is_lammps(b) for b in bl] == [True, True, True, False]


# ---- Python --------------------------------------------------------------------------

@pytest.mark.parametrize("block", [_params(b) for b in PYTHON_BLOCKS])
def test_python_example(block, tmp_path):
    p = subprocess.run([sys.executable, "-c", block.text], cwd=tmp_path, capture_output=True,
                       text=True, timeout=60)
    assert p.returncode == 0, f"{block.id} fails:\n{p.stderr[-3000:]}"


CLI_BLOCKS = [b for b in ALL_BLOCKS if b.directive == ("preamble", "cli")]


def test_cli_block(tmp_path, lattice_dir):
    """doc/python.md's command-line block, on a 3-frame dump of the small lattice."""
    assert len(CLI_BLOCKS) == 1
    work = _workdir(tmp_path, lattice_dir)
    run_lmp(PREAMBLES["lattice"] + """velocity all set 0.01 0.0 0.0
compute frag all icedem/fragments
dump 1 all custom 1 ice.dump id type x y vx vy radius c_frag
run 2
""", work)
    icedem = str(Path(sys.executable).with_name("icedem"))
    ran = 0
    for line in CLI_BLOCKS[0].text.splitlines():
        line = line.split("#")[0]
        line = re.sub(r"\[[^\]]*\]", " ", line).strip()     # optional parts left out
        if not line:
            continue
        args = shlex.split(line)
        assert args[0] == "icedem"
        p = subprocess.run([icedem] + args[1:], cwd=work, capture_output=True, text=True,
                           timeout=60)
        assert p.returncode == 0, f"{line}:\n{p.stdout[-2000:]}{p.stderr[-2000:]}"
        ran += 1
    assert ran >= 6


def documented_functions():
    """(module, function, positional names, keyword names) of the '- `name(args)`' items of
    doc/python.md (the first parenthesis of the code span)."""
    out, module = [], None
    for line in (DOC / "python.md").read_text().splitlines():
        m = re.match(r"###\s+`(icedem\.\w+)`", line)
        if m:
            module = m.group(1)
            continue
        if line.startswith("## "):
            module = None
        m = re.match(r"-\s+`(\w+)\(([^()]*)\)", line)
        if module and m:
            pos, kw = [], []
            for p in re.split(r",\s*", m.group(2)):
                p = p.strip().strip("[]").strip()
                name = re.match(r"(\w+)\s*(=)?", p)
                if name:
                    (kw if name.group(2) else pos).append(name.group(1))
            out.append((module, m.group(1), pos, kw))
    return out


def test_python_md_signatures():
    """The functions doc/python.md lists exist; the positional parameters it names are the
    code's first parameters (same names, same order), its keywords are parameters of the code."""
    import importlib

    funcs = documented_functions()
    assert len(funcs) >= 15
    bad = []
    for module, name, pos, kw in funcs:
        mod = importlib.import_module(module)
        obj = getattr(mod, name, None)
        if obj is None:
            bad.append(f"{module}.{name} missing")
            continue
        sig = list(inspect.signature(obj).parameters)
        if sig[:len(pos)] != pos or not set(kw) <= set(sig):
            bad.append(f"{module}.{name}({', '.join(pos + [k + '=' for k in kw])}) "
                       f"vs the code's ({', '.join(sig)})")
    assert not bad, "\n".join(bad)


def test_submodules_are_attributes():
    """`import icedem; icedem.runtime.lammps()` as doc/python.md and the README write it."""
    code = "import icedem; print(icedem.runtime.lammps, icedem.plot.plot_lattice, icedem.io)"
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    import icedem
    with pytest.raises(AttributeError):
        icedem.no_such_module
