from whitenoise_verify.commands.cli import main

raise SystemExit(main())
