from streamface.cli import main

raise SystemExit(main())
