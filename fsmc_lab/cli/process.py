"""The ``fsmc-lab`` process: its entry point (:func:`entry`), shell completion, the bytecode written at warm-up, and
an exit without the interpreter's teardown after a single run."""

from __future__ import annotations

import os
import sys

import typer

from fsmc_lab.cli.commands import SHELL_COMPLETION_FLAGS, app
from fsmc_lab.experiment.job import LAST_RUN


def complete_command_line(arguments: list[str]) -> None:
    """``fsmc-lab -sc query=bash``, as the script of ``run --shell-completion install=bash`` calls it.

    Hydra's completion script asks the program for the words that can follow ``$COMP_LINE``: the
    command names for the first word; after ``run``, Hydra's own answer (config groups, options and
    keys) for the line without ``run``; nothing otherwise (the shell then completes file names).
    """
    if any(a.startswith(("install=", "uninstall=")) for a in arguments):  # the script itself, as `run -sc` prints it
        sys.argv = ["fsmc-lab", "--shell-completion", *arguments]
        from fsmc_lab.experiment.launch import hydra_entry

        hydra_entry()
        return
    line = os.environ.get("COMP_LINE", "")
    words = line.split()
    completing_command = len(words) == 1 or (len(words) == 2 and not line.endswith(" "))
    if completing_command:
        prefix = words[1] if len(words) == 2 else ""
        names = sorted(command.name or command.callback.__name__ for command in app.registered_commands)
        typer.echo(" ".join(name for name in names if name.startswith(prefix)))
        return
    if len(words) < 2 or words[1] != "run":
        typer.echo("")
        return
    os.environ["COMP_LINE"] = " ".join([words[0], *words[2:]]) + (" " if line.endswith(" ") else "")
    sys.argv = ["fsmc-lab", "--shell-completion", *arguments]
    import contextlib
    import io

    from fsmc_lab.experiment.launch import hydra_entry
    from fsmc_lab.experiment.validation import is_hidden_option

    answer = io.StringIO()
    with contextlib.redirect_stdout(answer):
        hydra_entry()
    # Hydra offers the schemas stored in its ConfigStore beside the options (controller=fsmhic_schema): hidden.
    words = [w for w in answer.getvalue().split()
             if not ("=" in w and is_hidden_option(w.split("=")[0].lstrip("+~"), w.split("=", 1)[1]))]
    print(" ".join(words))


def exit_without_teardown(code: int | str | None) -> None:
    """End the process as ``sys.exit(code)`` would, without the interpreter's teardown of every module.

    After a single run that teardown (freeing numba's typing and LLVM objects, pandas', Hydra's one by one) costs
    ≈ 0.3 s of CPU, as much as the simulation. Everything the process promised at exit still happens: the atexit
    handlers run (the directory lock's release, ``logging.shutdown`` flushing ``fsmc-lab.log``, the weakref
    finalizers), then stdout and stderr are flushed. Falls back to ``sys.exit`` while another non-daemon thread
    runs (the interpreter would wait for it).
    """
    import atexit
    import threading

    if any(thread.is_alive() and not thread.daemon for thread in threading.enumerate()
           if thread is not threading.main_thread()):
        sys.exit(code)
    if code is not None and not isinstance(code, int):  # sys.exit("message"): the message, exit status 1
        print(code, file=sys.stderr)
        code = 1
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe: nothing more can be written to it
            pass
    os._exit(code or 0)


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] in SHELL_COMPLETION_FLAGS:
        complete_command_line(sys.argv[2:])
        return
    app()


def entry() -> None:
    """The ``fsmc-lab`` program (console script, ``python -m fsmc_lab.cli``): :func:`main`, and after a single
    run the process ends without the interpreter's teardown (:func:`exit_without_teardown`), after any other
    command without its final garbage collections. In-process callers use :func:`main`, which returns."""
    try:
        main()
    except SystemExit as err:  # typer ends every command with one
        if LAST_RUN.get("single"):  # a single run, nothing in the background: no need to tear it all down
            exit_without_teardown(err.code)
        # Any other command tears down as usual, but its garbage collections at exit skip every object alive
        # now (≈ 0.3 s of CPU after a sweep run in this process, which holds numba's and Hydra's objects).
        import gc

        gc.freeze()
        raise
