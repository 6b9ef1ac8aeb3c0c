import signal

# SIGTERM ends the command as Ctrl-C does from here on (the command line installs its own
# handler once it is imported); before this line Python's default ends the process
signal.signal(signal.SIGTERM, signal.default_int_handler)

try:
    from seamujoco.cli import main
except KeyboardInterrupt:  # Ctrl-C in the first instant, before main() answers it
    import sys

    print("seamujoco: interrupted", file=sys.stderr)
    raise SystemExit(130) from None

raise SystemExit(main())
