from seamujoco.cli import main

raise SystemExit(main())
