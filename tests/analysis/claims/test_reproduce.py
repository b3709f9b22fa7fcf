"""`hybridkit reproduce`: the quick run's files and schema, a broken preset under --strict,
bad ledgers refused before any run, --compare, and an interrupted run resumed to the same
claims.json."""

import json
import math
import re
from pathlib import Path

import jsonschema
import pytest

import analysis.cli._reproduction as reproduction
import analysis.gains
from analysis.claims import KINDS, document_name, load_ledger, select
from analysis.claims._catalogue import ANY, ITEM, TEMPLATES
from analysis.cli import main
from analysis.cli._reproduction import plan
from analysis.cli.reproduce import CLAIMS_SCHEMA_PATH
from analysis.scenarios import load_reading

SCHEMA = json.loads(CLAIMS_SCHEMA_PATH.read_text())
SUMMARY = re.compile(r"^reproduced (\d+) of (\d+) claims \((\d+) not checkable\)$", re.MULTILINE)

#: A ledger of two cheap presets: the bouncing ball and two gain tables.
LEDGER = """
[[claim]]
id = "C-1.gains"
chapter = "C"
where = "Table C-1"
quote = "have to satisfy the conditions described in Appendix C-1"
section = "tolerances-and-bands"
predicate = { kind = "holds", flag = "tableC-1:all_hold", thesis = true }

[[claim]]
id = "C-2.margin"
chapter = "C"
where = "Table C-2"
quote = "k_obs <= omega_i / G_obs"
section = "tolerances-and-bands"
predicate = { kind = "holds", flag = "tableC-2:conditions/C-2.1/holds", thesis = true }

[[claim]]
id = "3-0.jumps"
chapter = "3"
where = "HyEQ's example"
quote = "30 jump times"
section = "tolerances-and-bands"
predicate = { kind = "value", of = "bouncing-ball:summary/n_jumps", thesis = 30, absolute = 0.5 }
"""


def _strict_json(path: Path):
    """Decoded JSON, refusing NaN and infinities (JSON has neither)."""

    def refuse(constant):
        raise ValueError(f"{path.name} holds {constant}")

    return json.loads(path.read_text(encoding="utf-8"), parse_constant=refuse)


def _numbers(value):
    if isinstance(value, dict):
        for v in value.values():
            yield from _numbers(v)
    elif isinstance(value, list):
        for v in value:
            yield from _numbers(v)
    elif isinstance(value, float):
        yield value


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    """One ``reproduce --quick`` for the module: its folder and what it printed."""
    import contextlib
    import io

    out = tmp_path_factory.mktemp("quick") / "out"
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        status = main(["reproduce", "--quick", "--out", str(out), "--quiet"])
    assert status == 0
    return out, printed.getvalue()


def test_quick_writes_every_file_and_its_claims_json_validates(quick):
    out, printed = quick
    record = _strict_json(out / "report" / "claims.json")
    jsonschema.validate(record, SCHEMA)
    assert sorted(p.name for p in (out / "report").iterdir()) == [
        "claims.json", "manifest.json", "report.html", "report.md"
    ]  # fmt: skip
    wanted = select(load_ledger(), quick=True)
    assert [c["id"] for c in record["claims"]] == [c.id for c in wanted]
    for name, entry in record["presets"].items():
        assert entry["ran"], entry["error"]
        folder = out / entry["folder"]
        assert (folder / "manifest.json").is_file() and (folder / "job.json").is_file()
        assert (folder / document_name(name)).is_file()
    for claim in record["claims"]:
        assert claim["status"] in ("reproduced", "not reproduced", "not checkable")
        assert claim["reason"].endswith(claim["section"]) and "\n" not in claim["reason"]
    assert all(math.isfinite(x) for x in _numbers(record))
    counts = record["summary"]
    line = SUMMARY.search(printed)
    assert line and line.group(0) == counts["line"]
    assert (int(line.group(1)), int(line.group(2)), int(line.group(3))) == (
        counts["reproduced"], counts["claims"], counts["not_checkable"]
    )  # fmt: skip
    assert sum(counts[k] for k in ("reproduced", "not_reproduced", "not_checkable")) == len(
        record["claims"]
    )


