"""Allow ``python -m racas``."""

from racas.cli.main import main

main()
