try:
    from seamujoco.cli import main
except KeyboardInterrupt:  # Ctrl-C in the first instant, before main() answers it
    import sys

    print("seamujoco: interrupted", file=sys.stderr)
    raise SystemExit(130) from None

raise SystemExit(main())
