"""A results folder's manifest is untrusted input: it never gets a file deleted that
hybridkit did not write, inside the folder or outside it.

The manifests here are written by hand (not by :class:`analysis.output.OutputFolder`),
so the expected verdicts come from the rule of :mod:`analysis._manifest`, not from
the code under test.
"""

import contextlib
import errno
import hashlib
import json
import os
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import analysis.output
from analysis._manifest import inventory
from analysis.cli import main
from analysis.output import OutputFolder, OutputLocationError, check_location

NEW = {"metrics.json": b'{"new": true}\n', "figure.png": b"\x89PNG new"}


def _entry(data: bytes) -> dict:
    return {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}


def _manifest(folder: Path, files: dict) -> None:
    (folder / "manifest.json").write_text(json.dumps({"files": files}))


def _tree(root: Path) -> dict[str, bytes | str]:
    """Every entry under ``root`` (not following links): a file's bytes, a link's target."""
    found: dict[str, bytes | str] = {}
    for path in sorted(root.rglob("*")):
        name = str(path.relative_to(root))
        if path.is_symlink():
            found[name] = f"-> {os.readlink(path)}"
        elif path.is_file():
            found[name] = path.read_bytes()
        else:
            found[name] = "folder"
    return found


def _commit(out: Path) -> list[str]:
    with OutputFolder(check_location(out), ["test"]) as folder:
        folder.commit(NEW)
    return folder.notes


def _written(out: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in out.iterdir()}


@pytest.fixture
def out(tmp_path):
    folder = tmp_path / "out"
    folder.mkdir()
    return folder


@pytest.mark.parametrize("entry", ["../victim.txt", "ABSOLUTE", "sub/x", "..", "."])
def test_a_manifest_entry_with_a_path_is_refused_and_deletes_nothing(tmp_path, out, entry):
    victim = tmp_path / "victim.txt"
    victim.write_bytes(b"the user's")
    (out / "sub").mkdir()
    (out / "sub" / "x").write_bytes(b"the user's")
    name = str(victim) if entry == "ABSOLUTE" else entry
    _manifest(out, {name: _entry(b"the user's")})
    before = _tree(tmp_path)
    with pytest.raises(OutputLocationError, match="not a plain file name"):
        _commit(out)
    assert _tree(tmp_path) == before


def test_the_reported_traversal_through_the_command_line_keeps_the_victim(tmp_path, capsys):
    """Regression: an entry ``../victim.txt`` got that file deleted by the next run."""
    out = tmp_path / "out"
    args = ["run", "bouncing-ball", "--quiet", "--out", str(out)]
    assert main(args) == 0
    manifest = json.loads((out / "manifest.json").read_text())
    victim = tmp_path / "victim.txt"
    victim.write_bytes(b"precious")
    manifest["files"]["../victim.txt"] = _entry(b"precious")
    (out / "manifest.json").write_text(json.dumps(manifest))
    before = _tree(tmp_path)
    assert main(args) == 2
    assert "'../victim.txt' is not a plain file name" in capsys.readouterr().err
    assert _tree(tmp_path) == before


def test_an_entry_naming_a_folder_is_refused_before_the_swap(tmp_path, out):
    (out / "plots").mkdir()
    _manifest(out, {"plots": _entry(b"")})
    with pytest.raises(OutputLocationError, match=r"plots \(a folder\)"):
        _commit(out)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_a_user_file_named_with_a_wrong_digest_is_kept(out):
    (out / "mine.txt").write_bytes(b"the user's")
    _manifest(out, {"mine.txt": {"bytes": 10, "sha256": "0" * 64}})
    with pytest.raises(OutputLocationError, match="changed since hybridkit wrote it"):
        _commit(out)
    assert (out / "mine.txt").read_bytes() == b"the user's"


def test_a_user_edited_metrics_file_is_not_replaced_silently(out, capsys):
    """Regression: an edited ``metrics.json`` was replaced without a word."""
    assert _commit(out) == []
    (out / "metrics.json").write_bytes(b'{"my notes": 1}\n')
    with pytest.raises(OutputLocationError, match=r"metrics.json \(changed since hybridkit"):
        _commit(out)
    assert (out / "metrics.json").read_bytes() == b'{"my notes": 1}\n'


def test_a_link_listed_with_its_targets_digest_is_kept(tmp_path, out):
    target = tmp_path / "target.txt"
    target.write_bytes(b"the user's")
    (out / "link.txt").symlink_to(target)
    _manifest(out, {"link.txt": _entry(b"the user's")})
    with pytest.raises(OutputLocationError, match=r"link.txt \(a link\)"):
        _commit(out)
    assert target.read_bytes() == b"the user's" and (out / "link.txt").is_symlink()


def test_a_superseded_set_keeps_what_does_not_verify_and_says_so_in_one_line(tmp_path, out):
    assert _commit(out) == []
    stale = tmp_path / ".out.previous-0001"
    stale.mkdir()
    (stale / "ours.txt").write_bytes(b"ours")
    (stale / "edited.txt").write_bytes(b"edited")
    _manifest(stale, {"ours.txt": _entry(b"ours"), "edited.txt": _entry(b"original")})
    notes = _commit(out)
    assert notes == [
        f"kept 1 file hybridkit did not write in {stale}: edited.txt (changed since "
        "hybridkit wrote it)"
    ]
    assert sorted(p.name for p in stale.iterdir()) == ["edited.txt"]
    assert (stale / "edited.txt").read_bytes() == b"edited"


