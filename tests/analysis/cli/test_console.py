"""The ``hybridkit`` console script (``analysis._console``): Ctrl-C while the command
line loads ends it with status 130 and one line, as during the work."""

import builtins
import subprocess
import sys
from pathlib import Path

import analysis.cli
from analysis import _console
from hybrid import validate

ROOT = Path(__file__).resolve().parents[3]


def test_the_console_script_is_the_guarded_entry():
    pyproject = validate.parse_toml((ROOT / "pyproject.toml").read_text(), "pyproject.toml")
    scripts = pyproject["project"]["scripts"]
    assert scripts == {"hybridkit": "analysis._console:main"}
    assert _console.EXIT_INTERRUPTED == analysis.cli.EXIT_INTERRUPTED


def test_ctrl_c_while_the_command_line_loads_is_one_line_and_status_130(monkeypatch, capsys):
    real_import = builtins.__import__

    def interrupted(name, *args, **kwargs):
        if name == "analysis.cli":
            raise KeyboardInterrupt
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", interrupted)
    assert _console.main() == 130
    assert capsys.readouterr().err == "hybridkit: interrupted\n"


def test_the_entry_runs_the_command_line(monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", ["hybridkit", "--version"])
    assert _console.main() == 0
    assert capsys.readouterr().out == f"hybridkit {analysis.__version__}\n"


def test_importing_the_package_loads_no_library():
    # so that the console script is inside its interrupt handling within milliseconds
    code = (
        "import sys, analysis, analysis._console; "
        "print(sorted({'hybrid', 'numpy', 'scipy', 'matplotlib'} & set(sys.modules)))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "[]"
