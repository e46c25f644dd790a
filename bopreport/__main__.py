"""The console script's entry point, and ``python -m bopreport``.

Importing the command line takes a second or more (click, numpy, scipy, pint, openpyxl,
the commands). A Ctrl-C in that second arrived before the CLI's own handler existed, so
the user saw a KeyboardInterrupt traceback and the shell exit -2 instead of docs/contract.md's
one line and 130. :func:`run` imports the CLI inside a guard with the same words and exit
code as the CLI's handler, which takes over once the import is done.
"""

import sys

EXIT_INTERRUPTED = 130  # bopreport.cli.console.EXIT_INTERRUPTED (not imported: this runs first)
INTERRUPTED = "interrupted: nothing was written"  # the CLI's own line for Ctrl-C


def run() -> None:
    """Run the command line; a Ctrl-C while it is being imported exits 130 with one line."""
    try:
        from bopreport.cli import main
    except KeyboardInterrupt:
        sys.stderr.write(INTERRUPTED + "\n")
        sys.stderr.flush()
        raise SystemExit(EXIT_INTERRUPTED) from None
    main()


if __name__ == "__main__":
    run()