def test_the_html_report_stands_alone_with_a_table_per_chapter_and_its_figures_inline(quick):
    out, _ = quick
    page = (out / "report" / "report.html").read_text(encoding="utf-8")
    record = _strict_json(out / "report" / "claims.json")
    chapters = {c["chapter"] for c in record["claims"]}
    assert page.count("<table>") == len(chapters)
    sources = re.findall(r'src="([^"]*)"', page)
    assert sources and all(s.startswith("data:image/png;base64,") for s in sources)
    assert not re.findall(r'(?:href|src)="https?:', page)  # nothing fetched from elsewhere
    for claim in record["claims"]:
        assert claim["id"] in page
    markdown = (out / "report" / "report.md").read_text(encoding="utf-8")
    for target in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", markdown):
        assert (out / "report" / target).resolve().is_file()


def test_every_document_has_what_its_family_s_template_says(quick):
    """The catalogue that validates a ledger at load time matches what the presets write:
    every key of a template is in the real document of a preset of that family."""
    out, _ = quick
    record = _strict_json(out / "report" / "claims.json")
    seen = set()

    def walk(template, document, where):
        for key, below in template.items():
            if key == ANY:
                continue
            if key == ITEM:
                assert isinstance(document, list) and document, where
                if below is not None:
                    walk(below, document[0], f"{where}/0")
                continue
            assert key in document, f"{where}/{key}"
            if below is not None and document[key] is not None:
                walk(below, document[key], f"{where}/{key}")

    for name in record["presets"]:
        family = KINDS[name]
        document = _strict_json(out / "presets" / name / document_name(name))
        walk(TEMPLATES[family], document, name)
        seen.add(family)
    assert {"seeking", "avoidance", "formation", "gains"} <= seen


