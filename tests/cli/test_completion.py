"""Shell completion through typer: `fuzzy --show-completion SHELL` prints the script, and the completion
protocol it installs answers with the commands and options."""

from __future__ import annotations

import os
import subprocess
import sys

COMMAND = [sys.executable, "-c", "from fuzzyrules_cli.entry import main; main()"]


def _fuzzy(*args: str, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run([*COMMAND, *args], capture_output=True, text=True, env={**os.environ, **env})


def test_show_completion_prints_the_bash_script():
    # The shell is named, not detected: typer otherwise guesses it from the parent processes (shellingham),
    # which fails under nohup or a service manager ("Shell  not supported") whatever the argument says.
    done = _fuzzy("--show-completion", "bash", _TYPER_COMPLETE_TEST_DISABLE_SHELL_DETECTION="1")
    assert done.returncode == 0, done.stderr
    assert "_fuzzy_completion()" in done.stdout and "_FUZZY_COMPLETE=complete_bash" in done.stdout


def test_the_script_completes_commands_and_options():
    # what the installed bash function runs at each <TAB>: the words so far and the index of the current one
    commands = _fuzzy(_FUZZY_COMPLETE="complete_bash", COMP_WORDS="fuzzy ch", COMP_CWORD="1")
    assert commands.returncode == 0 and commands.stdout.split() == ["check"]
    options = _fuzzy(_FUZZY_COMPLETE="complete_bash", COMP_WORDS="fuzzy check --st", COMP_CWORD="2")
    assert options.stdout.split() == ["--strict"]
    everything = _fuzzy(_FUZZY_COMPLETE="complete_bash", COMP_WORDS="fuzzy ", COMP_CWORD="1").stdout.split()
    assert {"check", "eval", "plot", "simulate", "fmt", "lsp"} <= set(everything)
