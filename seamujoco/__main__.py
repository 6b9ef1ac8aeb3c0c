import signal

from seamujoco.interrupt import Interrupt

# Ctrl-C and SIGTERM end the command from here on (before this line Python's defaults end
# the process). Held while a module is imported (seamujoco.interrupt): Python's own SIGINT
# handler raised into the command line's imports, where an import lock's callback could
# swallow it and the run went on to complete. The command line keeps this handler.
_early = Interrupt()
signal.signal(signal.SIGINT, _early)
signal.signal(signal.SIGTERM, _early)

try:
    from seamujoco.cli import main
except KeyboardInterrupt:  # Ctrl-C in the first instant, before main() answers it
    import sys

    print("seamujoco: interrupted", file=sys.stderr)
    raise SystemExit(130) from None

raise SystemExit(main())