def _ledger(tmp_path, text=LEDGER):
    path = tmp_path / "ledger.toml"
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_a_broken_gain_table_is_not_reproduced_and_strict_exits_1(tmp_path, monkeypatch, capsys):
    """Table C-1 with k_z ten times too large fails C-1.2a: its claim is not reproduced; the
    run still exits 0 without --strict and 1 with it."""
    genuine = analysis.gains.load_parameters

    def broken(source):
        parameters = genuine(source)
        return parameters.with_overrides(["k_z=10"]) if source == "tableC-1" else parameters

    ledger = _ledger(tmp_path)
    only = ["--only", "C-1.gains", "--quiet", "--ledger", ledger]
    assert main(["reproduce", *only, "--out", str(tmp_path / "a"), "--strict"]) == 0
    assert "reproduced 1 of 1 claims" in capsys.readouterr().out
    monkeypatch.setattr(analysis.gains, "load_parameters", broken)
    assert main(["reproduce", *only, "--out", str(tmp_path / "b")]) == 0
    assert main(["reproduce", *only, "--out", str(tmp_path / "c"), "--strict"]) == 1
    [claim] = _strict_json(tmp_path / "c" / "report" / "claims.json")["claims"]
    assert claim["status"] == "not reproduced" and claim["measured"] is False
    assert "reproduced 0 of 1 claims" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (LEDGER.replace('quote = "30 jump times"\n', ""), "claim 3-0.jumps: missing field quote"),
        (
            LEDGER.replace("tableC-2:", "tableC-9:"),
            "claim C-2.margin: predicate: no preset is named 'tableC-9'",
        ),
        (
            LEDGER.replace("summary/n_jumps", "summary/n_bounces"),
            "claim 3-0.jumps: predicate: bouncing-ball's metrics.json has no summary/n_bounces",
        ),
    ],
)
def test_a_bad_ledger_is_bad_input_and_nothing_is_written(tmp_path, capsys, text, message):
    out = tmp_path / "out"
    assert main(["reproduce", "--ledger", _ledger(tmp_path, text), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("hybridkit reproduce: error: ") and message in err
    assert not out.exists()


def test_only_a_name_that_is_neither_chapter_nor_claim_is_bad_input(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["reproduce", "--only", "B-3.traped", "--out", str(out)]) == 2
    assert "did you mean 'B-3.trapped'" in capsys.readouterr().err
    assert not out.exists()


def test_compare_lists_the_claims_that_changed_status(tmp_path, quick, capsys):
    out, _ = quick
    record = _strict_json(out / "report" / "claims.json")
    changed = json.loads(json.dumps(record))
    first = changed["claims"][0]
    first["status"] = "not checkable" if first["status"] != "not checkable" else "reproduced"
    (tmp_path / "b.json").write_text(json.dumps(changed))
    a = str(out / "report" / "claims.json")
    assert main(["reproduce", "--compare", a, str(tmp_path / "b.json")]) == 0
    printed = capsys.readouterr().out
    assert first["id"] in printed and printed.count("\n") == 5
    assert main(["reproduce", "--compare", a, a]) == 0
    assert "no claim changed status" in capsys.readouterr().out
    (tmp_path / "bad.json").write_text('{"claims": 3}')
    assert main(["reproduce", "--compare", a, str(tmp_path / "bad.json")]) == 2
    assert "not a claims.json" in capsys.readouterr().err
    assert main(["reproduce", "--compare", a, a, "--quick"]) == 2
    assert "--compare runs nothing and takes no --quick" in capsys.readouterr().err


def test_an_interrupted_reproduction_resumed_writes_the_uninterrupted_claims_json(
    tmp_path, monkeypatch, capsys
):
    """Ctrl-C during the third preset: the first two are kept; --resume runs only the third
    and writes the same claims.json as a run that was never interrupted."""
    ledger = _ledger(tmp_path)
    args = ["reproduce", "--ledger", ledger, "--quiet"]
    assert main([*args, "--out", str(tmp_path / "whole")]) == 0
    genuine = reproduction.Job.files

    def interrupted(self, command, progress):
        if self.preset == "bouncing-ball":
            raise KeyboardInterrupt
        return genuine(self, command, progress)

    monkeypatch.setattr(reproduction.Job, "files", interrupted)
    out = tmp_path / "resumed"
    assert main([*args, "--out", str(out)]) == 130
    assert sorted(p.name for p in (out / "presets").iterdir() if not p.name.startswith(".")) == [
        "tableC-1", "tableC-2"
    ]  # fmt: skip
    assert not (out / "report").exists()
    monkeypatch.undo()
    capsys.readouterr()
    assert main([*args, "--out", str(out), "--resume"]) == 0
    assert "ran 1 of 3 presets" in capsys.readouterr().out
    whole = (tmp_path / "whole" / "report" / "claims.json").read_bytes()
    assert (out / "report" / "claims.json").read_bytes() == whole


def test_a_folder_holding_other_files_is_refused_before_any_run(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    assert main(["reproduce", "--quick", "--out", str(out)]) == 2
    assert "holds files that are not a reproduction (notes.txt)" in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]


@pytest.mark.slow
def test_a_reproduction_killed_with_sigkill_and_resumed_writes_the_same_claims_json(tmp_path):
    """SIGKILL (no cleanup at all) once the gain tables' folders are written and while the
    formation preset runs: --resume runs only that preset, and claims.json is the one an
    uninterrupted run writes."""
    import os
    import signal
    import subprocess
    import sys
    import time

    root = Path(__file__).resolve().parents[3]
    gains, _, _ = LEDGER.rpartition("[[claim]]")
    ledger = gains + (
        '[[claim]]\nid = "C-3.ise-first-higher"\nchapter = "C"\nwhere = "Figure C-3"\n'
        'quote = "a significantly higher ISE"\nsection = "tolerances-and-bands"\n'
        'predicate = { kind = "ratio", left = "figC-3:runs/0/followers/0/ise", '
        'right = "figC-3:runs/0/followers/1/ise", band = [1.5, inf] }\n'
    )
    ledger = ledger.replace("[[claim]]\n", "[[claim]]\nquick = true\n")
    args = ["reproduce", "--ledger", _ledger(tmp_path, ledger), "--quick", "--quiet"]
    env = {**os.environ, "PYTHONPATH": str(root)}
    out = tmp_path / "killed"
    process = subprocess.Popen(
        [sys.executable, "-m", "analysis.cli", *args, "--out", str(out)],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    deadline = time.monotonic() + 300
    while not (out / "presets" / "tableC-2" / "manifest.json").exists():
        assert process.poll() is None and time.monotonic() < deadline
        time.sleep(0.01)
    process.send_signal(signal.SIGKILL)
    process.wait()
    assert not (out / "report").exists()  # killed before the end
    resumed = subprocess.run(
        [sys.executable, "-m", "analysis.cli", *args, "--out", str(out), "--resume"],
        env=env, capture_output=True, text=True, check=True,
    )  # fmt: skip
    assert "ran 1 of 3 presets" in resumed.stdout
    assert main([*args, "--out", str(tmp_path / "whole")]) == 0
    whole = (tmp_path / "whole" / "report" / "claims.json").read_bytes()
    assert (out / "report" / "claims.json").read_bytes() == whole


def test_resume_keeps_an_intact_preset_and_reruns_a_damaged_or_different_one(tmp_path, capsys):
    args = ["reproduce", "--ledger", _ledger(tmp_path), "--only", "C-1.gains", "--quiet"]
    out = tmp_path / "out"
    assert main([*args, "--out", str(out)]) == 0
    assert main([*args, "--out", str(out), "--resume"]) == 0
    assert "ran 0 of 1 presets" in capsys.readouterr().out
    gains = out / "presets" / "tableC-1" / "gains.json"
    edited = gains.read_bytes().replace(b'"all_hold": true', b'"all_hold": false')
    gains.write_bytes(edited)
    # its SHA-256 no longer matches: a file edited since hybridkit wrote it is never
    # replaced, the resume refused before any work, naming it
    assert main([*args, "--out", str(out), "--resume"]) == 2
    assert "gains.json (changed since hybridkit wrote it)" in capsys.readouterr().err
    assert gains.read_bytes() == edited
    gains.unlink()  # moved out: the preset is run again
    assert main([*args, "--out", str(out), "--resume"]) == 0
    assert "ran 1 of 1 presets" in capsys.readouterr().out
    assert _strict_json(gains)["all_hold"] is True
    job = out / "presets" / "tableC-1" / "job.json"
    record = _strict_json(job)
    assert record["options"] == {} and record["hybridkit"]
    assert main([*args, "--out", str(out), "--resume", "--quick"]) == 2  # no quick claim
    assert main([*args, "--out", str(out)]) == 0  # without --resume: run again
    assert "ran 1 of 1 presets" in capsys.readouterr().out


def test_two_workers_write_the_same_claims_json_as_one(tmp_path):
    """The presets run in forked processes (longest first) give the files one process gives."""
    args = ["reproduce", "--ledger", _ledger(tmp_path), "--quiet"]
    assert main([*args, "--out", str(tmp_path / "one")]) == 0
    assert main([*args, "--out", str(tmp_path / "two"), "--workers", "2"]) == 0
    one, two = (tmp_path / name / "report" / "claims.json" for name in ("one", "two"))
    assert one.read_bytes() == two.read_bytes()
    for preset in ("tableC-1", "tableC-2", "bouncing-ball"):
        a, b = (
            _strict_json(tmp_path / run / "presets" / preset / document_name(preset))
            for run in ("one", "two")
        )
        for document in (a, b):
            document.pop("provenance", None)  # it records the command line, which differs
        assert a == b


def test_reading_is_passed_to_the_thesis_presets_and_recorded():
    profile = load_reading("printed")
    jobs = plan(["figB-3", "fig6-1", "fig3-7", "tableC-1", "bouncing-ball"], KINDS, True, profile)
    assert [j.reading for j in jobs] == [profile, profile, profile, None, None]
    assert jobs[0].run_options().profile == profile  # what the scenario runs under
    assert jobs[0].record()["reading"] == profile.record()  # job.json: another profile reruns
    assert plan(["figB-3"], KINDS, True)[0].record()["reading"] is None


def test_the_reading_is_in_claims_json(tmp_path):
    args = ["reproduce", "--ledger", _ledger(tmp_path), "--only", "3-0.jumps", "--quiet"]
    out = tmp_path / "out"
    assert main([*args, "--out", str(out), "--reading", "printed"]) == 0
    record = _strict_json(out / "report" / "claims.json")
    jsonschema.validate(record, SCHEMA)
    assert record["options"]["reading"] == "printed"


def test_an_unknown_reading_is_refused_before_any_work(tmp_path, capsys):
    out = tmp_path / "out"
    args = ["reproduce", "--ledger", _ledger(tmp_path), "--out", str(out), "--quiet"]
    assert main([*args, "--reading", "calibratd"]) == 2
    assert "did you mean 'calibrated'" in capsys.readouterr().err
    assert not out.exists()