def test_a_link_named_like_a_superseded_set_is_left_alone(tmp_path, out):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "ours.txt").write_bytes(b"ours")
    _manifest(elsewhere, {"ours.txt": _entry(b"ours")})
    (tmp_path / ".out.previous-0001").symlink_to(elsewhere)
    before = _tree(elsewhere)
    _commit(out)
    assert _tree(elsewhere) == before


def _unrenamable(monkeypatch, folder: Path, code: int) -> None:
    """``folder`` behaves as a mount point: renaming it fails with ``code``."""
    real = os.rename

    def rename(source, destination):
        if Path(source) == folder:
            raise OSError(code, os.strerror(code))
        return real(source, destination)

    monkeypatch.setattr(analysis.output.os, "rename", rename)


@pytest.mark.parametrize("code", [errno.EBUSY, errno.EXDEV])
def test_a_folder_that_cannot_be_renamed_gets_its_files_replaced_one_by_one(
    tmp_path, out, monkeypatch, code
):
    """Regression: ``--out`` at a mount point failed with "Device or resource busy"."""
    _unrenamable(monkeypatch, out, code)
    with OutputFolder(check_location(out), ["test"]) as folder:
        folder.commit({"metrics.json": b"old", "old-figure.png": b"old figure"})
    notes = _commit(out)
    assert "cannot be renamed" in notes[0]
    written = _written(out)
    assert sorted(written) == ["figure.png", "manifest.json", "metrics.json"]
    assert {k: written[k] for k in NEW} == NEW
    listed = json.loads(written["manifest.json"])["files"]
    assert listed == {name: _entry(data) for name, data in NEW.items()}
    assert sorted(p.name for p in tmp_path.iterdir()) == [".out.lock", "out"]


def test_a_crash_while_replacing_files_one_by_one_leaves_every_file_verifiable(out):
    """Between the pending manifest and the final one, each file matches one of them."""
    (out / "metrics.json").write_bytes(b"new")
    (out / "old.png").write_bytes(b"old")
    _manifest(out, {"metrics.json": _entry(b"old"), "old.png": _entry(b"old")})
    (out / ".manifest.pending.json").write_text(
        json.dumps({"files": {"metrics.json": _entry(b"new")}})
    )
    found = inventory(out)
    assert found.kept == ()
    assert found.ours == {"metrics.json", "old.png", "manifest.json", ".manifest.pending.json"}


# --- the property: random manifests never get a foreign file deleted ---------------------

_NAMES = ("a.txt", "b.png", "metrics.json", "sub", "link")
_PATHS = ("../victim.txt", "ABSOLUTE", "sub/a.txt", "..", ".", "", "manifest.json")
_KINDS = ("right", "wrong size", "wrong digest", "malformed")
#: For each name: whether the folder holds it, and its manifest entry's kind (None: unlisted).
_entries = st.dictionaries(
    st.sampled_from(_NAMES), st.tuples(st.booleans(), st.none() | st.sampled_from(_KINDS))
)
_path_entries = st.just(()) | st.lists(st.sampled_from(_PATHS), min_size=1, max_size=2)


def _record(kind: str, data: bytes):
    if kind == "malformed":
        return {"bytes": "many"}
    record = _entry(data)
    if kind == "wrong size":
        record["bytes"] += 1
    if kind == "wrong digest":
        record["sha256"] = hashlib.sha256(data + b"x").hexdigest()
    return record


def _populate(held: Path, victim: Path, names) -> dict[str, bytes]:
    content = {}
    for name in names:
        if name == "sub":
            (held / "sub").mkdir()
            (held / "sub" / "a.txt").write_bytes(b"in sub")
        elif name == "link":
            (held / "link").symlink_to(victim)
        else:
            content[name] = f"user {name}".encode()
            (held / name).write_bytes(content[name])
    return content


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(entries=_entries, paths=_path_entries, beside=st.booleans())
def test_no_manifest_gets_a_file_hybridkit_did_not_write_deleted(entries, paths, beside):
    """Random entries (traversal, absolute, links, folders, wrong sizes and digests), in
    the folder's manifest or in a superseded set's beside it: after a run, every file not
    written by hybridkit is byte-identical, and nothing outside the folder changed."""
    with tempfile.TemporaryDirectory() as root:
        root = Path(root)
        victim = root / "victim.txt"
        victim.write_bytes(b"victim")
        out = root / "out"
        out.mkdir()
        held = root / ".out.previous-0001" if beside else out
        held.mkdir(exist_ok=True)
        content = _populate(held, victim, [n for n, (present, _) in entries.items() if present])
        files = {
            name: _record(kind, content.get(name, b"victim"))
            for name, (_, kind) in entries.items()
            if kind is not None
        }
        files.update({str(victim) if p == "ABSOLUTE" else p: _entry(b"victim") for p in paths})
        _manifest(held, files)
        # what the rule lets go: plain files matching their entry in a valid manifest
        valid = not paths and all(kind != "malformed" for _, kind in entries.values())
        deletable = {"manifest.json"} if valid else set()
        if valid:
            deletable |= {n for n, (_, kind) in entries.items() if kind == "right" and n in content}
        before = _tree(root)
        with contextlib.suppress(OutputLocationError):
            _commit(out)
        after = _tree(root)
        for path, data in before.items():
            parts = Path(path).parts
            hybridkits = len(parts) == 2 and parts[0] == held.name and parts[1] in deletable
            if not hybridkits and data != "folder":  # an emptied folder may go
                assert after.get(path) == data, path
