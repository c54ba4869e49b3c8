"""``python -m app`` / ``puppet-studio``: the studio and its command line."""

from app.cli import main

if __name__ == "__main__":
    raise SystemExit(main())
